// Calibration of the steering sensors: the front-wheel potentiometer, the inductive
// drawbar-angle sensor (trailer joint, delta_i) and the inductive hitch-angle sensor (beta,
// tractor-to-drawbar at RJ1; optional: `hitch_fitted`) and the pedal-position channel
// (optional: `pedal_fitted`). One record, range-checked and protected by a CRC-32 over its
// canonical little-endian serialisation (so the CRC does not depend on struct padding or the
// target's byte order). Record layout v3: docs/io.md ("Calibration record"), docs/pedalcal.md.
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

/// Inductive angle sensor (analogue output on an ADC channel): the drawbar joint sensor and
/// the hitch sensor use the same calibration form.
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

/// Pedal-position channel (docs/plcmap.md): counts map linearly to the pedal position,
/// `zero_counts` -> 0 (released), `full_counts` -> 1 (fully pressed; may be below zero_counts
/// for a falling signal); a reading below `open_below` or above `short_above` is a wiring fault
/// (open circuit / short to the supply): pedal invalid. Valid: zero_counts != full_counts, both
/// rails outside zero..full (open_below <= min, short_above >= max). The defaults are valid
/// (the whole 16-bit range, no rails).
struct PedalCalibration {
  std::uint16_t zero_counts = 0U;
  std::uint16_t full_counts = 65535U;
  std::uint16_t open_below = 0U;       ///< counts < open_below: open circuit
  std::uint16_t short_above = 65535U;  ///< counts > short_above: short circuit
};

/// Version 2 added the hitch sensor (`hitch_fitted`, `hitch`), version 3 the pedal channel
/// (`pedal_fitted`, `pedal`). A record of any other version (in particular a version-1 or
/// version-2 record) is rejected as BadVersion: there is no silent upgrade, the sensors must be
/// recommissioned.
struct CalibrationRecord {
  static constexpr std::uint32_t kMagic = 0x31435454U;  // "TTC1" little-endian
  static constexpr std::uint16_t kVersion = 3U;
  std::uint32_t magic = kMagic;
  std::uint16_t version = kVersion;
  PotCalibration pot{};
  InductiveCalibration drawbar{};
  std::uint8_t hitch_fitted = 0U;  ///< 0 = no hitch sensor (beta invalid), 1 = fitted; else BadField
  InductiveCalibration hitch{};    ///< range-checked whether fitted or not (see validate())
  std::uint8_t pedal_fitted = 0U;  ///< 0 = no pedal sensor (pedal invalid), 1 = fitted; else BadField
  PedalCalibration pedal{};        ///< range-checked whether fitted or not (see validate())
  std::uint32_t crc32 = 0U;        ///< CRC-32 (IEEE) of serialize() output
};

/// Canonical bytes of one block.
inline constexpr std::size_t kPotCalibrationBytes = 4U * 5U + 1U + kMaxCalPoints * 8U + 4U + 1U;  // 98
inline constexpr std::size_t kInductiveCalibrationBytes = 4U * 6U + 2U + 2U + 1U;                 // 29
inline constexpr std::size_t kPedalCalibrationBytes = 4U * sizeof(std::uint16_t);                 // 8: four u16
/// Size of the canonical serialisation (without the CRC field): magic, version, pot, drawbar,
/// hitch_fitted, hitch, pedal_fitted, pedal (v3: 172 bytes; v2: 163).
inline constexpr std::size_t kCalibrationBytes = 4U + 2U + kPotCalibrationBytes + kInductiveCalibrationBytes +
                                                 1U + kInductiveCalibrationBytes + 1U + kPedalCalibrationBytes;
static_assert(kCalibrationBytes == 172U, "record layout v3 (docs/io.md, docs/pedalcal.md)");

/// Which inductive sensor a calibration block belongs to (names the fields in CalCheck).
enum class InductiveSensor : std::uint8_t { Drawbar = 0U, Hitch = 1U };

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
/// Range checks of an inductive block; the offending field is named `drawbar.<field>` or
/// `hitch.<field>` after `which`.
[[nodiscard]] CalCheck check_ranges(const InductiveCalibration& c, InductiveSensor which) noexcept;
/// Range and cross checks of the pedal block: `pedal.full_counts` (equal to zero_counts: no
/// span), `pedal.open_below` (above min(zero, full)), `pedal.short_above` (below max(zero, full)).
[[nodiscard]] CalCheck check_ranges(const PedalCalibration& p) noexcept;
/// Magic, version, CRC, then range checks: pot, drawbar, `hitch.fitted` (0 or 1), hitch,
/// `pedal.fitted` (0 or 1), pedal. The hitch and pedal blocks are range-checked also when no
/// sensor is fitted (their defaults are valid), so a sealed record never carries an
/// out-of-range block that a later `*_fitted = 1` would arm.
[[nodiscard]] CalCheck validate(const CalibrationRecord& rec) noexcept;
[[nodiscard]] const char* to_string(CalStatus s) noexcept;

}  // namespace tt::drivers::sensors
