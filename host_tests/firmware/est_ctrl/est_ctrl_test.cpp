// The 5 Hz estimator + controller task with solver doubles: snapshot -> measurement, the
// normal path, the fallback (hold the last valid plan's next input, bounded), faults, and
// that no NaN or out-of-bounds value is ever published.
#include "firmware/est_ctrl.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fw_fakes.hpp"

namespace {

using tt::fw::EstCtrlTask;
using tt::fw::RefSource;
using tt::fw::SensorSnapshot;
using tt::solver::Status;
using tt::test::FakeController;
using tt::test::FakeEstimator;

struct Rig {
  tt::fw::Path path;
  FakeEstimator est;
  FakeController ctrl;
  EstCtrlTask task;
  SensorSnapshot snap{};
  std::uint64_t now = 0U;
  tt::fw::VehicleGeometry geo{};

  Rig() {
    EXPECT_EQ(path.build(tt::fw::make_straight(200.0F)), tt::fw::PathStatus::kOk);
    configure(tt::fw::EstCtrlConfig{});
    est.next.v_mps = 1.0F;
    snap.gnss.quality = tt::fw::FixQuality::kRtkFixed;
    snap.gnss.tractor_valid = true;
    snap.gnss.trailer_valid = true;
    snap.steer.delta_t_valid = true;
    snap.steer.delta_i_valid = true;
    snap.steer.beta_valid = true;
    snap.speed.speed_valid = true;
    snap.speed.v_mps = 1.0F;
  }
  void configure(const tt::fw::EstCtrlConfig& c) {
    task.configure(c, tt::fw::GuidanceConfig{}, geo, &path);
    task.bind(&est, &ctrl);
  }
  /// Next 5 Hz tick: time and (optionally) a new fix 0.2 m further on, 30 ms old.
  void advance(bool new_fix = true) {
    now += 200000U;
    if (new_fix) {
      ++snap.gnss.seq;
      snap.gnss.t_us = now - 30000U;  // fix 30 ms old
      snap.gnss.x_t_m += 0.2F;
      snap.gnss.x_i_m = snap.gnss.x_t_m - 2.4F;
    }
    snap.steer.t_us = now;
  }
  const tt::fw::EstCtrlOutput& cycle(bool new_fix = true) {
    advance(new_fix);
    task.prepare_estimator();
    task.prepare_controller();
    return task.feedback(now, snap, 1.0F, true);
  }
};

TEST(EstCtrl, MeasurementUsesOnlyFreshRtkFixes) {
  SensorSnapshot s{};
  s.gnss.seq = 5U;
  s.gnss.quality = tt::fw::FixQuality::kRtkFixed;
  s.gnss.tractor_valid = true;
  s.gnss.trailer_valid = true;
  s.gnss.x_t_m = 1.0F;
  s.gnss.t_us = 123U;
  s.steer.beta_valid = true;
  s.steer.beta_rad = 0.1F;
  s.speed.speed_valid = true;
  s.speed.v_mps = 0.9F;
  auto m = EstCtrlTask::make_measurement(s, 4U, true);
  EXPECT_EQ(m.valid_mask, tt::fw::kYTractorPos | tt::fw::kYTrailerPos | tt::fw::kYBeta | tt::fw::kYSpeed);
  EXPECT_EQ(m.t_us, 123U);
  EXPECT_FLOAT_EQ(m.y[0], 1.0F);
  // Same seq again: positions missing (zero weight), not a repeated stale fix (PAPER-NOTES 11).
  m = EstCtrlTask::make_measurement(s, 5U, true);
  EXPECT_EQ(m.valid_mask, tt::fw::kYBeta | tt::fw::kYSpeed);
  // Float fix: not used.
  s.gnss.quality = tt::fw::FixQuality::kRtkFloat;
  m = EstCtrlTask::make_measurement(s, 4U, true);
  EXPECT_EQ(m.valid_mask & tt::fw::kYTractorPos, 0U);
  // NaN position flagged valid by a faulty driver: rejected.
  s.gnss.quality = tt::fw::FixQuality::kRtkFixed;
  s.gnss.x_t_m = std::numeric_limits<float>::quiet_NaN();
  m = EstCtrlTask::make_measurement(s, 4U, true);
  EXPECT_EQ(m.valid_mask & tt::fw::kYTractorPos, 0U);
  EXPECT_NE(m.valid_mask & tt::fw::kYTrailerPos, 0U);
}

TEST(EstCtrl, NormalCyclePublishesFirstPlannedInput) {
  Rig r;
  const auto& o = r.cycle();
  EXPECT_EQ(o.mhe_status, Status::kOk);
  EXPECT_EQ(o.nmpc_status, Status::kOk);
  EXPECT_EQ(o.cmd.source, RefSource::kNmpc);
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.1F);
  EXPECT_FLOAT_EQ(o.cmd.delta_i_ref_rad, -0.05F);
  EXPECT_EQ(o.cmd.meas_t_us, r.now - 30000U);
  EXPECT_FALSE(o.fallback);
  // Request: x0 from the estimate, parameters (v, mu, kappa, eta, beta), references on the path.
  EXPECT_FLOAT_EQ(r.ctrl.last_req.x0[0], r.snap.gnss.x_t_m);
  EXPECT_FLOAT_EQ(r.ctrl.last_req.p[0], 1.0F);
  EXPECT_NEAR(r.ctrl.last_req.xref[tt::fw::kN][0], r.snap.gnss.x_t_m + 0.2F * tt::fw::kN, 1e-4F);
  EXPECT_EQ(r.ctrl.prepares, 1U);
  EXPECT_EQ(r.est.prepares, 1U);
}

