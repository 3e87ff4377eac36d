// Test doubles for the firmware tests: a manual cycle clock, a scripted estimator and
// controller, and a sensor-input builder.
#pragma once

#include <cstdint>

#include "base/perf_counter.hpp"
#include "firmware/est_ctrl.hpp"
#include "firmware/messages.hpp"

namespace tt::test {

/// A cycle clock the test advances by hand (1 tick = 1 us).
struct ManualClock {
  static std::uint32_t& ticks() {
    static std::uint32_t t = 0U;
    return t;
  }
  static std::uint32_t now() { return ticks(); }
  static perf::CycleClock clock() { return perf::CycleClock{&ManualClock::now, 1000000U}; }
};

/// Estimator double: returns a scripted status and an estimate built from the measurement
/// (positions from GNSS when valid, headings from the given values).
class FakeEstimator final : public fw::IEstimator {
 public:
  solver::Status prepare_status = solver::Status::kOk;
  solver::Status feedback_status = solver::Status::kOk;
  fw::EstimateMsg next{};
  bool follow_gnss = true;
  std::uint32_t prepares = 0U;
  std::uint32_t feedbacks = 0U;
  std::uint32_t resets = 0U;
  std::uint32_t burn_ticks = 0U;   ///< advance the manual clock by this much per feedback

  solver::Status prepare() noexcept override {
    ++prepares;
    return prepare_status;
  }
  fw::EstimatorMeasurement last_meas{};  ///< what the last feedback() was given
  solver::Status feedback(const fw::EstimatorMeasurement& m, fw::EstimateMsg& out) noexcept override {
    ++feedbacks;
    last_meas = m;
    ManualClock::ticks() += burn_ticks;
    out = next;
    if (follow_gnss && (m.valid_mask & fw::kYTractorPos) != 0U) {
      out.x[0] = m.y[0];
      out.x[1] = m.y[1];
    }
    if (follow_gnss && (m.valid_mask & fw::kYTrailerPos) != 0U) {
      out.x[3] = m.y[2];
      out.x[4] = m.y[3];
    }
    out.converged = true;
    return feedback_status;
  }
  void reset() noexcept override { ++resets; }
  fw::SolverTimes times() const noexcept override { return fw::SolverTimes{1U, 2U, 3U}; }
};

/// Controller double: plan u[j] = (base_t + j * step, base_i - j * step).
class FakeController final : public fw::IController {
 public:
  solver::Status prepare_status = solver::Status::kOk;
  solver::Status feedback_status = solver::Status::kOk;
  fw::Real base_t = 0.1F;
  fw::Real base_i = -0.05F;
  fw::Real step = 0.01F;
  fw::Real poison = 0.0F;          ///< if non-zero, written into u[0][0] (e.g. NaN, 10 rad)
  bool use_poison = false;
  std::uint8_t nodes = static_cast<std::uint8_t>(fw::kN);
  std::uint32_t prepares = 0U;
  std::uint32_t feedbacks = 0U;
  fw::ControlRequest last_req{};
  std::uint32_t burn_ticks = 0U;

  solver::Status prepare() noexcept override {
    ++prepares;
    return prepare_status;
  }
  solver::Status feedback(const fw::ControlRequest& req, fw::ControlPlan& plan) noexcept override {
    ++feedbacks;
    ManualClock::ticks() += burn_ticks;
    last_req = req;
    for (int j = 0; j < fw::kN; ++j) {
      plan.u[j][0] = base_t + static_cast<fw::Real>(j) * step;
      plan.u[j][1] = base_i - static_cast<fw::Real>(j) * step;
    }
    if (use_poison) {
      plan.u[0][0] = poison;
    }
    plan.valid_nodes = nodes;
    return feedback_status;
  }
  void reset() noexcept override {}
  fw::SolverTimes times() const noexcept override { return fw::SolverTimes{4U, 5U, 6U}; }
};

/// Healthy inputs at time now_us (GNSS every 200 ms with seq = now / 200 ms).
inline fw::SensorInputs healthy_inputs(std::uint64_t now_us, fw::Real x = 0.0F, fw::Real y = 0.0F) {
  fw::SensorInputs in{};
  in.gnss.t_us = (now_us / 200000U) * 200000U;
  in.gnss.seq = static_cast<std::uint32_t>(now_us / 200000U) + 1U;
  in.gnss.quality = fw::FixQuality::kRtkFixed;
  in.gnss.tractor_valid = true;
  in.gnss.trailer_valid = true;
  in.gnss.x_t_m = x;
  in.gnss.y_t_m = y;
  in.gnss.x_i_m = x - 2.5F;
  in.gnss.y_i_m = y;
  in.steer.t_us = now_us;
  in.steer.delta_t_valid = true;
  in.steer.delta_i_valid = true;
  in.steer.beta_valid = true;
  in.speed.t_us = now_us;
  in.speed.speed_valid = true;
  in.speed.pedal_valid = true;
  in.speed.v_mps = 0.0F;
  in.speed.pedal_pos = 0.0F;
  in.can.last_rx_us = now_us;
  return in;
}

}  // namespace tt::test
