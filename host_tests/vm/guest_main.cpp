// Entry point of the guest test program that runs inside the VM: runs the GoogleTest suite and
// reports the verdict to QEMU through the isa-debug-exit port (0x10 = all passed, 0x11 = failure).
#include <gtest/gtest.h>
#include <sys/io.h>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  if (ioperm(0xf4, 4, 1) == 0) {
    outb(rc == 0 ? 0x10 : 0x11, 0xf4);
  }
  return rc;
}
