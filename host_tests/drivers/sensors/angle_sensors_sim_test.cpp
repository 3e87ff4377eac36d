// Steering sensors end to end against the simulated ADC and sensor models.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "drivers/sensors/angle_sensors.hpp"
#include "sim_adc.hpp"

namespace s = tt::drivers::sensors;
namespace sim = tt::board::sim;
using tt::fx::Q16_16;

namespace {
constexpr std::uint8_t kPotCh = 0U;
constexpr std::uint8_t kBarCh = 1U;

/// Linear calibration matching SimPotParams{2.5 V, 0.05 V/deg} on a 12-bit 5 V ADC.
s::PotCalibration pot_cal_for(const sim::SimPotParams& p, const sim::SimAdc& adc) {
  s::PotCalibration c{};
  const double counts_per_volt = static_cast<double>(adc.full_scale() + 1U) / adc.vref();
  c.offset_counts = static_cast<std::int32_t>(std::lround(p.volts_at_zero * counts_per_volt));
  c.gain_deg_per_count = Q16_16::from_double(1.0 / (p.volts_per_deg * counts_per_volt));
  c.max_abs_angle_deg = Q16_16::from_int(45);
  c.recovery_samples = 1U;
  return c;
}
}  // namespace

TEST(SensorsSim, PotentiometerTracksTheWheelToItsResolution) {
  sim::SimAdc adc(12U, 5.0, 42U);
  adc.set_noise_counts(kPotCh, 0.7);
  sim::SimPotParams p{};  // 1 deg mechanical resolution, as in the paper
  sim::SimPotentiometer wheel(adc, kPotCh, p);
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(pot_cal_for(p, adc)));
  double worst = 0.0;
  int n = 0;
  for (double deg = -35.0; deg <= 35.0; deg += 0.37) {
    wheel.set_angle_deg(deg);
    const s::AngleSample a = pot.sample(adc, kPotCh);
    ASSERT_TRUE(a.valid) << deg;
    worst = std::fmax(worst, std::fabs(a.angle_deg.to_double() - std::round(deg)));
    ++n;
  }
  // The sensor resolves whole degrees; ADC quantisation and noise add a few counts
  // (1 count = 0.024 deg).
  EXPECT_LT(worst, 0.15);
  EXPECT_EQ(pot.counters().valid, static_cast<std::uint32_t>(n));
}

TEST(SensorsSim, TableCalibrationRemovesPotNonLinearity) {
  sim::SimAdc adc(12U, 5.0, 7U);
  sim::SimPotParams p{};
  p.cubic_volts = 0.1;  // 2 deg of bow at full lock
  p.resolution_deg = 0.0;
  sim::SimPotentiometer wheel(adc, kPotCh, p);
  // A calibration run: 9 known angles, counts as read.
  s::PotCalibration table = pot_cal_for(p, adc);
  table.table_points = 9U;
  for (std::size_t i = 0U; i < 9U; ++i) {
    const double deg = -40.0 + 10.0 * static_cast<double>(i);
    table.table[i].counts = static_cast<std::int32_t>(adc.quantise(wheel.volts_at(deg)));
    table.table[i].angle_deg = Q16_16::from_double(deg);
  }
  s::SteeringPotentiometer lin;
  s::SteeringPotentiometer tab;
  ASSERT_TRUE(lin.configure(pot_cal_for(p, adc)));
  ASSERT_TRUE(tab.configure(table));
  double worst_lin = 0.0;
  double worst_tab = 0.0;
  for (double deg = -39.5; deg <= 39.5; deg += 0.5) {
    wheel.set_angle_deg(deg);
    const auto r = adc.read(kPotCh);
    const s::AngleSample a = lin.update(r);
    const s::AngleSample b = tab.update(r);
    ASSERT_TRUE(a.valid && b.valid) << deg;
    worst_lin = std::fmax(worst_lin, std::fabs(a.angle_deg.to_double() - deg));
    worst_tab = std::fmax(worst_tab, std::fabs(b.angle_deg.to_double() - deg));
  }
  EXPECT_GT(worst_lin, 1.0);
  EXPECT_LT(worst_tab, 0.35);  // piecewise-linear chord error of a cubic over 10 deg spans
}

