// Calibration of the steering sensors: the front-wheel potentiometer and the inductive
// drawbar-angle sensor. One record, range-checked and protected by a CRC-32 over its
// canonical little-endian serialisation (so the CRC does not depend on struct padding or
// the target's byte order).
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/fixed_point.hpp"

namespace tt::drivers::sensors {

inline constexpr std::size_t kMaxCalPoints = 9U;

struct CalPoint {
  std::int32_t counts = 0;
  fx::Q16_16 angle_deg{};
};

/// Front-wheel potentiometer on an ADC channel.
struct PotCalibration {
  std::uint32_t adc_full_scale = 4095U;       ///< largest count the converter produces
  std::uint32_t open_circuit_below = 60U;     ///< counts below: wiper open (pulled to 0 V)
  std::uint32_t short_circuit_above = 4035U;  ///< counts above: shorted to the supply
  std::int32_t offset_counts = 2048;          ///< linear mode: counts at 0 deg
  fx::Q16_16 gain_deg_per_count = fx::Q16_16::from_double(0.025);  ///< linear mode gain
  std::uint8_t table_points = 0U;  ///< 0 = linear (offset, gain); 2..9 = table below
  CalPoint table[kMaxCalPoints]{};  ///< strictly increasing counts, strictly monotone angles
  fx::Q16_16 max_abs_angle_deg = fx::Q16_16::from_int(40);  ///< beyond: out-of-range fault
  std::uint8_t recovery_samples = 3U;  ///< good samples needed after a fault before valid again
};

/// Inductive drawbar-angle sensor (analogue output on an ADC channel).
struct InductiveCalibration {
  std::uint32_t adc_full_scale = 4095U;
  std::uint32_t min_valid_counts = 400U;   ///< below: signal lost (e.g. 4-20 mA loop open)
  std::uint32_t max_valid_counts = 3700U;  ///< above: sensor fault / short
  std::int32_t zero_counts = 2048;         ///< counts at 0 deg
  fx::Q16_16 gain_deg_per_count = fx::Q16_16::from_double(0.03);
  fx::Q16_16 max_abs_angle_deg = fx::Q16_16::from_int(45);
  std::uint16_t stuck_band_counts = 0U;  ///< |change| <= band counts as "not moving"
  std::uint16_t stuck_samples = 50U;     ///< that many unchanged samples while motion is expected = stuck
  std::uint8_t recovery_samples = 3U;
};

struct CalibrationRecord {
  static constexpr std::uint32_t kMagic = 0x31435454U;  // "TTC1" little-endian
  static constexpr std::uint16_t kVersion = 1U;
  std::uint32_t magic = kMagic;
  std::uint16_t version = kVersion;
  PotCalibration pot{};
  InductiveCalibration drawbar{};
  std::uint32_t crc32 = 0U;  ///< CRC-32 (IEEE) of serialize() output
};

/// Size of the canonical serialisation (without the CRC field).
inline constexpr std::size_t kCalibrationBytes = 4U + 2U + (4U * 5U + 1U + kMaxCalPoints * 8U + 4U + 1U) +
                                                 (4U * 6U + 2U + 2U + 1U);

enum class CalStatus : std::uint8_t { Ok = 0U, BadMagic, BadVersion, BadCrc, BadField };

struct CalCheck {
  CalStatus status = CalStatus::BadField;
  const char* field = nullptr;  ///< first offending field (BadField), else nullptr
  [[nodiscard]] bool ok() const noexcept { return status == CalStatus::Ok; }
};

/// Canonical little-endian bytes of everything but the CRC.
void serialize(const CalibrationRecord& rec, std::uint8_t (&out)[kCalibrationBytes]) noexcept;
[[nodiscard]] std::uint32_t compute_crc(const CalibrationRecord& rec) noexcept;
/// Set the CRC field (after editing a record).
void seal(CalibrationRecord& rec) noexcept;
/// Range checks only (no CRC).
[[nodiscard]] CalCheck check_ranges(const PotCalibration& p) noexcept;
[[nodiscard]] CalCheck check_ranges(const InductiveCalibration& c) noexcept;
/// Magic, version, CRC, then range checks.
[[nodiscard]] CalCheck validate(const CalibrationRecord& rec) noexcept;
[[nodiscard]] const char* to_string(CalStatus s) noexcept;

}  // namespace tt::drivers::sensors
