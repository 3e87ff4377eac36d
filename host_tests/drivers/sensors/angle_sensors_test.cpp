#include "drivers/sensors/angle_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace s = tt::drivers::sensors;
using tt::drivers::hal::AdcReading;
using tt::drivers::hal::AdcStatus;
using tt::fx::Q16_16;

namespace {
AdcReading ok(std::uint32_t counts) { return AdcReading{counts, AdcStatus::Ok}; }

s::PotCalibration linear_pot() {
  s::PotCalibration p{};
  p.offset_counts = 2048;
  p.gain_deg_per_count = Q16_16::from_double(0.025);
  p.recovery_samples = 1U;
  return p;
}
}  // namespace

TEST(DegToRad, Accurate) {
  for (int d = -90; d <= 90; d += 15) {
    EXPECT_NEAR(s::deg_to_rad(Q16_16::from_int(d)).to_double(), d * 3.14159265358979 / 180.0, 1.0 / 65536.0) << d;
  }
}

TEST(SteeringPot, LinearScaling) {
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(linear_pot()));
  s::AngleSample a = pot.update(ok(2048));
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(a.angle_deg, Q16_16::zero());
  a = pot.update(ok(2448));
  EXPECT_TRUE(a.valid);
  EXPECT_NEAR(a.angle_deg.to_double(), 10.0, 400.0 * 1.0 / 65536.0);  // gain rounding
  EXPECT_NEAR(a.angle_rad.to_double(), 10.0 * 3.14159265358979 / 180.0, 1e-3);
  a = pot.update(ok(1648));
  EXPECT_NEAR(a.angle_deg.to_double(), -10.0, 0.01);
  EXPECT_EQ(pot.counters().valid, 3U);
}

TEST(SteeringPot, OpenAndShortCircuitAreFaultsWithCleanRecovery) {
  s::PotCalibration cal = linear_pot();
  cal.recovery_samples = 3U;
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(cal));
  for (int i = 0; i < 3; ++i) {
    static_cast<void>(pot.update(ok(2100)));
  }
  s::AngleSample a = pot.update(ok(5));
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::OpenCircuit);
  EXPECT_EQ(a.angle_deg, Q16_16::zero());  // never a bogus angle
  a = pot.update(ok(4090));
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::ShortCircuit);
  EXPECT_EQ(pot.counters().open_circuit, 1U);
  EXPECT_EQ(pot.counters().short_circuit, 1U);
  // Two good samples: still recovering; the third one is valid again.
  EXPECT_EQ(pot.update(ok(2100)).fault, s::SensorFault::Recovering);
  EXPECT_EQ(pot.update(ok(2100)).fault, s::SensorFault::Recovering);
  a = pot.update(ok(2100));
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(pot.counters().recoveries, 2U);  // start-up + after the fault
}

TEST(SteeringPot, OutOfMechanicalRange) {
  s::PotCalibration cal = linear_pot();
  cal.max_abs_angle_deg = Q16_16::from_int(30);
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(cal));
  const s::AngleSample a = pot.update(ok(2048 + 1400));  // 35 deg
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::OutOfRange);
  EXPECT_EQ(pot.counters().out_of_range, 1U);
}

TEST(SteeringPot, TableInterpolatesAndNeverExtrapolates) {
  s::PotCalibration cal = linear_pot();
  cal.table_points = 3U;
  cal.table[0] = {1000, Q16_16::from_int(-30)};
  cal.table[1] = {2000, Q16_16::from_int(0)};
  cal.table[2] = {3500, Q16_16::from_int(30)};
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(cal));
  EXPECT_EQ(pot.update(ok(1000)).angle_deg, Q16_16::from_int(-30));
  EXPECT_EQ(pot.update(ok(1500)).angle_deg, Q16_16::from_int(-15));
  EXPECT_EQ(pot.update(ok(2750)).angle_deg, Q16_16::from_int(15));
  EXPECT_EQ(pot.update(ok(3500)).angle_deg, Q16_16::from_int(30));
  const s::AngleSample a = pot.update(ok(3600));
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::OutOfRange);
  EXPECT_FALSE(pot.update(ok(999)).valid);
}

TEST(SteeringPot, AdcErrorsAndStaleReadings) {
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(linear_pot()));
  EXPECT_EQ(pot.update(AdcReading{2048U, AdcStatus::Error}).fault, s::SensorFault::AdcError);
  EXPECT_EQ(pot.update(AdcReading{0U, AdcStatus::BadChannel}).fault, s::SensorFault::AdcError);
  EXPECT_EQ(pot.counters().adc_error, 2U);
  const s::AngleSample a = pot.update(AdcReading{2048U, AdcStatus::Stale});
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(pot.counters().adc_stale, 1U);
}

TEST(SteeringPot, UncalibratedNeverReportsAnAngle) {
  s::SteeringPotentiometer pot;
  s::PotCalibration bad = linear_pot();
  bad.gain_deg_per_count = Q16_16::zero();
  EXPECT_FALSE(pot.configure(bad));
  const s::AngleSample a = pot.update(ok(2500));
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::NotCalibrated);
  EXPECT_EQ(pot.counters().not_calibrated, 1U);
}