TEST(EstCtrl, DelayCompensationPredictsTheEstimateToActuation) {
  // Straight travel along x at 1 m/s: the fix is 30 ms old, lead 0.27 s -> x0 is 0.3 m ahead of
  // the estimate (the controller model integrates v over the age plus the lead).
  Rig r;
  tt::fw::EstCtrlConfig c{};
  c.predict_lead_s = 0.27F;
  r.configure(c);
  const auto& o = r.cycle();
  EXPECT_EQ(o.nmpc_status, Status::kOk);
  EXPECT_NEAR(r.ctrl.last_req.x0[0], r.snap.gnss.x_t_m + 0.3F, 1e-4F);
  EXPECT_NEAR(r.ctrl.last_req.x0[1], 0.0F, 1e-5F);
  EXPECT_FLOAT_EQ(o.est.x[0], r.snap.gnss.x_t_m);  // the published estimate stays the estimate's
  EXPECT_EQ(r.task.predict_skipped_total(), 0U);
  // A span beyond predict_max_s is a stale estimate: no prediction, counted.
  c.predict_lead_s = 0.7F;
  r.configure(c);
  r.cycle();
  EXPECT_FLOAT_EQ(r.ctrl.last_req.x0[0], r.snap.gnss.x_t_m);
  EXPECT_EQ(r.task.predict_skipped_total(), 1U);
}

TEST(EstCtrl, SteeringBiasCorrectsTheControllerAngleAndThePublishedReference) {
  // Off (the default): an estimated bias is ignored.
  {
    Rig r;
    r.est.next.steer_bias_rad = 0.02F;
    EXPECT_FLOAT_EQ(r.cycle().cmd.delta_t_ref_rad, 0.1F);
    EXPECT_FLOAT_EQ(r.task.steer_bias(), 0.0F);
  }
  Rig r;
  tt::fw::EstCtrlConfig c{};
  c.steer_bias_from_estimator = true;
  r.configure(c);
  r.snap.steer.delta_t_rad = 0.05F;
  r.est.next.steer_bias_rad = 0.02F;  // true angle = measured + 0.02
  const auto& o = r.cycle();
  EXPECT_FLOAT_EQ(r.est.last_meas.u_meas[0], 0.05F);  // the NMHE gets the measured angle
  EXPECT_FLOAT_EQ(r.task.steer_bias(), 0.02F);
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.1F - 0.02F);  // plan 0.1 (true) -> measured space
  EXPECT_FLOAT_EQ(o.cmd.delta_i_ref_rad, -0.05F);         // the trailer channel is untouched
  r.cycle();
  EXPECT_FLOAT_EQ(r.ctrl.last_req.u_prev[0], 0.1F);  // the CeNMPC sees its own (true) angle
  // Bounded bias, and a non-finite one is counted and the last bias kept.
  r.est.next.steer_bias_rad = 0.5F;
  r.cycle();
  EXPECT_FLOAT_EQ(r.task.steer_bias(), c.steer_bias_max_rad);
  r.est.next.steer_bias_rad = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isfinite(r.cycle().cmd.delta_t_ref_rad));
  EXPECT_FLOAT_EQ(r.task.steer_bias(), c.steer_bias_max_rad);
  EXPECT_EQ(r.task.steer_bias_rejected_total(), 1U);
  // The published reference stays inside the bound after the conversion.
  r.est.next.steer_bias_rad = -0.03F;
  r.ctrl.base_t = r.geo.delta_t_max_rad;
  EXPECT_FLOAT_EQ(r.cycle().cmd.delta_t_ref_rad, r.geo.delta_t_max_rad);
}

