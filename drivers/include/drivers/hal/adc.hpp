// HAL: analogue-to-digital converter (steering potentiometer, inductive drawbar sensor).
// Implemented by board/<target>/ (Linux IIO sysfs, simulated ADC). Reads are non-blocking:
// the board returns the latest conversion it has, with a status the driver must handle.
#pragma once

#include <cstdint>

namespace tt::drivers::hal {

enum class AdcStatus : std::uint8_t {
  Ok = 0U,          ///< counts hold a fresh conversion
  Stale = 1U,       ///< no new conversion since the last read (counts repeat the old one)
  BadChannel = 2U,  ///< channel not configured on this board
  Error = 3U,       ///< read failed (device gone, I/O error, unparsable value)
};

struct AdcReading {
  std::uint32_t counts = 0U;         ///< raw converter counts, 0 .. (2^bits - 1)
  AdcStatus status = AdcStatus::Error;
};

class Adc {
 public:
  /// Latest conversion of `channel` (0-based board channel index, not a device number).
  [[nodiscard]] virtual AdcReading read(std::uint8_t channel) noexcept = 0;
  /// Converter resolution in bits (counts are below 2^bits).
  [[nodiscard]] virtual std::uint8_t resolution_bits() const noexcept = 0;

 protected:
  Adc() = default;
  ~Adc() = default;  // non-virtual and protected: boards own their objects statically
  Adc(const Adc&) = default;
  Adc& operator=(const Adc&) = default;
};

}  // namespace tt::drivers::hal
