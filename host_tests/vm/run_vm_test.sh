#!/usr/bin/env bash
# Real-kernel test: boots Debian's own amd64 kernel in qemu-system-x86_64 (TCG) with a busybox
# initramfs, loads can-dev, vcan, can, can-raw, creates vcan0, feeds a GNSS capture into the
# guest's second serial port (/dev/ttyS1) and runs the statically linked guest test program.
# The verdict comes back through isa-debug-exit (QEMU exit code (v << 1) | 1): 0x10 -> 33 = pass.
# Anything else (kernel panic, crash, timeout) is a failure.
# Usage: run_vm_test.sh <guest-test-binary> <gnss-capture> <work-dir>
set -euo pipefail
guest=$1
capture=$2
work=$3
kernel_dir=$("$(dirname "$0")/../../toolchain/vm/fetch-kernel.sh")
rm -rf "$work"
mkdir -p "$work/root"/{bin,dev,proc,sys,tmp,lib/modules,data}
cd "$work"

cp /bin/busybox root/bin/busybox
for app in sh mount insmod ip sleep cat echo stty poweroff ls; do ln -s busybox "root/bin/$app"; done
cp "$kernel_dir"/modules/*.ko root/lib/modules/
cp "$guest" root/bin/guest_test
# The capture without gpsd's comment lines, as the receiver sent it.
grep -av '^#' "$capture" > root/data/capture.bin || true
cat > root/init <<'INIT'
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in can-dev vcan can can-raw; do insmod /lib/modules/$m.ko || echo "vm: insmod $m failed"; done
ip link add dev vcan0 type vcan && ip link set vcan0 up
echo "vm: kernel $(cat /proc/version | cut -d' ' -f3), starting guest test"
/bin/guest_test --gtest_color=no
echo "vm: guest test exited with $?"
poweroff -f
INIT
chmod +x root/init
(cd root && find . | cpio -o -H newc --quiet) > initramfs.cpio

# Second serial port: a FIFO pair; the writer feeds the capture once the guest has opened it.
mkfifo gps.in gps.out
# The writer keeps the FIFO open after the capture (EOF would look like a hang-up to the guest).
( cat root/data/capture.bin; sleep 600 ) > gps.in &
writer=$!
( cat gps.out > /dev/null ) &

set +e
timeout 300 qemu-system-x86_64 -m 160M -nographic -no-reboot \
  -kernel "$kernel_dir/vmlinuz" -initrd initramfs.cpio \
  -append "console=ttyS0 panic=-1 quiet" \
  -serial mon:stdio -chardev pipe,id=gps,path=gps -serial chardev:gps \
  -device isa-debug-exit,iobase=0xf4,iosize=0x04 | tee console.log
rc=${PIPESTATUS[0]}
set -e
kill "$writer" %2 2>/dev/null || true
pkill -P "$writer" sleep 2>/dev/null || true
echo "vm: qemu exit code $rc"
if [ "$rc" -eq 33 ]; then
  echo "vm: PASS"
  exit 0
fi
echo "vm: FAIL"
exit 1
