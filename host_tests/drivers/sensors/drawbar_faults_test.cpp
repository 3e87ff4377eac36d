// The inductive drawbar-angle sensor's fault paths that the scaling tests do not reach: a
// converter error, a stale conversion, a calibration that must be refused, a reading inside the
// valid counts whose angle exceeds the mechanical limit, and a stuck run far longer than its
// 16-bit counter.
#include <gtest/gtest.h>

#include "drivers/sensors/angle_sensors.hpp"

namespace s = tt::drivers::sensors;
using tt::drivers::hal::AdcReading;
using tt::drivers::hal::AdcStatus;
using tt::fx::Q16_16;

namespace {

s::InductiveCalibration cal() {
  s::InductiveCalibration c{};
  c.zero_counts = 2048;
  c.gain_deg_per_count = Q16_16::from_double(0.03);
  c.max_abs_angle_deg = Q16_16::from_int(30);
  c.recovery_samples = 1U;
  c.stuck_samples = 50U;
  return c;
}

TEST(DrawbarFaults, ConverterErrorsAreFaultsAndStaleReadingsAreCounted) {
  s::DrawbarAngleSensor d;
  ASSERT_TRUE(d.configure(cal()));
  EXPECT_TRUE(d.update(AdcReading{2048U, AdcStatus::Ok}, false).valid);
  for (const AdcStatus st : {AdcStatus::Error, AdcStatus::BadChannel}) {
    const s::AngleSample a = d.update(AdcReading{2048U, st}, false);
    EXPECT_FALSE(a.valid);
    EXPECT_EQ(a.fault, s::SensorFault::AdcError);
    EXPECT_EQ(a.angle_deg, Q16_16::zero());
  }
  EXPECT_EQ(d.counters().adc_error, 2U);
  const s::AngleSample stale = d.update(AdcReading{2148U, AdcStatus::Stale}, false);
  EXPECT_TRUE(stale.valid) << "a stale conversion is still a reading (recovery_samples = 1)";
  EXPECT_EQ(d.counters().adc_stale, 1U);
}

TEST(DrawbarFaults, AnInconsistentCalibrationIsRefusedAndLeavesTheSensorUncalibrated) {
  s::DrawbarAngleSensor d;
  ASSERT_TRUE(d.configure(cal()));
  s::InductiveCalibration bad = cal();
  bad.min_valid_counts = 3800U;  // above max_valid_counts
  EXPECT_FALSE(d.configure(bad));
  const s::AngleSample a = d.update(AdcReading{2048U, AdcStatus::Ok}, false);
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::NotCalibrated);
  EXPECT_EQ(d.counters().not_calibrated, 1U);
}

TEST(DrawbarFaults, AnAngleBeyondTheMechanicalLimitIsOutOfRangeEvenWithValidCounts) {
  s::DrawbarAngleSensor d;
  ASSERT_TRUE(d.configure(cal()));
  // 2048 + 1100 counts * 0.03 deg = 33 deg > 30 deg, while 3148 is inside 400..3700.
  const s::AngleSample a = d.update(AdcReading{3148U, AdcStatus::Ok}, false);
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::OutOfRange);
  EXPECT_EQ(d.counters().out_of_range, 1U);
  const s::AngleSample b = d.update(AdcReading{2948U, AdcStatus::Ok}, false);  // 27 deg
  EXPECT_TRUE(b.valid);
  EXPECT_NEAR(b.angle_deg.to_double(), 27.0, 0.01);
}

TEST(DrawbarFaults, AStuckRunLongerThanItsCounterStaysStuckAndCountsOnce) {
  s::DrawbarAngleSensor d;
  ASSERT_TRUE(d.configure(cal()));
  s::AngleSample a{};
  for (std::uint32_t i = 0U; i < 70000U; ++i) {  // beyond the 16-bit run counter
    a = d.update(AdcReading{2048U, AdcStatus::Ok}, true);
  }
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::Stuck);
  EXPECT_EQ(d.counters().stuck, 1U) << "one transition into Stuck, not one per sample";
  a = d.update(AdcReading{2100U, AdcStatus::Ok}, true);  // it moves: cleared at once
  EXPECT_TRUE(a.valid);
}

}  // namespace
