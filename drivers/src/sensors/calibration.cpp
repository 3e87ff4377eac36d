#include "drivers/sensors/calibration.hpp"

#include "drivers/crc.hpp"

namespace tt::drivers::sensors {
namespace {

class Writer {
 public:
  explicit Writer(std::uint8_t (&out)[kCalibrationBytes]) noexcept : out_(out) {}
  void u8(std::uint8_t v) noexcept {
    if (pos_ < kCalibrationBytes) {
      out_[pos_] = v;
      ++pos_;
    }
  }
  void u16(std::uint16_t v) noexcept {
    u8(static_cast<std::uint8_t>(v & 0xFFU));
    u8(static_cast<std::uint8_t>(v >> 8U));
  }
  void u32(std::uint32_t v) noexcept {
    for (unsigned i = 0U; i < 4U; ++i) {
      u8(static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU));
    }
  }
  void i32(std::int32_t v) noexcept { u32(static_cast<std::uint32_t>(v)); }  // modulo 2^32: defined
  void q(fx::Q16_16 v) noexcept { i32(v.raw); }
  [[nodiscard]] std::size_t pos() const noexcept { return pos_; }

 private:
  std::uint8_t (&out_)[kCalibrationBytes];
  std::size_t pos_ = 0U;
};

CalCheck bad(const char* field) noexcept { return CalCheck{CalStatus::BadField, field}; }
constexpr CalCheck kOk{CalStatus::Ok, nullptr};

constexpr std::uint32_t kMaxFullScale = 65535U;  // 16-bit converters at most
constexpr fx::Q16_16 kMaxAngle = fx::Q16_16::from_int(90);
constexpr fx::Q16_16 kMaxGain = fx::Q16_16::from_int(1);  // deg per count

bool gain_ok(fx::Q16_16 g) noexcept { return g.raw != 0 && fx::abs_sat(g) <= kMaxGain; }

void write_inductive(Writer& w, const InductiveCalibration& d) noexcept {
  w.u32(d.adc_full_scale);
  w.u32(d.min_valid_counts);
  w.u32(d.max_valid_counts);
  w.i32(d.zero_counts);
  w.q(d.gain_deg_per_count);
  w.q(d.max_abs_angle_deg);
  w.u16(d.stuck_band_counts);
  w.u16(d.stuck_samples);
  w.u8(d.recovery_samples);
}

/// Field names of an inductive block, one row per InductiveSensor (static text for CalCheck).
enum Field : std::uint8_t {
  kFullScale, kMinValid, kMaxValid, kZero, kGain, kMaxAbsAngle, kStuckBand, kStuckSamples, kRecovery, kFieldCount
};
constexpr const char* kInductiveNames[2][kFieldCount] = {
    {"drawbar.adc_full_scale", "drawbar.min_valid_counts", "drawbar.max_valid_counts", "drawbar.zero_counts",
     "drawbar.gain_deg_per_count", "drawbar.max_abs_angle_deg", "drawbar.stuck_band_counts",
     "drawbar.stuck_samples", "drawbar.recovery_samples"},
    {"hitch.adc_full_scale", "hitch.min_valid_counts", "hitch.max_valid_counts", "hitch.zero_counts",
     "hitch.gain_deg_per_count", "hitch.max_abs_angle_deg", "hitch.stuck_band_counts", "hitch.stuck_samples",
     "hitch.recovery_samples"},
};

}  // namespace

void serialize(const CalibrationRecord& rec, std::uint8_t (&out)[kCalibrationBytes]) noexcept {
  Writer w(out);
  w.u32(rec.magic);
  w.u16(rec.version);
  const PotCalibration& p = rec.pot;
  w.u32(p.adc_full_scale);
  w.u32(p.open_circuit_below);
  w.u32(p.short_circuit_above);
  w.i32(p.offset_counts);
  w.q(p.gain_deg_per_count);
  w.u8(p.table_points);
  for (std::size_t i = 0U; i < kMaxCalPoints; ++i) {
    w.i32(p.table[i].counts);
    w.q(p.table[i].angle_deg);
  }
  w.q(p.max_abs_angle_deg);
  w.u8(p.recovery_samples);
  write_inductive(w, rec.drawbar);
  w.u8(rec.hitch_fitted);
  write_inductive(w, rec.hitch);
  w.u8(rec.pedal_fitted);
  w.u16(rec.pedal.zero_counts);
  w.u16(rec.pedal.full_counts);
  w.u16(rec.pedal.open_below);
  w.u16(rec.pedal.short_above);
}

std::uint32_t compute_crc(const CalibrationRecord& rec) noexcept {
  std::uint8_t buf[kCalibrationBytes]{};
  serialize(rec, buf);
  return crc32_ieee(&buf[0], kCalibrationBytes);
}

void seal(CalibrationRecord& rec) noexcept { rec.crc32 = compute_crc(rec); }