TEST(SensorsSim, PotWiringFaultsFromTheSimulatedHarness) {
  sim::SimAdc adc(12U, 5.0, 3U);
  sim::SimPotParams p{};
  sim::SimPotentiometer wheel(adc, kPotCh, p);
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(pot_cal_for(p, adc)));
  wheel.set_angle_deg(5.0);
  ASSERT_TRUE(pot.sample(adc, kPotCh).valid);
  wheel.open_circuit();
  EXPECT_EQ(pot.sample(adc, kPotCh).fault, s::SensorFault::OpenCircuit);
  wheel.short_circuit();
  EXPECT_EQ(pot.sample(adc, kPotCh).fault, s::SensorFault::ShortCircuit);
  adc.force_status(kPotCh, tt::drivers::hal::AdcStatus::Error);
  EXPECT_EQ(pot.sample(adc, kPotCh).fault, s::SensorFault::AdcError);
  adc.force_status(kPotCh, tt::drivers::hal::AdcStatus::Ok);
  wheel.set_angle_deg(5.0);
  const s::AngleSample a = pot.sample(adc, kPotCh);
  EXPECT_TRUE(a.valid);
  EXPECT_NEAR(a.angle_deg.to_double(), 5.0, 0.1);
  EXPECT_EQ(pot.sample(adc, 7U).fault, s::SensorFault::AdcError);  // unwired channel
}

TEST(SensorsSim, DrawbarStuckDetectionUnderNoise) {
  sim::SimAdc adc(12U, 5.0, 11U);
  adc.set_noise_counts(kBarCh, 0.5);
  sim::SimInductiveParams ip{};
  sim::SimInductiveSensor drawbar(adc, kBarCh, ip);
  s::InductiveCalibration cal{};
  const double cpv = 4096.0 / 5.0;
  cal.zero_counts = static_cast<std::int32_t>(std::lround(ip.volts_at_zero * cpv));
  cal.gain_deg_per_count = Q16_16::from_double(1.0 / (ip.volts_per_deg * cpv));
  cal.min_valid_counts = static_cast<std::uint32_t>(0.45 * cpv);
  cal.max_valid_counts = static_cast<std::uint32_t>(4.55 * cpv);
  cal.stuck_band_counts = 3U;  // above the noise
  cal.stuck_samples = 20U;
  cal.recovery_samples = 2U;
  s::DrawbarAngleSensor bar;
  ASSERT_TRUE(bar.configure(cal));
  // Moving actuator: the angle ramps at 10 deg/s sampled at 100 Hz (3.3 counts/sample).
  double deg = -10.0;
  for (int i = 0; i < 200; ++i, deg += 0.1) {
    drawbar.set_angle_deg(deg);
    const s::AngleSample a = bar.sample(adc, kBarCh, true);
    if (i >= 2) {
      ASSERT_TRUE(a.valid) << i;
      EXPECT_NEAR(a.angle_deg.to_double(), deg, 0.2);
    }
  }
  EXPECT_EQ(bar.counters().stuck, 0U);
  // The sensor freezes while the actuator is still driven.
  drawbar.freeze();
  int first_stuck = -1;
  for (int i = 0; i < 40; ++i, deg += 0.1) {
    drawbar.set_angle_deg(deg);
    const s::AngleSample a = bar.sample(adc, kBarCh, true);
    if (first_stuck < 0 && a.fault == s::SensorFault::Stuck) {
      first_stuck = i;
    }
  }
  EXPECT_EQ(first_stuck, 19);  // after stuck_samples unchanged readings
  EXPECT_EQ(bar.counters().stuck, 1U);
  // Freed: clean recovery.
  drawbar.unfreeze();
  s::AngleSample a{};
  for (int i = 0; i < 5; ++i, deg -= 0.2) {
    drawbar.set_angle_deg(deg);
    a = bar.sample(adc, kBarCh, true);
  }
  EXPECT_TRUE(a.valid);
  EXPECT_GE(bar.counters().recoveries, 2U);
  // Signal loss.
  drawbar.signal_loss();
  EXPECT_EQ(bar.sample(adc, kBarCh, false).fault, s::SensorFault::OutOfRange);
}

TEST(SensorsSim, NoHeapPerSample) {
  sim::SimAdc adc(12U, 5.0, 5U);
  sim::SimPotentiometer wheel(adc, kPotCh, sim::SimPotParams{});
  s::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(pot_cal_for(sim::SimPotParams{}, adc)));
  tt::test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) {
    wheel.set_angle_deg(0.3 * i - 15.0);
    static_cast<void>(pot.sample(adc, kPotCh));
  }
  EXPECT_EQ(guard.allocations(), 0U);
}
