// termios UART behind hal::Uart: raw mode (no echo, no line discipline, 8N1), a fixed baud
// rate, non-blocking reads (O_NONBLOCK, VMIN = VTIME = 0).
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/hal/uart.hpp"

namespace tt::board::linux_uart {

struct UartOpenResult {
  bool ok = false;
  int err = 0;
  const char* step = "none";  ///< "baud", "open", "tcgetattr", "tcsetattr"
};

/// termios speed constant for a baud rate; false for rates the board does not support.
[[nodiscard]] bool baud_to_speed(std::uint32_t baud, unsigned& speed) noexcept;

class LinuxUart final : public drivers::hal::Uart {
 public:
  LinuxUart() = default;
  virtual ~LinuxUart();  // closes the device
  LinuxUart(const LinuxUart&) = delete;
  LinuxUart& operator=(const LinuxUart&) = delete;
  LinuxUart(LinuxUart&&) = delete;
  LinuxUart& operator=(LinuxUart&&) = delete;

  UartOpenResult open(const char* path, std::uint32_t baud) noexcept;
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }

  [[nodiscard]] std::size_t read(std::uint8_t* buf, std::size_t max) noexcept override;
  [[nodiscard]] drivers::hal::UartErrors errors() const noexcept override;

 private:
  int fd_ = -1;
  std::uint32_t io_errors_ = 0U;
};

}  // namespace tt::board::linux_uart
