// Fixed-point PID: golden vectors (bit-exact digest, same on every target: this suite also
// runs under qemu-aarch64), agreement with a double-precision model of the same law,
// step responses against a simple actuator model, saturation, anti-windup, rate limit,
// deadband compensation, and the speed cascade.
#include "firmware/control/pid_fx.hpp"
#include "firmware/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace {

using tt::fw::PidFx;
using tt::fw::PidFxParams;
using tt::fw::PidGains;
using tt::fx::Q16_16;

constexpr double kDt = 0.01;

PidFxParams params(const PidGains& g) {
  PidFxParams p{};
  EXPECT_EQ(tt::fw::make_pid_params(g, kDt, p), tt::fw::PidConfigStatus::kOk);
  return p;
}

std::uint32_t lcg(std::uint32_t& s) {
  s = s * 1664525U + 1013904223U;
  return s;
}

/// FNV-1a over the raw outputs of a PID with every feature on, driven by a pseudo-random
/// reference/measurement sequence that visits saturation in both directions.
std::uint32_t pid_digest(std::uint32_t n, std::int32_t* first_outputs, std::uint32_t n_first) {
  PidGains g{2.5, 1.0, 0.05, -0.8, 0.9, 5.0, 0.12, 0.01};
  PidFx pid;
  pid.configure(params(g));
  std::uint32_t s = 0xC0FFEEU;
  std::uint32_t h = 2166136261U;
  for (std::uint32_t i = 0U; i < n; ++i) {
    const auto r = static_cast<std::int32_t>(lcg(s) % 80000U) - 40000;  // +-0.61 rad
    const auto y = static_cast<std::int32_t>(lcg(s) % 80000U) - 40000;
    const Q16_16 u = pid.update(Q16_16::from_raw(r), Q16_16::from_raw(y));
    if (i < n_first) {
      first_outputs[i] = u.raw;
    }
    const auto bits = static_cast<std::uint32_t>(u.raw);
    for (unsigned b = 0U; b < 4U; ++b) {
      h ^= (bits >> (8U * b)) & 0xFFU;
      h *= 16777619U;
    }
  }
  return h;
}

// Produced on the host; the same value must come out on aarch64 (qemu) and every other target.
constexpr std::uint32_t kGoldenPidDigest = 0x0A0F7E86U;

TEST(PidFx, GoldenDigestIsBitExact) {
  std::int32_t first[4]{};
  const std::uint32_t d = pid_digest(20000U, first, 4U);
  EXPECT_EQ(d, kGoldenPidDigest) << std::hex << d;
  // Repeatable within one run too (no hidden state).
  std::int32_t again[4]{};
  EXPECT_EQ(pid_digest(20000U, again, 4U), d);
}

/// Double-precision model of the same control law (no rounding): the fixed-point loop must
/// stay within a few LSB of it where nothing saturates.
TEST(PidFx, AgreesWithDoubleModelInTheLinearRange) {
  PidGains g{1.5, 2.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0};
  PidFx pid;
  pid.configure(params(g));
  double integ = 0.0;
  std::uint32_t s = 7U;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double r = static_cast<double>(static_cast<std::int32_t>(lcg(s) % 20000U) - 10000) / 65536.0;
    const double y = static_cast<double>(static_cast<std::int32_t>(lcg(s) % 20000U) - 10000) / 65536.0;
    const Q16_16 u = pid.update(Q16_16::from_double(r), Q16_16::from_double(y));
    integ += 2.0 * kDt * (r - y);
    const double u_ref = 1.5 * (r - y) + integ;
    worst = std::fmax(worst, std::fabs(u.to_double() - u_ref));
  }
  EXPECT_LT(worst, 4.0 / 65536.0 + 2000.0 * 1.0e-9);
}

/// Simple steering actuator: valve command -> angular rate (rate_max * u), with a valve
/// deadband (|u| < db does nothing) and 1 deg sensor quantisation.
struct Actuator {
  double angle = 0.0;
  double rate_max = 0.35;   // rad/s at full valve (20 deg/s)
  double deadband = 0.0;
  double step(double u) {
    double eff = 0.0;
    if (u > deadband) {
      eff = (u - deadband) / (1.0 - deadband);
    } else if (u < -deadband) {
      eff = (u + deadband) / (1.0 - deadband);
    }
    angle += rate_max * eff * kDt;
    return angle;
  }
  [[nodiscard]] double measured() const {
    constexpr double kDeg = 3.14159265358979 / 180.0;
    return std::round(angle / kDeg) * kDeg;
  }
};

