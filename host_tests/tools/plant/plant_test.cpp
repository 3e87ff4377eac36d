// Tests of the independent plant (tools/plant): chain geometry, steady articulation against
// the analytic value, the trailer's no-slip constraint, actuator behaviour, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/plant.hpp"

namespace tt::plant {
namespace {

PlantParams quiet_params(const Geometry& g) {
  PlantParams p{};
  p.geometry = g;
  p.terrain.slip_mean = 0.0;
  p.terrain.slip_sigma = 0.0;
  p.terrain.sliding_sigma = 0.0;
  p.terrain.roll_sigma = 0.0;
  p.gps.noise_sigma = 0.0;
  p.gps.bias_sigma = 0.0;
  p.speed.encoder_sigma = 0.0;
  p.speed.pedal_noise = 0.0;
  for (auto* a : {&p.tractor_actuator, &p.trailer_actuator}) {
    a->deadband = 0.0;
    a->backlash = 0.0;
  }
  p.tractor_steer_sensor.offset = 0.0;
  p.trailer_steer_sensor.offset = 0.0;
  return p;
}

// Closed-loop P on the true angle: enough to hold an actuator at a set angle in tests.
PlantCommand hold(const Plant& plant, double delta_t, double delta_i, double pedal = 0.0) {
  const Truth& tr = plant.truth();
  PlantCommand c{};
  c.tractor_valve = std::clamp(20.0 * (delta_t - tr.delta_t), -1.0, 1.0);
  c.trailer_valve = std::clamp(20.0 * (delta_i - tr.delta_i), -1.0, 1.0);
  c.pedal_valve = pedal;
  return c;
}

class SteadyArticulation : public ::testing::TestWithParam<int> {};

TEST_P(SteadyArticulation, MatchesAnalyticValueOnTenMetreCircle) {
  const Geometry g = GetParam() == 0 ? Geometry::reading_a() : Geometry::reading_b();
  const PlantParams p = quiet_params(g);
  constexpr double kR = 10.0;
  Plant plant(p, InitialState{0.0, 0.0, 0.0, 0.0, 1.0});
  const double delta = std::atan(g.wheelbase / kR);
  for (int k = 0; k < 60000; ++k) {  // 60 s at 1 m/s: about one lap, many trailer lengths
    plant.step(hold(plant, delta, 0.0));
  }
  const Truth& tr = plant.truth();
  EXPECT_NEAR(tr.delta_t, delta, 1e-3);
  const double expected = steady_articulation(g, kR);
  EXPECT_NEAR(tr.theta - tr.psi, expected, 0.05 * kDeg);
  // about 14 deg, not the 1.2 deg the printed eq. (1) predicts (PAPER-NOTES item 1)
  EXPECT_GT(tr.theta - tr.psi, 13.0 * kDeg);
  EXPECT_LT(tr.theta - tr.psi, 14.5 * kDeg);
  // the rear axle runs on the circle of radius R: yaw rate = v / R
  EXPECT_NEAR(tr.yaw_rate, tr.speed / kR, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(BothHitchReadings, SteadyArticulation, ::testing::Values(0, 1));

TEST(PlantChain, HolonomicLinksAndTrailerAxleDoesNotSlideSideways) {
  const Geometry g = Geometry::reading_a();
  Plant plant(quiet_params(g), InitialState{0.0, 0.0, 0.3, 0.0, 1.0});
  double max_lat = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double t = 0.001 * k;
    const Truth before = plant.truth();
    plant.step(hold(plant, 0.4 * std::sin(0.5 * t), 0.3 * std::sin(0.3 * t + 1.0)));
    const Truth& tr = plant.truth();
    ASSERT_NEAR(std::hypot(tr.hitch_x - tr.x, tr.hitch_y - tr.y), g.hitch_offset, 1e-9);
    ASSERT_NEAR(std::hypot(tr.joint_x - tr.hitch_x, tr.joint_y - tr.hitch_y), g.drawbar, 1e-9);
    ASSERT_NEAR(std::hypot(tr.trailer_x - tr.joint_x, tr.trailer_y - tr.joint_y), g.trailer_length, 1e-9);
    // finite-difference velocity of the trailer axle, component across the trailer
    const double vx = (tr.trailer_x - before.trailer_x) / 0.001;
    const double vy = (tr.trailer_y - before.trailer_y) / 0.001;
    const double psi = 0.5 * (tr.psi + before.psi);
    const double lat = -vx * std::sin(psi) + vy * std::cos(psi);
    max_lat = std::max(max_lat, std::fabs(lat));
  }
  EXPECT_LT(max_lat, 2e-3);  // m/s, integration error of the 1 ms midpoint step
  EXPECT_GT(std::fabs(plant.truth().beta), 0.0);
}

TEST(PlantChain, LeftSteerFirstSwingsTheHitchRight) {
  // Derived (PAPER-NOTES item 1): the hitch behind the rear axle moves opposite to the turn.
  Plant plant(quiet_params(Geometry::reading_a()), InitialState{0.0, 0.0, 0.0, 0.0, 1.0});
  for (int k = 0; k < 1500; ++k) {
    plant.step(hold(plant, 0.5, 0.0));
  }
  EXPECT_GT(plant.truth().theta, 0.0);
  EXPECT_GT(plant.truth().beta, 0.0);      // tractor turned left relative to the drawbar
  EXPECT_LT(plant.truth().hitch_y, 0.0);   // RJ1 swung to the right of the start line
}

TEST(Actuator, DeadTimeThenLagThenRateLimit) {
  ActuatorParams p{};
  p.dead_time = 0.1;
  p.valve_lag = 0.05;
  p.deadband = 0.0;
  p.backlash = 0.0;
  p.rate_max = 20.0 * kDeg;
  Actuator a(p, 0.001, 0.0);
  for (int k = 0; k < 100; ++k) {  // the first 100 steps see only the delayed zeros
    EXPECT_EQ(a.step(1.0), 0.0) << k;
  }
  for (int k = 0; k < 1000; ++k) {
    a.step(1.0);
  }
  EXPECT_NEAR(a.rate(), p.rate_max, 1e-6);  // saturated at the rate limit
  // 1 s of full command after the dead time: rate_max * (1 - lag) within the lag transient
  EXPECT_NEAR(a.angle(), p.rate_max * (1.0 - 0.05), 0.002);
}

TEST(Actuator, DeadbandSwallowsSmallCommandsAndRescalesLargeOnes) {
  EXPECT_EQ(apply_deadband(0.1, 0.15), 0.0);
  EXPECT_EQ(apply_deadband(-0.15, 0.15), 0.0);
  EXPECT_NEAR(apply_deadband(0.575, 0.15), 0.5, 1e-12);
  EXPECT_NEAR(apply_deadband(-2.0, 0.15), -1.0, 1e-12);
  ActuatorParams p{};
  p.dead_time = 0.0;
  Actuator a(p, 0.001, 0.0);
  for (int k = 0; k < 2000; ++k) {
    a.step(0.14);
  }
  EXPECT_EQ(a.angle(), 0.0);
}

TEST(Actuator, BacklashLosesMotionOnReversal) {
  ActuatorParams p{};
  p.dead_time = 0.0;
  p.deadband = 0.0;
  p.valve_lag = 0.0;
  p.backlash = 1.0 * kDeg;
  p.rate_max = 10.0 * kDeg;
  Actuator a(p, 0.001, 0.0);
  for (int k = 0; k < 500; ++k) {
    a.step(1.0);  // +5 deg of cylinder travel
  }
  EXPECT_NEAR(a.cylinder(), 5.0 * kDeg, 1e-9);
  EXPECT_NEAR(a.angle(), 4.5 * kDeg, 1e-9);   // dragged half the play behind
  for (int k = 0; k < 100; ++k) {
    a.step(-1.0);  // 1 deg back: exactly the play, the wheel does not move
  }
  EXPECT_NEAR(a.cylinder(), 4.0 * kDeg, 1e-9);
  EXPECT_NEAR(a.angle(), 4.5 * kDeg, 1e-9);
  for (int k = 0; k < 100; ++k) {
    a.step(-1.0);
  }
  EXPECT_NEAR(a.angle(), 3.5 * kDeg, 1e-9);
}

TEST(Sensors, SteeringQuantisedToOneDegreeWithOffset) {
  PlantParams p = quiet_params(Geometry::reading_a());
  p.tractor_steer_sensor.offset = 0.3 * kDeg;
  Plant plant(p, InitialState{});
  for (int k = 0; k < 3000; ++k) {
    plant.step(hold(plant, 10.2 * kDeg, 0.0));
  }
  const SensorFrame s = plant.take_sensors();
  EXPECT_NEAR(s.steer_tractor, 10.0 * kDeg, 1e-12);  // 10.5 deg rounds to 10 or 11
  const double steps = s.steer_tractor / kDeg;
  EXPECT_NEAR(steps, std::round(steps), 1e-9);
}

TEST(Sensors, GpsAtFiveHertzWithLatencyAndScheduledDropouts) {
  PlantParams p = quiet_params(Geometry::reading_a());
  p.gps.dropped_epochs = {3, 4, 10};
  p.gps.latency = 0.05;
  Plant plant(p, InitialState{0.0, 0.0, 0.0, 0.0, 1.0});
  int fixes = 0;
  int invalid = 0;
  double first_delivery = -1.0;
  for (int k = 0; k < 3000; ++k) {  // 3 s: epochs 0..15
    plant.step(hold(plant, 0.0, 0.0));
    const SensorFrame s = plant.take_sensors();
    if (s.gps_new) {
      if (first_delivery < 0.0) {
        first_delivery = s.time;
      }
      ++fixes;
      invalid += s.gps.valid ? 0 : 1;
      if (s.gps.valid) {
        // no noise configured: the fix is the antenna at the epoch (straight at 1 m/s)
        EXPECT_NEAR(s.gps.tractor_x, s.gps.time, 2e-3);
      }
    }
  }
  EXPECT_NEAR(first_delivery, 0.05, 1.5e-3);
  EXPECT_EQ(fixes, 15);  // epochs 0..14 delivered by 2.95 s; epoch 15 arrives at 3.05 s
  EXPECT_EQ(invalid, 3);
}

TEST(Sensors, DropoutScheduleHasExactCountAndBursts) {
  const auto d = make_dropout_schedule(871, 25, 7, {{400, 4}}, Rng(5, 99));
  EXPECT_EQ(d.size(), 11U);
  for (std::uint32_t k = 400; k < 404; ++k) {
    EXPECT_TRUE(std::binary_search(d.begin(), d.end(), k));
  }
  for (auto k : d) {
    EXPECT_GE(k, 25U);
  }
}

Truth run_noisy(std::uint64_t seed) {
  PlantParams p{};
  p.seed = seed;
  p.terrain.wet_patches.push_back(WetPatch{Box{5.0, -5.0, 15.0, 5.0}, 0.15, 2.0});
  Plant plant(p, InitialState{0.0, 0.0, 0.0, 0.0, 1.0});
  double sum = 0.0;
  for (int k = 0; k < 20000; ++k) {
    plant.step(hold(plant, 0.1 * std::sin(0.001 * k), 0.0));
    const SensorFrame s = plant.take_sensors();
    sum += s.wheel_speed + (s.gps_new ? s.gps.tractor_y : 0.0);
  }
  Truth t = plant.truth();
  t.time = sum;  // fold the sensor stream into the comparison
  return t;
}

TEST(PlantDeterminism, SameSeedSameRunDifferentSeedDifferentRun) {
  const Truth a = run_noisy(42);
  const Truth b = run_noisy(42);
  const Truth c = run_noisy(43);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.psi, b.psi);
  EXPECT_EQ(a.time, b.time);
  EXPECT_NE(a.y, c.y);
  EXPECT_NE(a.time, c.time);
}

TEST(PlantTerrain, WetPatchRaisesSlip) {
  PlantParams p = quiet_params(Geometry::reading_a());
  p.terrain.slip_mean = 0.05;
  p.terrain.wet_patches.push_back(WetPatch{Box{5.0, -5.0, 15.0, 5.0}, 0.15, 2.0});
  Plant plant(p, InitialState{0.0, 0.0, 0.0, 0.0, 1.0});
  double slip_before = 0.0;
  for (int k = 0; k < 12000; ++k) {
    plant.step(hold(plant, 0.0, 0.0));
    if (k == 2000) {
      slip_before = plant.truth().slip;
    }
  }
  EXPECT_NEAR(slip_before, 0.05, 1e-12);
  EXPECT_GT(plant.truth().x, 5.0);
  EXPECT_LT(plant.truth().x, 15.0);
  EXPECT_NEAR(plant.truth().slip, 0.20, 1e-12);
}

TEST(PlantParamsCheck, RejectsBadStep) {
  PlantParams p{};
  p.dt = 0.0;
  EXPECT_THROW(Plant(p, InitialState{}), std::invalid_argument);
}

}  // namespace
}  // namespace tt::plant
