#include "uart_linux.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

namespace tt::board::linux_uart {

bool baud_to_speed(std::uint32_t baud, unsigned& speed) noexcept {
  switch (baud) {
    case 4800U: speed = B4800; return true;
    case 9600U: speed = B9600; return true;
    case 19200U: speed = B19200; return true;
    case 38400U: speed = B38400; return true;
    case 57600U: speed = B57600; return true;
    case 115200U: speed = B115200; return true;
    case 230400U: speed = B230400; return true;
    case 460800U: speed = B460800; return true;
    case 921600U: speed = B921600; return true;
    default: return false;
  }
}

LinuxUart::~LinuxUart() { close(); }

void LinuxUart::close() noexcept {
  if (fd_ >= 0) {
    static_cast<void>(::close(fd_));
    fd_ = -1;
  }
}

UartOpenResult LinuxUart::open(const char* path, std::uint32_t baud) noexcept {
  close();
  UartOpenResult r{};
  unsigned speed = 0U;
  if (!baud_to_speed(baud, speed)) {
    r.err = EINVAL;
    r.step = "baud";
    return r;
  }
  const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    r.err = errno;
    r.step = "open";
    return r;
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    r.err = errno;
    r.step = "tcgetattr";
    static_cast<void>(::close(fd));
    return r;
  }
  ::cfmakeraw(&t);  // no echo, no canonical mode, no signals, 8 data bits
  t.c_cflag |= static_cast<tcflag_t>(CLOCAL | CREAD);
  t.c_cflag &= static_cast<tcflag_t>(~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS));
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, static_cast<speed_t>(speed)) != 0 || ::cfsetospeed(&t, static_cast<speed_t>(speed)) != 0 ||
      ::tcsetattr(fd, TCSANOW, &t) != 0) {
    r.err = errno;
    r.step = "tcsetattr";
    static_cast<void>(::close(fd));
    return r;
  }
  static_cast<void>(::tcflush(fd, TCIFLUSH));  // drop whatever arrived before raw mode
  fd_ = fd;
  io_errors_ = 0U;
  r.ok = true;
  r.step = "open";
  return r;
}

std::size_t LinuxUart::read(std::uint8_t* buf, std::size_t max) noexcept {
  if (fd_ < 0 || buf == nullptr || max == 0U) {
    return 0U;
  }
  const ssize_t n = ::read(fd_, buf, max);
  if (n > 0) {
    return static_cast<std::size_t>(n);
  }
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && io_errors_ < 0xFFFFFFFFU) {
    ++io_errors_;
  }
  return 0U;
}

drivers::hal::UartErrors LinuxUart::errors() const noexcept {
  drivers::hal::UartErrors e{};
  e.io = io_errors_;
  if (fd_ >= 0) {
    serial_icounter_struct ic{};
    if (::ioctl(fd_, TIOCGICOUNT, &ic) == 0) {  // real UARTs; ptys and USB adapters may not support it
      e.overrun = static_cast<std::uint32_t>(ic.overrun) + static_cast<std::uint32_t>(ic.buf_overrun);
      e.framing = static_cast<std::uint32_t>(ic.frame);
      e.parity = static_cast<std::uint32_t>(ic.parity);
    }
  }
  return e;
}

}  // namespace tt::board::linux_uart