struct StepResult {
  double overshoot_rad = 0.0;
  int settle_tick = -1;       // first tick after which |e| <= 1 deg stays true
  double final_angle = 0.0;
};

StepResult step_response(const PidGains& g, double db, double target, int ticks) {
  PidFx pid;
  pid.configure(params(g));
  Actuator act;
  act.deadband = db;
  StepResult res;
  constexpr double kTol = 3.14159265358979 / 180.0;
  for (int k = 0; k < ticks; ++k) {
    const Q16_16 u = pid.update(Q16_16::from_double(target), Q16_16::from_double(act.measured()));
    act.step(u.to_double());
    res.overshoot_rad = std::fmax(res.overshoot_rad, act.angle - target);
    if (std::fabs(act.angle - target) > kTol) {
      res.settle_tick = -1;
    } else if (res.settle_tick < 0) {
      res.settle_tick = k;
    }
  }
  res.final_angle = act.angle;
  return res;
}

TEST(PidFx, StepResponseSettlesWithoutBigOvershoot) {
  const tt::fw::LoopConfig defaults{};
  const PidGains g = defaults.steer_t;  // the firmware's default tractor steering gains
  const double target = 10.0 * 3.14159265358979 / 180.0;
  const StepResult r = step_response(g, 0.0, target, 400);  // 4 s
  ASSERT_GE(r.settle_tick, 0) << r.final_angle << " " << r.overshoot_rad;
  EXPECT_LT(r.settle_tick, 150);                        // within 1.5 s
  EXPECT_LT(r.overshoot_rad, 1.5 * 3.14159265358979 / 180.0);
}

TEST(PidFx, DeadbandCompensationRemovesTheStall) {
  // A 15 % valve deadband: without compensation the P action alone stalls once
  // kp * e < 0.15 and only the integrator (slowly) finishes; with compensation it settles sooner.
  const double target = 5.0 * 3.14159265358979 / 180.0;
  const PidGains plain{2.5, 0.2, 0.0, -1.0, 1.0, 10.0, 0.0, 0.0};
  PidGains comp = plain;
  comp.deadband = 0.15;
  comp.deadband_threshold = 0.005;
  const StepResult a = step_response(plain, 0.15, target, 300);
  const StepResult b = step_response(comp, 0.15, target, 300);
  ASSERT_GE(b.settle_tick, 0);
  EXPECT_TRUE(a.settle_tick < 0 || a.settle_tick > b.settle_tick);
}

TEST(PidFx, OutputSaturatesAndRateLimits) {
  const PidGains g{10.0, 0.0, 0.0, -0.5, 0.7, 2.0, 0.0, 0.0};  // 2 /s -> 0.02 per tick
  PidFx pid;
  pid.configure(params(g));
  const Q16_16 per_tick = pid.params().rate_per_tick;
  Q16_16 prev = Q16_16::zero();
  int ticks_to_max = -1;
  for (int k = 0; k < 100; ++k) {
    const Q16_16 u = pid.update(Q16_16::from_double(1.0), Q16_16::zero());
    EXPECT_LE(tt::fx::sub_sat(u, prev).raw, per_tick.raw);
    EXPECT_LE(u.raw, Q16_16::from_double(0.7).raw);
    if (ticks_to_max < 0 && u == Q16_16::from_double(0.7)) {
      ticks_to_max = k;
    }
    prev = u;
  }
  EXPECT_EQ(ticks_to_max, 34);  // 0.7 / 0.02 = 35 steps (index 34)
  EXPECT_TRUE(pid.saturated());
  for (int k = 0; k < 200; ++k) {
    const Q16_16 u = pid.update(Q16_16::from_double(-1.0), Q16_16::zero());
    EXPECT_GE(u.raw, Q16_16::from_double(-0.5).raw);
    EXPECT_GE(tt::fx::sub_sat(u, prev).raw, -per_tick.raw);
    prev = u;
  }
  EXPECT_EQ(prev, Q16_16::from_double(-0.5));
}

