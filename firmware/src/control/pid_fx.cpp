#include "firmware/control/pid_fx.hpp"

namespace tt::fw {

namespace {
bool finite(double v) noexcept { return v == v && v < 1.0e300 && v > -1.0e300; }
}  // namespace

PidConfigStatus make_pid_params(const PidGains& g, double dt_s, PidFxParams& out) noexcept {
  if (!finite(g.kp) || !finite(g.ki) || !finite(g.kd) || !finite(dt_s) || dt_s <= 0.0 || g.kp < 0.0 ||
      g.ki < 0.0 || g.kd < 0.0 || g.ki * dt_s >= 1.0) {
    return PidConfigStatus::kBadGain;
  }
  if (!finite(g.out_min) || !finite(g.out_max) || g.out_min >= g.out_max || g.out_min < -1.0 || g.out_max > 1.0 ||
      !finite(g.rate_max) || g.rate_max < 0.0 || !finite(g.deadband) || g.deadband < 0.0 || g.deadband >= 1.0 ||
      !finite(g.deadband_threshold) || g.deadband_threshold < 0.0) {
    return PidConfigStatus::kBadLimits;
  }
  out.kp = fx::Q16_16::from_double(g.kp);
  out.ki_dt = fx::Q1_31::from_double(g.ki * dt_s);
  out.kd_over_dt = fx::Q16_16::from_double(g.kd / dt_s);
  out.out_min = fx::Q16_16::from_double(g.out_min);
  out.out_max = fx::Q16_16::from_double(g.out_max);
  out.rate_per_tick = fx::Q16_16::from_double(g.rate_max * dt_s);
  out.deadband = fx::Q16_16::from_double(g.deadband);
  out.deadband_threshold = fx::Q16_16::from_double(g.deadband_threshold);
  return PidConfigStatus::kOk;
}

void PidFx::preset(fx::Q16_16 u) noexcept {
  const fx::Q16_16 c = fx::clamp(u, p_.out_min, p_.out_max);
  integ_ = fx::convert<fx::Q1_31>(c);
  u_prev_ = c;
  have_prev_ = false;
  saturated_ = false;
}

fx::Q16_16 PidFx::update(fx::Q16_16 ref, fx::Q16_16 meas) noexcept {
  const fx::Q16_16 e = fx::sub_sat(ref, meas);
  const fx::Q16_16 p_term = fx::mul_sat(p_.kp, e);
  fx::Q16_16 d_term = fx::Q16_16::zero();
  if (have_prev_) {
    d_term = fx::neg_sat(fx::mul_sat(p_.kd_over_dt, fx::sub_sat(meas, y_prev_)));
  }
  y_prev_ = meas;
  have_prev_ = true;

  // Candidate integrator; conditional integration decides below whether it is kept.
  const fx::Q1_31 inc = mul_q16_q31_to_q31(e, p_.ki_dt);
  const fx::Q1_31 i_lo = fx::convert<fx::Q1_31>(p_.out_min);
  const fx::Q1_31 i_hi = fx::convert<fx::Q1_31>(p_.out_max);
  const fx::Q1_31 i_new = fx::clamp(fx::add_sat(integ_, inc), i_lo, i_hi);

  auto shape = [this](fx::Q16_16 u_lin) {
    fx::Q16_16 u = u_lin;
    if (p_.deadband.raw > 0 && fx::abs_sat(u_lin) > p_.deadband_threshold) {
      u = u_lin.raw > 0 ? fx::add_sat(u_lin, p_.deadband) : fx::sub_sat(u_lin, p_.deadband);
    }
    return u;
  };
  const fx::Q16_16 u_try = shape(fx::add_sat(fx::add_sat(p_term, fx::convert<fx::Q16_16>(i_new)), d_term));
  const bool sat_hi = u_try > p_.out_max;
  const bool sat_lo = u_try < p_.out_min;
  // Anti-windup: keep the new integrator unless it pushes further into the saturated side.
  const bool freeze = (sat_hi && inc.raw > 0) || (sat_lo && inc.raw < 0);
  fx::Q16_16 u_sat = u_try;
  if (!freeze) {
    integ_ = i_new;
  } else {
    u_sat = shape(fx::add_sat(fx::add_sat(p_term, fx::convert<fx::Q16_16>(integ_)), d_term));
  }
  saturated_ = sat_hi || sat_lo;
  u_sat = fx::clamp(u_sat, p_.out_min, p_.out_max);

  fx::Q16_16 u = u_sat;
  if (p_.rate_per_tick.raw > 0) {
    const fx::Q16_16 du = fx::clamp(fx::sub_sat(u_sat, u_prev_), fx::neg_sat(p_.rate_per_tick), p_.rate_per_tick);
    u = fx::add_sat(u_prev_, du);
  }
  u_prev_ = u;
  return u;
}

}  // namespace tt::fw