CalCheck check_ranges(const PotCalibration& p) noexcept {
  if (p.adc_full_scale < 255U || p.adc_full_scale > kMaxFullScale) {
    return bad("pot.adc_full_scale");
  }
  if (p.open_circuit_below >= p.short_circuit_above) {
    return bad("pot.open_circuit_below");
  }
  if (p.short_circuit_above > p.adc_full_scale) {
    return bad("pot.short_circuit_above");
  }
  if (!(p.max_abs_angle_deg > fx::Q16_16::zero()) || p.max_abs_angle_deg > kMaxAngle) {
    return bad("pot.max_abs_angle_deg");
  }
  if (p.recovery_samples == 0U || p.recovery_samples > 100U) {
    return bad("pot.recovery_samples");
  }
  if (p.table_points == 0U) {
    if (p.offset_counts < static_cast<std::int32_t>(p.open_circuit_below) ||
        p.offset_counts > static_cast<std::int32_t>(p.short_circuit_above)) {
      return bad("pot.offset_counts");
    }
    if (!gain_ok(p.gain_deg_per_count)) {
      return bad("pot.gain_deg_per_count");
    }
    return kOk;
  }
  if (p.table_points < 2U || p.table_points > kMaxCalPoints) {
    return bad("pot.table_points");
  }
  const bool rising = p.table[1].angle_deg > p.table[0].angle_deg;
  for (std::size_t i = 0U; i < p.table_points; ++i) {
    const CalPoint& c = p.table[i];
    if (c.counts < 0 || c.counts > static_cast<std::int32_t>(p.adc_full_scale)) {
      return bad("pot.table.counts");
    }
    if (fx::abs_sat(c.angle_deg) > kMaxAngle) {
      return bad("pot.table.angle_deg");
    }
    if (i > 0U) {
      const CalPoint& prev = p.table[i - 1U];
      if (c.counts <= prev.counts) {
        return bad("pot.table.counts");  // must increase strictly
      }
      if (rising ? !(c.angle_deg > prev.angle_deg) : !(c.angle_deg < prev.angle_deg)) {
        return bad("pot.table.angle_deg");  // must be strictly monotone
      }
    }
  }
  return kOk;
}

CalCheck check_ranges(const InductiveCalibration& c, InductiveSensor which) noexcept {
  const char* const(&name)[kFieldCount] = kInductiveNames[which == InductiveSensor::Hitch ? 1U : 0U];
  if (c.adc_full_scale < 255U || c.adc_full_scale > kMaxFullScale) {
    return bad(name[kFullScale]);
  }
  if (c.min_valid_counts >= c.max_valid_counts) {
    return bad(name[kMinValid]);
  }
  if (c.max_valid_counts > c.adc_full_scale) {
    return bad(name[kMaxValid]);
  }
  if (c.zero_counts < static_cast<std::int32_t>(c.min_valid_counts) ||
      c.zero_counts > static_cast<std::int32_t>(c.max_valid_counts)) {
    return bad(name[kZero]);
  }
  if (!gain_ok(c.gain_deg_per_count)) {
    return bad(name[kGain]);
  }
  if (!(c.max_abs_angle_deg > fx::Q16_16::zero()) || c.max_abs_angle_deg > kMaxAngle) {
    return bad(name[kMaxAbsAngle]);
  }
  if (c.stuck_band_counts > 1000U) {
    return bad(name[kStuckBand]);
  }
  if (c.stuck_samples < 2U) {
    return bad(name[kStuckSamples]);
  }
  if (c.recovery_samples == 0U || c.recovery_samples > 100U) {
    return bad(name[kRecovery]);
  }
  return kOk;
}

CalCheck check_ranges(const PedalCalibration& p) noexcept {
  const bool rising = p.zero_counts < p.full_counts;
  const std::uint16_t lo = rising ? p.zero_counts : p.full_counts;
  const std::uint16_t hi = rising ? p.full_counts : p.zero_counts;
  if (lo == hi) {
    return bad("pedal.full_counts");  // equal to zero_counts: no span
  }
  if (p.open_below > lo) {
    return bad("pedal.open_below");  // open-circuit rail inside zero..full
  }
  if (p.short_above < hi) {
    return bad("pedal.short_above");  // short-circuit rail inside zero..full
  }
  return kOk;
}

CalCheck validate(const CalibrationRecord& rec) noexcept {
  if (rec.magic != CalibrationRecord::kMagic) {
    return CalCheck{CalStatus::BadMagic, nullptr};
  }
  if (rec.version != CalibrationRecord::kVersion) {
    return CalCheck{CalStatus::BadVersion, nullptr};
  }
  if (compute_crc(rec) != rec.crc32) {
    return CalCheck{CalStatus::BadCrc, nullptr};
  }
  const CalCheck p = check_ranges(rec.pot);
  if (!p.ok()) {
    return p;
  }
  const CalCheck d = check_ranges(rec.drawbar, InductiveSensor::Drawbar);
  if (!d.ok()) {
    return d;
  }
  if (rec.hitch_fitted > 1U) {
    return bad("hitch.fitted");
  }
  const CalCheck h = check_ranges(rec.hitch, InductiveSensor::Hitch);
  if (!h.ok()) {
    return h;
  }
  if (rec.pedal_fitted > 1U) {
    return bad("pedal.fitted");
  }
  return check_ranges(rec.pedal);
}

const char* to_string(CalStatus s) noexcept {
  switch (s) {
    case CalStatus::Ok:
      return "ok";
    case CalStatus::BadMagic:
      return "bad magic (not a calibration record)";
    case CalStatus::BadVersion:
      return "unsupported record version";
    case CalStatus::BadCrc:
      return "CRC-32 mismatch (corrupt or edited without resealing)";
    case CalStatus::BadField:
    default:
      return "field out of range";
  }
}

}  // namespace tt::drivers::sensors
