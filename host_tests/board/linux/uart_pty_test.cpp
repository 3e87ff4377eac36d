// The termios UART against a pseudo-terminal (a real tty in the kernel).
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

#include "uart_linux.hpp"

namespace lu = tt::board::linux_uart;

namespace {
struct Pty {
  int master = -1;
  char name[128] = {};
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) {
      static_cast<void>(ptsname_r(master, name, sizeof name));
    }
  }
  ~Pty() {
    if (master >= 0) {
      close(master);
    }
  }
};

std::size_t read_all(lu::LinuxUart& u, std::uint8_t* buf, std::size_t want) {
  std::size_t got = 0U;
  for (int i = 0; i < 2000 && got < want; ++i) {  // bounded: up to ~2 s
    got += u.read(buf + got, want - got);
    if (got < want) {
      usleep(1000);
    }
  }
  return got;
}
}  // namespace

TEST(LinuxUart, RawModeNonBlockingReads) {
  Pty pty;
  ASSERT_GE(pty.master, 0);
  ASSERT_NE(pty.name[0], '\0');
  lu::LinuxUart uart;
  const lu::UartOpenResult r = uart.open(pty.name, 115200U);
  ASSERT_TRUE(r.ok) << r.step << ": " << std::strerror(r.err);
  std::uint8_t buf[64];
  EXPECT_EQ(uart.read(buf, sizeof buf), 0U);  // nothing pending: returns at once
  // Bytes a cooked tty would mangle: CR (ICRNL), ^C (ISIG), DEL (ERASE), ^D (EOF), 0xB5 (8 bits).
  const std::uint8_t sent[] = {'$', 'G', 'P', 0x0D, 0x0A, 0x03, 0x7F, 0x04, 0xB5, 0x00, 0xFF};
  ASSERT_EQ(write(pty.master, sent, sizeof sent), static_cast<ssize_t>(sizeof sent));
  ASSERT_EQ(read_all(uart, buf, sizeof sent), sizeof sent);
  EXPECT_EQ(std::memcmp(buf, sent, sizeof sent), 0);
  EXPECT_EQ(uart.errors().io, 0U);
  // No echo back to the sender in raw mode.
  fcntl(pty.master, F_SETFL, O_NONBLOCK);
  std::uint8_t echo[16];
  EXPECT_LE(read(pty.master, echo, sizeof echo), 0);
}

TEST(LinuxUart, OpenFailuresAreReported) {
  lu::LinuxUart uart;
  lu::UartOpenResult r = uart.open("/dev/null", 12345U);
  EXPECT_FALSE(r.ok);
  EXPECT_STREQ(r.step, "baud");
  r = uart.open("/nonexistent/ttyX", 115200U);
  EXPECT_FALSE(r.ok);
  EXPECT_STREQ(r.step, "open");
  EXPECT_EQ(r.err, ENOENT);
  r = uart.open("/dev/null", 115200U);  // not a tty
  EXPECT_FALSE(r.ok);
  EXPECT_STREQ(r.step, "tcgetattr");
  std::uint8_t b[4];
  EXPECT_EQ(uart.read(b, sizeof b), 0U);  // closed: nothing, no crash
  unsigned sp = 0U;
  EXPECT_TRUE(lu::baud_to_speed(921600U, sp));
  EXPECT_FALSE(lu::baud_to_speed(0U, sp));
}
