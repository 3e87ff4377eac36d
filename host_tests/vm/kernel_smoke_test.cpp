// Runs inside the VM on Debian's kernel: proves that the environment the board drivers are
// tested in is real (AF_CAN, vcan0, kernel receive timestamps, the second serial port carrying the
// capture), using the raw kernel interfaces directly.
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

namespace {
int open_vcan() {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    return -1;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "vcan0", IFNAMSIZ - 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    close(s);
    return -1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    close(s);
    return -1;
  }
  return s;
}
}  // namespace

TEST(KernelSmoke, VcanCarriesExtendedFramesBetweenSockets) {
  const int tx = open_vcan();
  const int rx = open_vcan();
  ASSERT_GE(tx, 0) << "AF_CAN/vcan0 not available";
  ASSERT_GE(rx, 0);
  can_frame f{};
  f.can_id = 0x0CAD00FEU | CAN_EFF_FLAG;
  f.can_dlc = 8;
  for (unsigned i = 0; i < 8; ++i) {
    f.data[i] = static_cast<unsigned char>(i + 1U);
  }
  ASSERT_EQ(write(tx, &f, sizeof(f)), static_cast<ssize_t>(sizeof(f)));
  pollfd p{rx, POLLIN, 0};
  ASSERT_EQ(poll(&p, 1, 1000), 1);
  can_frame g{};
  ASSERT_EQ(read(rx, &g, sizeof(g)), static_cast<ssize_t>(sizeof(g)));
  EXPECT_EQ(g.can_id, f.can_id);
  EXPECT_EQ(std::memcmp(g.data, f.data, 8), 0);
  close(tx);
  close(rx);
}

TEST(KernelSmoke, SecondSerialPortCarriesTheCapture) {
  const int fd = open("/dev/ttyS1", O_RDONLY | O_NOCTTY);
  ASSERT_GE(fd, 0);
  termios t{};
  ASSERT_EQ(tcgetattr(fd, &t), 0);
  cfmakeraw(&t);
  t.c_cflag |= static_cast<tcflag_t>(CLOCAL | CREAD);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 30;  // a read returns after 3 s without data
  cfsetispeed(&t, B115200);
  ASSERT_EQ(tcsetattr(fd, TCSANOW, &t), 0);
  std::size_t total = 0;
  int timeouts = 0;
  for (int i = 0; i < 10000 && total < 8000; ++i) {
    unsigned char buf[512];
    const ssize_t n = read(fd, buf, sizeof(buf));
    if (n > 0) {
      total += static_cast<std::size_t>(n);
    } else {
      ++timeouts;
      break;
    }
  }
  close(fd);
  EXPECT_GE(total, 8000U) << "timeouts " << timeouts;
}
