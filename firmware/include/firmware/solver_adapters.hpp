// Bindings of the real solvers to the 5 Hz task's interfaces (est_ctrl.hpp):
//   MheAdapter  -> tt::solver::Mhe<float>   (solver/mhe.hpp)
//   NmpcAdapter -> tt::solver::Nmpc<float>  (solver/nmpc.hpp)
// The adapters only convert between the firmware's plain message arrays and the solvers'
// fixed-size Eigen types; no logic beyond that (the fallback lives in EstCtrlTask).
#pragma once

#include "base/perf_counter.hpp"
#include "firmware/est_ctrl.hpp"
#include "solver/mhe.hpp"
#include "solver/nmpc.hpp"

namespace tt::fw {

static_assert(solver::kNx == kNx && solver::kNu == kNu && solver::kNp == kNp && solver::kN == kN,
              "firmware message sizes must match the solver dimensions");
static_assert(solver::mhe::kNy == kNy, "estimator measurement size");

class MheAdapter final : public IEstimator {
 public:
  using Solver = solver::Mhe<float>;

  /// Configure (the clock is copied; the solver keeps a reference to the copy).
  [[nodiscard]] solver::Status init(const solver::MheSettings<float>& s, const perf::CycleClock& clk) noexcept;
  [[nodiscard]] solver::Status prepare() noexcept override;
  [[nodiscard]] solver::Status feedback(const EstimatorMeasurement& m, EstimateMsg& out) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] SolverTimes times() const noexcept override;
  [[nodiscard]] const Solver& solver() const noexcept { return mhe_; }

 private:
  Solver mhe_{};
  solver::MheSettings<float> settings_{};
  perf::CycleClock clk_{};
  bool initialised_ = false;
};

class NmpcAdapter final : public IController {
 public:
  using Solver = solver::Nmpc<float>;

  [[nodiscard]] solver::Status init(const solver::NmpcSettings& s, const perf::CycleClock& clk) noexcept;
  [[nodiscard]] solver::Status prepare() noexcept override;
  /// The solver holds uref constant over the horizon: the per-node input references of the
  /// request are averaged (equal to every node for the paper's generator).
  [[nodiscard]] solver::Status feedback(const ControlRequest& req, ControlPlan& plan) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] SolverTimes times() const noexcept override;
  [[nodiscard]] const Solver& solver() const noexcept { return nmpc_; }

 private:
  Solver nmpc_{};
  solver::State<float> x0_{};
  solver::Params<float> p_{};
  solver::StateRefs<float> xref_{};
  solver::Input<float> uref_{};
  solver::Input<float> u0_{};
  bool initialised_ = false;
};

}  // namespace tt::fw
