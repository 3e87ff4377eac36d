#include "drivers/sensors/calibration.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace s = tt::drivers::sensors;
using tt::fx::Q16_16;

namespace {
s::CalibrationRecord sealed() {
  s::CalibrationRecord r{};
  s::seal(r);
  return r;
}
}  // namespace

TEST(Calibration, DefaultSealedRecordIsValid) {
  const s::CalibrationRecord r = sealed();
  const s::CalCheck c = s::validate(r);
  EXPECT_TRUE(c.ok()) << (c.field != nullptr ? c.field : s::to_string(c.status));
}

TEST(Calibration, CrcCoversEveryFieldIncludingTheLast) {
  s::CalibrationRecord r = sealed();
  const std::uint32_t crc0 = r.crc32;
  r.drawbar.recovery_samples = 4U;  // last serialised byte
  EXPECT_NE(s::compute_crc(r), crc0);
  EXPECT_EQ(s::validate(r).status, s::CalStatus::BadCrc);
  s::seal(r);
  EXPECT_TRUE(s::validate(r).ok());
  r = sealed();
  r.magic = 0U;
  EXPECT_NE(s::compute_crc(r), crc0);  // first bytes too
}

TEST(Calibration, CanonicalBytesAreLittleEndian) {
  s::CalibrationRecord r{};
  std::uint8_t b[s::kCalibrationBytes]{};
  s::serialize(r, b);
  EXPECT_EQ(b[0], 0x54U);  // 'T'
  EXPECT_EQ(b[1], 0x54U);
  EXPECT_EQ(b[2], 0x43U);  // 'C'
  EXPECT_EQ(b[3], 0x31U);  // '1'
  EXPECT_EQ(b[4], 1U);     // version
  EXPECT_EQ(b[5], 0U);
  EXPECT_EQ(b[6], 0xFFU);  // pot.adc_full_scale = 4095
  EXPECT_EQ(b[7], 0x0FU);
  EXPECT_EQ(b[s::kCalibrationBytes - 1U], r.drawbar.recovery_samples);
}

TEST(Calibration, CorruptStorageIsRejected) {
  s::CalibrationRecord r = sealed();
  r.pot.offset_counts += 1;  // a flipped bit in storage
  EXPECT_EQ(s::validate(r).status, s::CalStatus::BadCrc);
  r = sealed();
  r.version = 2U;
  EXPECT_EQ(s::validate(r).status, s::CalStatus::BadVersion);
  r = sealed();
  r.magic = 0xDEADBEEFU;
  EXPECT_EQ(s::validate(r).status, s::CalStatus::BadMagic);
}

TEST(Calibration, RangeChecksNameTheField) {
  struct Case {
    void (*edit)(s::CalibrationRecord&);
    const char* field;
  };
  const Case cases[] = {
      {[](s::CalibrationRecord& r) { r.pot.open_circuit_below = 5000U; }, "pot.open_circuit_below"},
      {[](s::CalibrationRecord& r) { r.pot.short_circuit_above = 70000U; r.pot.adc_full_scale = 4095U; },
       "pot.short_circuit_above"},
      {[](s::CalibrationRecord& r) { r.pot.gain_deg_per_count = Q16_16::zero(); }, "pot.gain_deg_per_count"},
      {[](s::CalibrationRecord& r) { r.pot.offset_counts = 10; }, "pot.offset_counts"},
      {[](s::CalibrationRecord& r) { r.pot.max_abs_angle_deg = Q16_16::from_int(120); }, "pot.max_abs_angle_deg"},
      {[](s::CalibrationRecord& r) { r.pot.table_points = 1U; }, "pot.table_points"},
      {[](s::CalibrationRecord& r) {
         r.pot.table_points = 3U;
         r.pot.table[0] = {100, Q16_16::from_int(-40)};
         r.pot.table[1] = {2000, Q16_16::from_int(0)};
         r.pot.table[2] = {1900, Q16_16::from_int(40)};
       },
       "pot.table.counts"},
      {[](s::CalibrationRecord& r) {
         r.pot.table_points = 3U;
         r.pot.table[0] = {100, Q16_16::from_int(-40)};
         r.pot.table[1] = {2000, Q16_16::from_int(10)};
         r.pot.table[2] = {3900, Q16_16::from_int(5)};
       },
       "pot.table.angle_deg"},
      {[](s::CalibrationRecord& r) { r.drawbar.min_valid_counts = 4000U; }, "drawbar.min_valid_counts"},
      {[](s::CalibrationRecord& r) { r.drawbar.zero_counts = 100; }, "drawbar.zero_counts"},
      {[](s::CalibrationRecord& r) { r.drawbar.stuck_samples = 1U; }, "drawbar.stuck_samples"},
      {[](s::CalibrationRecord& r) { r.drawbar.recovery_samples = 0U; }, "drawbar.recovery_samples"},
  };
  for (const Case& c : cases) {
    s::CalibrationRecord r{};
    c.edit(r);
    s::seal(r);
    const s::CalCheck k = s::validate(r);
    EXPECT_EQ(k.status, s::CalStatus::BadField) << c.field;
    ASSERT_NE(k.field, nullptr) << c.field;
    EXPECT_STREQ(k.field, c.field);
  }
}