TEST(PidFx, AntiWindupBoundsIntegratorAndRecoversFast) {
  const PidGains g{1.0, 5.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0};
  PidFx pid;
  pid.configure(params(g));
  // 5 s of a large error the output cannot follow.
  for (int k = 0; k < 500; ++k) {
    static_cast<void>(pid.update(Q16_16::from_double(3.0), Q16_16::zero()));
  }
  EXPECT_TRUE(pid.saturated());
  EXPECT_LE(pid.integrator().raw, tt::fx::Q1_31::max().raw);
  EXPECT_LT(pid.integrator().to_double(), 1.0 + 1e-9);
  // Error reverses (-0.2): a wound-up integrator (~15 after 5 s) would keep the output at +1
  // for seconds; with conditional integration the output leaves saturation at once and
  // crosses zero within 1 s (integrator <= 1 - 0.2: gives 1 - 0.2 - 5 * 0.2 * t).
  int ticks_to_negative = -1;
  for (int k = 0; k < 300; ++k) {
    const Q16_16 u = pid.update(Q16_16::from_double(-0.2), Q16_16::zero());
    if (k == 0) {
      EXPECT_LT(u.to_double(), 1.0);
    }
    if (ticks_to_negative < 0 && u.raw < 0) {
      ticks_to_negative = k;
    }
  }
  ASSERT_GE(ticks_to_negative, 0);
  EXPECT_LE(ticks_to_negative, 100);
}

TEST(PidFx, DerivativeActsOnMeasurementOnly) {
  const PidGains g{0.0, 0.0, 0.1, -1.0, 1.0, 0.0, 0.0, 0.0};  // kd/dt = 10
  PidFx pid;
  pid.configure(params(g));
  EXPECT_EQ(pid.update(Q16_16::from_double(0.0), Q16_16::zero()).raw, 0);
  EXPECT_EQ(pid.update(Q16_16::from_double(0.5), Q16_16::zero()).raw, 0);   // set-point step: no kick
  const Q16_16 u = pid.update(Q16_16::from_double(0.5), Q16_16::from_double(0.01));
  EXPECT_EQ(u.raw, -10 * Q16_16::from_double(0.01).raw);  // -kd/dt * dy, exactly
}

TEST(PidFx, RejectsBadGains) {
  PidFxParams p{};
  EXPECT_EQ(tt::fw::make_pid_params(PidGains{-1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0}, kDt, p),
            tt::fw::PidConfigStatus::kBadGain);
  EXPECT_EQ(tt::fw::make_pid_params(PidGains{1.0, 200.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0}, kDt, p),
            tt::fw::PidConfigStatus::kBadGain);  // ki dt >= 1
  EXPECT_EQ(tt::fw::make_pid_params(PidGains{1.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0}, kDt, p),
            tt::fw::PidConfigStatus::kBadLimits);
  EXPECT_EQ(tt::fw::make_pid_params(PidGains{std::nan(""), 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0}, kDt, p),
            tt::fw::PidConfigStatus::kBadGain);
}

TEST(SpeedCascade, ReachesSpeedOnASimplePlant) {
  // Pedal actuator: pedal' = 2 * valve (full stroke in 0.5 s); vehicle: v' = (2 * pedal - v) / 1 s.
  tt::fw::SpeedCascade sc;
  sc.configure(params(PidGains{0.4, 0.2, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0}),
               params(PidGains{4.0, 1.0, 0.02, -1.0, 1.0, 20.0, 0.0, 0.0}));
  double pedal = 0.0;
  double v = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 20 s
    const Q16_16 u = sc.update(Q16_16::from_double(1.0), Q16_16::from_double(v), Q16_16::from_double(pedal));
    pedal = std::fmin(1.0, std::fmax(0.0, pedal + 2.0 * u.to_double() * kDt));
    v += (2.0 * pedal - v) * kDt;
  }
  EXPECT_NEAR(v, 1.0, 0.03);
  EXPECT_GE(sc.pedal_setpoint().raw, 0);
  // Safe stop: pedal driven back to zero.
  for (int k = 0; k < 300; ++k) {
    const Q16_16 u = sc.stop(Q16_16::from_double(pedal));
    pedal = std::fmin(1.0, std::fmax(0.0, pedal + 2.0 * u.to_double() * kDt));
  }
  EXPECT_LT(pedal, 0.01);
  EXPECT_EQ(sc.pedal_setpoint().raw, 0);
}