TEST(EstCtrl, ConvergedAfterConfiguredStreakOfFixes) {
  Rig r;
  for (std::uint32_t k = 1U; k < tt::fw::EstCtrlConfig{}.converge_cycles; ++k) {
    EXPECT_FALSE(r.cycle().converged);
  }
  EXPECT_TRUE(r.cycle().converged);
  EXPECT_TRUE(r.cycle(false).converged);  // a missing fix does not reset the streak
}

TEST(EstCtrl, ControllerFailureHoldsTheNextPlannedInputsThenStops) {
  Rig r;
  ASSERT_EQ(r.cycle().cmd.source, RefSource::kNmpc);  // plan: u[j] = (0.1 + 0.01 j, -0.05 - 0.01 j)
  r.ctrl.feedback_status = Status::kMaxIter;
  r.ctrl.base_t = 0.3F;  // what a failing solver would have said: must not be used
  const std::uint32_t hold = tt::fw::EstCtrlConfig{}.max_hold_cycles;
  for (std::uint32_t k = 1U; k <= hold + 2U; ++k) {
    const auto& o = r.cycle();
    EXPECT_TRUE(o.fallback);
    EXPECT_EQ(o.cmd.source, RefSource::kFallbackHold);
    EXPECT_EQ(o.fail_consecutive, k);
    const std::uint32_t idx = k < hold ? k : hold;  // bounded in time: stays at u[hold]
    EXPECT_EQ(o.hold_index, idx);
    EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.1F + 0.01F * static_cast<float>(idx));
    EXPECT_FLOAT_EQ(o.cmd.delta_i_ref_rad, -0.05F - 0.01F * static_cast<float>(idx));
  }
  EXPECT_EQ(r.task.fallback_total(), hold + 2U);
  // Recovery: a good solve resets the count.
  r.ctrl.feedback_status = Status::kOk;
  const auto& o = r.cycle();
  EXPECT_FALSE(o.fallback);
  EXPECT_EQ(o.fail_consecutive, 0U);
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.3F);
}

TEST(EstCtrl, EveryNonOkStatusFallsBack) {
  for (Status s : {Status::kMaxIter, Status::kMinStep, Status::kNaN, Status::kInfeasible, Status::kNotInitialised}) {
    Rig r;
    ASSERT_FALSE(r.cycle().fallback);
    r.ctrl.feedback_status = s;
    const auto& o = r.cycle();
    EXPECT_TRUE(o.fallback) << tt::solver::to_string(s);
    EXPECT_EQ(o.nmpc_status, s);
  }
}

TEST(EstCtrl, NonFiniteOrOutOfBoundsPlansNeverLeave) {
  Rig r;
  ASSERT_FALSE(r.cycle().fallback);
  r.ctrl.use_poison = true;
  r.ctrl.poison = std::numeric_limits<float>::quiet_NaN();
  auto o = r.cycle();
  EXPECT_TRUE(o.fallback);
  EXPECT_TRUE(o.non_finite);
  EXPECT_TRUE(std::isfinite(o.cmd.delta_t_ref_rad));
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.11F);  // held u[1] of the last valid plan
  r.ctrl.poison = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(r.cycle().fallback);
  // Out of bounds but finite, with ok status: clamped (no fault: bounds are the contract).
  r.ctrl.poison = 2.0F;
  o = r.cycle();
  EXPECT_FALSE(o.fallback);
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, r.geo.delta_t_max_rad);
  r.ctrl.poison = -2.0F;
  r.ctrl.base_i = -3.0F;
  o = r.cycle();
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, -r.geo.delta_t_max_rad);
  EXPECT_FLOAT_EQ(o.cmd.delta_i_ref_rad, -r.geo.delta_i_max_rad);
  EXPECT_EQ(r.task.non_finite_total(), 2U);
}