TEST(SensorsFromRecord, CrcBadRecordLeavesBothUncalibrated) {
  s::CalibrationRecord rec{};
  s::seal(rec);
  s::SteeringPotentiometer pot;
  s::DrawbarAngleSensor bar;
  ASSERT_TRUE(s::configure_sensors(rec, pot, bar).ok());
  EXPECT_TRUE(pot.calibrated());
  EXPECT_TRUE(bar.calibrated());
  rec.drawbar.zero_counts += 10;  // edited without resealing
  const s::CalCheck c = s::configure_sensors(rec, pot, bar);
  EXPECT_EQ(c.status, s::CalStatus::BadCrc);
  EXPECT_FALSE(pot.calibrated());
  EXPECT_FALSE(bar.calibrated());
  EXPECT_EQ(pot.update(ok(2048)).fault, s::SensorFault::NotCalibrated);
  EXPECT_EQ(bar.update(ok(2048), false).fault, s::SensorFault::NotCalibrated);
  // Resealed (a deliberate recalibration): both work again.
  s::seal(rec);
  EXPECT_TRUE(s::configure_sensors(rec, pot, bar).ok());
  EXPECT_TRUE(pot.calibrated());
}

TEST(SensorsFromRecord, HitchConfiguredOnlyWhenFitted) {
  s::CalibrationRecord rec{};
  rec.hitch.zero_counts = 2000;
  rec.hitch.gain_deg_per_count = Q16_16::from_double(0.06103515625);  // 4000 raw: exact
  rec.hitch.recovery_samples = 1U;
  s::seal(rec);
  s::SteeringPotentiometer pot;
  s::DrawbarAngleSensor bar;
  s::DrawbarAngleSensor hitch;
  // Not fitted: pot and drawbar work, the hitch sensor stays NotCalibrated (beta invalid).
  ASSERT_TRUE(s::configure_sensors(rec, pot, bar, hitch).ok());
  EXPECT_TRUE(pot.calibrated());
  EXPECT_TRUE(bar.calibrated());
  EXPECT_FALSE(hitch.calibrated());
  EXPECT_EQ(hitch.update(ok(2100), false).fault, s::SensorFault::NotCalibrated);
  // Fitted: the hitch sensor uses the record's hitch block, not the drawbar's.
  rec.hitch_fitted = 1U;
  s::seal(rec);
  ASSERT_TRUE(s::configure_sensors(rec, pot, bar, hitch).ok());
  ASSERT_TRUE(hitch.calibrated());
  const s::AngleSample b = hitch.update(ok(2100), false);
  EXPECT_TRUE(b.valid);
  EXPECT_EQ(b.angle_deg, Q16_16::from_raw(100 * 4000));  // (2100 - 2000) counts * gain
  // Unfitting it again (a resealed record) unconfigures the sensor.
  rec.hitch_fitted = 0U;
  s::seal(rec);
  ASSERT_TRUE(s::configure_sensors(rec, pot, bar, hitch).ok());
  EXPECT_FALSE(hitch.calibrated());
}

TEST(DrawbarSensor, ScalingRangeAndStuck) {
  s::InductiveCalibration cal{};
  cal.zero_counts = 2048;
  cal.gain_deg_per_count = Q16_16::from_double(0.03);
  cal.min_valid_counts = 400U;
  cal.max_valid_counts = 3700U;
  cal.stuck_band_counts = 2U;
  cal.stuck_samples = 10U;
  cal.recovery_samples = 2U;
  s::DrawbarAngleSensor bar;
  ASSERT_TRUE(bar.configure(cal));
  static_cast<void>(bar.update(ok(2048), false));
  s::AngleSample a = bar.update(ok(2348), false);
  EXPECT_TRUE(a.valid);
  EXPECT_NEAR(a.angle_deg.to_double(), 9.0, 0.01);
  // Signal loss (below the live zero) and over-range.
  a = bar.update(ok(100), false);
  EXPECT_EQ(a.fault, s::SensorFault::OutOfRange);
  EXPECT_EQ(a.angle_deg, Q16_16::zero());
  a = bar.update(ok(3900), false);
  EXPECT_EQ(a.fault, s::SensorFault::OutOfRange);
  EXPECT_EQ(bar.counters().out_of_range, 2U);
  // A constant value at rest is fine ...
  for (int i = 0; i < 40; ++i) {
    a = bar.update(ok(2100U + static_cast<std::uint32_t>(i % 2)), false);
  }
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(bar.counters().stuck, 0U);
  // ... but not while the actuator is driven.
  for (int i = 0; i < 10; ++i) {
    a = bar.update(ok(2100U + static_cast<std::uint32_t>(i % 2)), true);
  }
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, s::SensorFault::Stuck);
  EXPECT_EQ(bar.counters().stuck, 1U);
  a = bar.update(ok(2101), true);
  EXPECT_EQ(a.fault, s::SensorFault::Stuck);
  EXPECT_EQ(bar.counters().stuck, 1U);  // counted once per episode
  // It moves again: recovery after recovery_samples good readings.
  EXPECT_EQ(bar.update(ok(2110), true).fault, s::SensorFault::Recovering);
  a = bar.update(ok(2120), true);
  EXPECT_TRUE(a.valid);
}