TEST(SpeedCascade, PresetAtEngageHoldsTheMeasuredPedal) {
  // Same plant as above, cruising at v = 1 m/s with the pedal at 0.5 (driven by hand). Engaging
  // with a reset cascade releases the pedal (set-point from 0); the preset keeps it (bumpless).
  const auto run = [](bool preset) {
    tt::fw::SpeedCascade sc;
    sc.configure(params(PidGains{0.4, 0.2, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0}),
                 params(PidGains{4.0, 1.0, 0.02, -1.0, 1.0, 20.0, 0.0, 0.0}));
    double pedal = 0.5;
    double v = 1.0;
    if (preset) {
      sc.preset(Q16_16::from_double(pedal));
      EXPECT_EQ(sc.pedal_setpoint().raw, Q16_16::from_double(pedal).raw);
    }
    double v_min = v;
    for (int k = 0; k < 300; ++k) {  // 3 s
      const Q16_16 u = sc.update(Q16_16::from_double(1.0), Q16_16::from_double(v), Q16_16::from_double(pedal));
      pedal = std::fmin(1.0, std::fmax(0.0, pedal + 2.0 * u.to_double() * kDt));
      v += (2.0 * pedal - v) * kDt;
      v_min = std::fmin(v_min, v);
    }
    return v_min;
  };
  EXPECT_GT(run(true), 0.98);  // bumpless: the speed stays within 2 %
  EXPECT_LT(run(false), 0.8);  // from a zero set-point: the dip this preset removes
}


// Every field of PidGains is validated on its own: one bad field (NaN, +-inf, out of range)
// in an otherwise valid set is rejected with the status of its group, and `out` is untouched.
struct BadField {
  const char* what;
  PidGains g;
  double dt;
  tt::fw::PidConfigStatus want;
};

TEST(PidFx, RejectsEachInvalidGainFieldAndLeavesParamsUntouched) {
  using S = tt::fw::PidConfigStatus;
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const PidGains ok{1.0, 1.0, 0.01, -0.8, 0.9, 5.0, 0.1, 0.01};
  auto with = [&](auto set) {
    PidGains g = ok;
    set(g);
    return g;
  };
  const BadField cases[] = {
      {"kp +inf", with([&](PidGains& g) { g.kp = inf; }), kDt, S::kBadGain},
      {"kp -inf", with([&](PidGains& g) { g.kp = -inf; }), kDt, S::kBadGain},
      {"ki nan", with([&](PidGains& g) { g.ki = nan; }), kDt, S::kBadGain},
      {"ki < 0", with([&](PidGains& g) { g.ki = -0.1; }), kDt, S::kBadGain},
      {"kd nan", with([&](PidGains& g) { g.kd = nan; }), kDt, S::kBadGain},
      {"kd < 0", with([&](PidGains& g) { g.kd = -0.01; }), kDt, S::kBadGain},
      {"dt nan", ok, nan, S::kBadGain},
      {"dt 0", ok, 0.0, S::kBadGain},
      {"dt < 0", ok, -0.01, S::kBadGain},
      {"out_min nan", with([&](PidGains& g) { g.out_min = nan; }), kDt, S::kBadLimits},
      {"out_max inf", with([&](PidGains& g) { g.out_max = inf; }), kDt, S::kBadLimits},
      {"out_min == out_max", with([&](PidGains& g) { g.out_min = g.out_max; }), kDt, S::kBadLimits},
      {"out_min < -1", with([&](PidGains& g) { g.out_min = -1.5; }), kDt, S::kBadLimits},
      {"out_max > 1", with([&](PidGains& g) { g.out_max = 1.5; }), kDt, S::kBadLimits},
      {"rate_max nan", with([&](PidGains& g) { g.rate_max = nan; }), kDt, S::kBadLimits},
      {"rate_max < 0", with([&](PidGains& g) { g.rate_max = -1.0; }), kDt, S::kBadLimits},
      {"deadband nan", with([&](PidGains& g) { g.deadband = nan; }), kDt, S::kBadLimits},
      {"deadband < 0", with([&](PidGains& g) { g.deadband = -0.1; }), kDt, S::kBadLimits},
      {"deadband >= 1", with([&](PidGains& g) { g.deadband = 1.0; }), kDt, S::kBadLimits},
      {"threshold inf", with([&](PidGains& g) { g.deadband_threshold = inf; }), kDt, S::kBadLimits},
      {"threshold < 0", with([&](PidGains& g) { g.deadband_threshold = -0.01; }), kDt, S::kBadLimits},
  };
  const PidFxParams sentinel = params(PidGains{0.5, 0.0, 0.0, -0.25, 0.25, 0.0, 0.0, 0.0});
  for (const BadField& c : cases) {
    PidFxParams p = sentinel;
    EXPECT_EQ(tt::fw::make_pid_params(c.g, c.dt, p), c.want) << c.what;
    EXPECT_EQ(p.kp.raw, sentinel.kp.raw) << c.what;
    EXPECT_EQ(p.out_max.raw, sentinel.out_max.raw) << c.what;
  }
  PidFxParams p{};
  EXPECT_EQ(tt::fw::make_pid_params(ok, kDt, p), S::kOk);  // the base set itself is valid
}

}  // namespace