TEST(EstCtrl, EstimatorFailureOrInsaneEstimateFallsBack) {
  Rig r;
  ASSERT_FALSE(r.cycle().fallback);
  r.est.feedback_status = Status::kNaN;
  auto o = r.cycle();
  EXPECT_TRUE(o.fallback);
  EXPECT_EQ(o.mhe_status, Status::kNaN);
  EXPECT_EQ(o.est_fail_consecutive, 1U);
  EXPECT_EQ(r.ctrl.feedbacks, 1U);  // the controller is not run on a failed estimate
  r.est.feedback_status = Status::kOk;
  r.est.next.mu = std::numeric_limits<float>::quiet_NaN();  // ok status but NaN inside
  o = r.cycle();
  EXPECT_TRUE(o.fallback);
  EXPECT_TRUE(o.non_finite);
  r.est.next.mu = 1.0F;
  r.est.follow_gnss = false;  // estimate 5+ m away from the fix: rejected
  r.est.next.x[0] = r.snap.gnss.x_t_m + 10.0F;
  o = r.cycle();
  EXPECT_TRUE(o.fallback);
  EXPECT_EQ(o.est_fail_consecutive, 3U);
  EXPECT_FALSE(o.converged);
}

TEST(EstCtrl, NoPlanYetHoldsTheMeasuredAngles) {
  Rig r;
  r.ctrl.feedback_status = Status::kNaN;
  r.snap.steer.delta_t_rad = 0.2F;
  r.snap.steer.delta_i_rad = 0.9F;  // beyond the 25 deg bound: clamped
  const auto& o = r.cycle();
  EXPECT_EQ(o.cmd.source, RefSource::kNeutral);
  EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.2F);
  EXPECT_FLOAT_EQ(o.cmd.delta_i_ref_rad, r.geo.delta_i_max_rad);
}

TEST(EstCtrl, UnboundTaskPublishesNeutral) {
  tt::fw::Path p;
  ASSERT_EQ(p.build(tt::fw::make_straight(10.0F)), tt::fw::PathStatus::kOk);
  EstCtrlTask t;
  t.configure(tt::fw::EstCtrlConfig{}, tt::fw::GuidanceConfig{}, tt::fw::VehicleGeometry{}, &p);
  SensorSnapshot s{};
  const auto& o = t.feedback(1000U, s, 1.0F, true);
  EXPECT_TRUE(o.fallback);
  EXPECT_EQ(o.cmd.source, RefSource::kNeutral);
  EXPECT_EQ(o.mhe_status, Status::kNotInitialised);
}

// ---- Guards: every field of the snapshot and of the estimate is checked on its own --------

TEST(EstCtrl, MeasurementRejectsEachNonFiniteFieldFlaggedValid) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  SensorSnapshot good = Rig{}.snap;  // everything flagged valid
  good.steer.delta_t_rad = 0.1F;
  good.steer.delta_i_rad = -0.1F;
  const std::uint32_t all = tt::fw::kYTractorPos | tt::fw::kYTrailerPos | tt::fw::kYBeta | tt::fw::kYSpeed;
  ASSERT_EQ(EstCtrlTask::make_measurement(good, 0U, false).valid_mask, all);
  struct Case {
    const char* what;
    void (*poison)(SensorSnapshot&, float, float);
    std::uint32_t lost;
  };
  const Case cases[] = {
      {"y_t NaN", [](SensorSnapshot& s, float n, float) { s.gnss.y_t_m = n; }, tt::fw::kYTractorPos},
      {"x_i -inf", [](SensorSnapshot& s, float, float i) { s.gnss.x_i_m = -i; }, tt::fw::kYTrailerPos},
      {"y_i +inf", [](SensorSnapshot& s, float, float i) { s.gnss.y_i_m = i; }, tt::fw::kYTrailerPos},
      {"beta NaN", [](SensorSnapshot& s, float n, float) { s.steer.beta_rad = n; }, tt::fw::kYBeta},
      {"v NaN", [](SensorSnapshot& s, float n, float) { s.speed.v_mps = n; }, tt::fw::kYSpeed},
  };
  for (const Case& c : cases) {
    SensorSnapshot s = good;
    c.poison(s, nan, inf);
    const auto m = EstCtrlTask::make_measurement(s, 0U, false);
    EXPECT_EQ(m.valid_mask, all & ~c.lost) << c.what;
  }
  // Non-finite steering angles flagged valid become 0 (not NaN) in the estimator's input.
  SensorSnapshot s = good;
  s.steer.delta_t_rad = nan;
  s.steer.delta_i_rad = -inf;
  const auto m = EstCtrlTask::make_measurement(s, 0U, false);
  EXPECT_EQ(m.u_meas[0], 0.0F);
  EXPECT_EQ(m.u_meas[1], 0.0F);
  EXPECT_EQ(m.valid_mask, all);
}

