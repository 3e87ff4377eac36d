// Linux IIO sysfs ADC behind hal::Adc: each board channel is one `in_voltageN_raw` file,
// opened once at start-up and re-read with pread() (no allocation, no path handling in the
// loop). A read parses the decimal count; anything else is an Error reading.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/hal/adc.hpp"

namespace tt::board::linux_adc {

/// Parse an IIO raw value ("1234\n"). False for empty, negative, non-numeric or > 2^31 text.
[[nodiscard]] bool parse_raw(const char* text, std::size_t n, std::uint32_t& out) noexcept;

class IioAdc final : public drivers::hal::Adc {
 public:
  static constexpr std::uint8_t kChannels = 4U;

  explicit IioAdc(std::uint8_t bits = 12U) noexcept : bits_(bits) {}
  virtual ~IioAdc();  // closes the files; virtual only to satisfy the final-class destructor rule
  IioAdc(const IioAdc&) = delete;
  IioAdc& operator=(const IioAdc&) = delete;
  IioAdc(IioAdc&&) = delete;
  IioAdc& operator=(IioAdc&&) = delete;

  /// Bind board channel `ch` to a sysfs file. Returns 0 or the errno of open().
  int attach(std::uint8_t ch, const char* path) noexcept;
  void close_all() noexcept;

  [[nodiscard]] drivers::hal::AdcReading read(std::uint8_t channel) noexcept override;
  [[nodiscard]] std::uint8_t resolution_bits() const noexcept override { return bits_; }
  [[nodiscard]] std::uint32_t read_errors() const noexcept { return errors_; }

 private:
  int fd_[kChannels] = {-1, -1, -1, -1};
  std::uint8_t bits_;
  std::uint32_t errors_ = 0U;
};

}  // namespace tt::board::linux_adc
