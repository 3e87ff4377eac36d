// Fixed-point PID for the 100 Hz loops (PX4 src/lib/pid style: a plain class, dt folded into
// the gains at configuration, no I/O). All arithmetic is the saturating Q16.16 / Q1.31 of
// base/fixed_point.hpp, so a given input sequence gives the same integer outputs on every
// target (golden-vector tests in host_tests/firmware/control/).
//
//   e      = r - y                                      (Q16.16, saturating)
//   P      = kp * e
//   I     += ki_dt * e      (Q1.31 accumulator, clamped to [out_min, out_max]; conditional
//                            integration: frozen while the output is saturated and e pushes
//                            further into saturation -> anti-windup)
//   D      = -kd_over_dt * (y - y_prev)                 (on the measurement: no set-point kick)
//   u_lin  = P + I + D
//   u_db   = u_lin + sign(u_lin) * deadband  if |u_lin| > deadband_threshold, else u_lin
//   u_sat  = clamp(u_db, out_min, out_max)
//   u      = u_prev + clamp(u_sat - u_prev, -rate_per_tick, +rate_per_tick)
#pragma once

#include <cstdint>

#include "base/fixed_point.hpp"

namespace tt::fw {

/// Gains and limits in engineering units (converted once by PidFx::configure()).
struct PidGains {
  double kp = 0.0;               ///< [output / input]
  double ki = 0.0;               ///< [output / (input s)]
  double kd = 0.0;               ///< [output s / input]
  double out_min = -1.0;         ///< output saturation (within [-1, 1] for valve commands)
  double out_max = 1.0;
  double rate_max = 0.0;         ///< max |du/dt| [output / s]; 0 = no rate limit
  double deadband = 0.0;         ///< valve deadband to compensate [output]; 0 = off
  double deadband_threshold = 0.0;  ///< |u| below which no compensation is added [output]
};

/// The same gains in the loop's fixed-point form (dt folded in).
struct PidFxParams {
  fx::Q16_16 kp{};
  fx::Q1_31 ki_dt{};             ///< ki * dt (must be < 1)
  fx::Q16_16 kd_over_dt{};       ///< kd / dt
  fx::Q16_16 out_min{};
  fx::Q16_16 out_max{};
  fx::Q16_16 rate_per_tick{};    ///< rate_max * dt; raw 0 = no limit
  fx::Q16_16 deadband{};
  fx::Q16_16 deadband_threshold{};
};

enum class PidConfigStatus : std::uint8_t { kOk = 0, kBadLimits, kBadGain };

/// Convert engineering gains at sample time dt [s] (at init only; uses double).
[[nodiscard]] PidConfigStatus make_pid_params(const PidGains& g, double dt_s, PidFxParams& out) noexcept;

class PidFx {
 public:
  void configure(const PidFxParams& p) noexcept {
    p_ = p;
    reset();
  }
  /// Clear the integrator, derivative memory and rate-limiter state (output 0).
  void reset() noexcept {
    integ_ = fx::Q1_31::zero();
    y_prev_ = fx::Q16_16::zero();
    u_prev_ = fx::Q16_16::zero();
    have_prev_ = false;
    saturated_ = false;
  }
  /// Hold the output at `u` (bumpless re-engage: integrator preset to u).
  void preset(fx::Q16_16 u) noexcept;

  /// One sample. Returns the command.
  fx::Q16_16 update(fx::Q16_16 ref, fx::Q16_16 meas) noexcept;

  [[nodiscard]] fx::Q16_16 output() const noexcept { return u_prev_; }
  [[nodiscard]] fx::Q1_31 integrator() const noexcept { return integ_; }
  [[nodiscard]] bool saturated() const noexcept { return saturated_; }
  [[nodiscard]] const PidFxParams& params() const noexcept { return p_; }

 private:
  PidFxParams p_{};
  fx::Q1_31 integ_{};
  fx::Q16_16 y_prev_{};
  fx::Q16_16 u_prev_{};
  bool have_prev_ = false;
  bool saturated_ = false;
};

/// Q16.16 value times a Q1.31 factor, result in Q1.31 (rounded, saturated).
constexpr fx::Q1_31 mul_q16_q31_to_q31(fx::Q16_16 a, fx::Q1_31 b) noexcept {
  const std::int64_t p = static_cast<std::int64_t>(a.raw) * static_cast<std::int64_t>(b.raw);  // Q47, |p| < 2^62
  return fx::Q1_31::from_raw(fx::detail::saturate<std::int32_t>(fx::detail::round_shift_right(p, 16U)));
}

/// Cascaded speed loop (paper IV-A): outer PID speed -> pedal set-point, inner PID pedal
/// position -> valve command.
class SpeedCascade {
 public:
  void configure(const PidFxParams& outer, const PidFxParams& inner) noexcept {
    outer_.configure(outer);
    inner_.configure(inner);
  }
  void reset() noexcept {
    outer_.reset();
    inner_.reset();
  }
  /// Bumpless transfer at engage: the outer loop's output (the pedal set-point) starts from
  /// the measured pedal position, so the inner loop holds the pedal where the operator left it
  /// instead of releasing it towards a zero set-point (docs/ctl.md).
  void preset(fx::Q16_16 pedal) noexcept {
    outer_.preset(pedal);
    inner_.reset();
    pedal_sp_ = outer_.output();
  }
  /// speed_ref, speed [m/s]; pedal [0, 1]. Returns the valve command.
  fx::Q16_16 update(fx::Q16_16 speed_ref, fx::Q16_16 speed, fx::Q16_16 pedal) noexcept {
    pedal_sp_ = outer_.update(speed_ref, speed);
    return inner_.update(pedal_sp_, pedal);
  }
  /// Drive the pedal to zero directly (safe stop): the outer loop is held at 0.
  fx::Q16_16 stop(fx::Q16_16 pedal) noexcept {
    outer_.reset();
    pedal_sp_ = fx::Q16_16::zero();
    return inner_.update(pedal_sp_, pedal);
  }
  [[nodiscard]] fx::Q16_16 pedal_setpoint() const noexcept { return pedal_sp_; }
  [[nodiscard]] const PidFx& outer() const noexcept { return outer_; }
  [[nodiscard]] const PidFx& inner() const noexcept { return inner_; }

 private:
  PidFx outer_{};
  PidFx inner_{};
  fx::Q16_16 pedal_sp_{};
};

}  // namespace tt::fw