TEST(EstCtrl, EstimateWithAnyInsaneFieldFallsBackToTheHeldPlan) {
  using tt::fw::EstimateMsg;
  using tt::fw::Real;
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  const Real inf = std::numeric_limits<Real>::infinity();
  const tt::fw::EstCtrlConfig cfg{};
  struct Case {
    const char* what;
    int x_index;              // >= 0: poison x[x_index]; else the scalar field
    Real EstimateMsg::*field;
    Real value;
  };
  const Case cases[] = {
      {"x_t NaN", 0, nullptr, nan},          {"y_t -inf", 1, nullptr, -inf},
      {"theta NaN", 2, nullptr, nan},        {"x_i +inf", 3, nullptr, inf},
      {"y_i NaN", 4, nullptr, nan},          {"psi NaN", 5, nullptr, nan},
      {"v NaN", -1, &EstimateMsg::v_mps, nan}, {"kappa NaN", -1, &EstimateMsg::kappa, nan},
      {"eta -inf", -1, &EstimateMsg::eta, -inf}, {"beta NaN", -1, &EstimateMsg::beta_rad, nan},
      {"v above bound", -1, &EstimateMsg::v_mps, cfg.v_max_mps + 0.5F},
      {"v below -bound", -1, &EstimateMsg::v_mps, -cfg.v_max_mps - 0.5F},
      {"mu below", -1, &EstimateMsg::mu, cfg.slip_min - 0.05F},
      {"mu above", -1, &EstimateMsg::mu, cfg.slip_max + 0.05F},
      {"kappa below", -1, &EstimateMsg::kappa, cfg.slip_min - 0.05F},
      {"kappa above", -1, &EstimateMsg::kappa, cfg.slip_max + 0.05F},
      {"eta below", -1, &EstimateMsg::eta, cfg.slip_min - 0.05F},
      {"eta above", -1, &EstimateMsg::eta, cfg.slip_max + 0.05F},
  };
  for (const Case& c : cases) {
    Rig r;
    ASSERT_EQ(r.cycle().cmd.source, RefSource::kNmpc) << c.what;
    r.est.follow_gnss = false;
    r.est.next.x[0] = r.snap.gnss.x_t_m + 0.2F;  // where the next fix will be
    r.est.next.x[3] = r.est.next.x[0] - 2.4F;
    if (c.x_index >= 0) {
      r.est.next.x[c.x_index] = c.value;
    } else {
      r.est.next.*c.field = c.value;
    }
    const auto& o = r.cycle();
    EXPECT_TRUE(o.fallback) << c.what;
    EXPECT_TRUE(o.non_finite) << c.what;  // counted as an insane estimate
    EXPECT_EQ(o.mhe_status, Status::kNaN) << c.what;
    EXPECT_EQ(o.cmd.source, RefSource::kFallbackHold) << c.what;
    EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.11F) << c.what;  // u[1] of the last valid plan
    EXPECT_EQ(r.ctrl.feedbacks, 1U) << c.what;                // the controller did not run
    EXPECT_EQ(r.task.non_finite_total(), 1U) << c.what;
  }
}

TEST(EstCtrl, PlanWithNoOrTooManyValidNodesIsRejected) {
  for (std::uint8_t nodes : {static_cast<std::uint8_t>(0U), static_cast<std::uint8_t>(tt::fw::kN + 1)}) {
    Rig r;
    ASSERT_FALSE(r.cycle().fallback);
    r.ctrl.nodes = nodes;
    r.ctrl.base_t = 0.3F;  // must not be published
    const auto& o = r.cycle();
    EXPECT_TRUE(o.fallback) << int{nodes};
    EXPECT_TRUE(o.non_finite) << int{nodes};
    EXPECT_EQ(o.nmpc_status, Status::kNaN) << int{nodes};
    EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.11F) << int{nodes};
  }
}

TEST(EstCtrl, PlanWithANonFiniteJointAngleIsRejected) {
  Rig r;
  ASSERT_FALSE(r.cycle().fallback);
  r.ctrl.base_i = std::numeric_limits<float>::quiet_NaN();  // delta_i NaN, delta_t finite
  const auto& o = r.cycle();
  EXPECT_TRUE(o.fallback);
  EXPECT_TRUE(o.non_finite);
  EXPECT_FLOAT_EQ(o.cmd.delta_i_ref_rad, -0.06F);  // u[1] of the last valid plan
}

TEST(EstCtrl, HoldIndexStaysInsideAShortLastPlan) {
  Rig r;
  r.ctrl.nodes = 1U;  // a plan with a single valid node
  ASSERT_FALSE(r.cycle().fallback);
  r.ctrl.feedback_status = Status::kMaxIter;
  for (int k = 0; k < 3; ++k) {
    const auto& o = r.cycle();
    EXPECT_TRUE(o.fallback);
    EXPECT_EQ(o.hold_index, 0U);  // never past the plan's last valid node
    EXPECT_FLOAT_EQ(o.cmd.delta_t_ref_rad, 0.1F);
  }
}

TEST(EstCtrl, NonFiniteSpeedReferenceIsPublishedAsZero) {
  Rig r;
  ASSERT_FALSE(r.cycle().fallback);
  r.advance();
  const auto& o = r.task.feedback(r.now, r.snap, std::numeric_limits<float>::quiet_NaN(), true);
  EXPECT_FALSE(o.fallback);
  EXPECT_EQ(o.cmd.speed_ref_mps, 0.0F);
}

TEST(EstCtrl, ZeroPredictionSpanLeavesTheEstimateUnchanged) {
  Rig r;
  tt::fw::EstCtrlConfig cfg{};
  cfg.predict_lead_s = 0.0F;
  r.configure(cfg);
  r.est.next.x[2] = 0.05F;  // heading: a prediction would move the position
  r.advance();
  r.snap.gnss.t_us = r.now;  // a fix taken now: age 0, lead 0
  r.snap.gnss.x_t_m = 1.0F;
  r.snap.gnss.x_i_m = -1.4F;
  r.task.prepare_estimator();
  r.task.prepare_controller();
  const auto& o = r.task.feedback(r.now, r.snap, 1.0F, true);
  ASSERT_FALSE(o.fallback);
  EXPECT_EQ(r.ctrl.last_req.x0[0], 1.0F);
  EXPECT_EQ(r.ctrl.last_req.x0[3], -1.4F);
  EXPECT_EQ(r.task.predict_skipped_total(), 0U);
}

TEST(EstCtrl, PartlyBoundTaskRefusesToRunAndPreparesOnlyWhatIsBound) {
  tt::fw::Path p;
  ASSERT_EQ(p.build(tt::fw::make_straight(10.0F)), tt::fw::PathStatus::kOk);
  FakeEstimator est;
  FakeController ctrl;
  {
    EstCtrlTask t;  // estimator only
    t.configure(tt::fw::EstCtrlConfig{}, tt::fw::GuidanceConfig{}, tt::fw::VehicleGeometry{}, &p);
    t.bind(&est, nullptr);
    t.prepare_estimator();
    t.prepare_controller();
    const auto& o = t.feedback(1000U, SensorSnapshot{}, 1.0F, true);
    EXPECT_EQ(o.mhe_prep_status, Status::kOk);
    EXPECT_EQ(o.nmpc_prep_status, Status::kNotInitialised);
    EXPECT_TRUE(o.fallback);
    EXPECT_EQ(o.cmd.source, RefSource::kNeutral);
    EXPECT_EQ(est.feedbacks, 0U);
  }
  {
    EstCtrlTask t;  // controller only
    t.configure(tt::fw::EstCtrlConfig{}, tt::fw::GuidanceConfig{}, tt::fw::VehicleGeometry{}, &p);
    t.bind(nullptr, &ctrl);
    t.prepare_estimator();
    t.prepare_controller();
    const auto& o = t.feedback(1000U, SensorSnapshot{}, 1.0F, true);
    EXPECT_EQ(o.mhe_prep_status, Status::kNotInitialised);
    EXPECT_EQ(o.nmpc_prep_status, Status::kOk);
    EXPECT_TRUE(o.fallback);
    EXPECT_EQ(ctrl.feedbacks, 0U);
  }
  {
    EstCtrlTask t;  // both solvers but no path
    t.configure(tt::fw::EstCtrlConfig{}, tt::fw::GuidanceConfig{}, tt::fw::VehicleGeometry{}, nullptr);
    t.bind(&est, &ctrl);
    const auto& o = t.feedback(1000U, SensorSnapshot{}, 1.0F, true);
    EXPECT_TRUE(o.fallback);
    EXPECT_EQ(o.mhe_status, Status::kNotInitialised);
    EXPECT_EQ(est.feedbacks, 0U);
  }
}

}  // namespace
