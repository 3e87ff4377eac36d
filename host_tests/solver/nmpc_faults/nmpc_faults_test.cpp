// Nmpc<S> failure paths: init() rejects every non-finite, negative or inconsistent setting
// with the documented status (and stays uninitialised), feedback()/prepare()/solve() before
// init() return kNotInitialised with a zero command, NaN data through solve() returns kNaN with
// a bounded command, and solve()'s Gauss-Newton cap is honoured.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "solver/nmpc.hpp"

namespace tt::solver {
namespace {

constexpr double kNaNd = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfd = std::numeric_limits<double>::infinity();

struct BadSetting {
  std::string what;
  std::function<void(NmpcSettings&)> apply;
  Status expected;
};

std::vector<BadSetting> bad_settings() {
  std::vector<BadSetting> v;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kNx); ++i) {
    const std::string n = std::to_string(i);
    v.push_back({"q NaN " + n, [i](NmpcSettings& s) { s.q[i] = kNaNd; }, Status::kNaN});
    v.push_back({"s Inf " + n, [i](NmpcSettings& s) { s.s[i] = kInfd; }, Status::kNaN});
    v.push_back({"x_min NaN " + n, [i](NmpcSettings& s) { s.x_min[i] = kNaNd; }, Status::kNaN});
    v.push_back({"x_max Inf " + n, [i](NmpcSettings& s) { s.x_max[i] = kInfd; }, Status::kNaN});
    v.push_back({"q negative " + n, [i](NmpcSettings& s) { s.q[i] = -1.0; }, Status::kNaN});
    v.push_back({"s negative " + n, [i](NmpcSettings& s) { s.s[i] = -1.0e-9; }, Status::kNaN});
    v.push_back({"x_min > x_max " + n, [i](NmpcSettings& s) { s.x_min[i] = 2.0; s.x_max[i] = 1.0; },
                 Status::kInfeasible});
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(kNu); ++i) {
    const std::string n = std::to_string(i);
    v.push_back({"r NaN " + n, [i](NmpcSettings& s) { s.r[i] = kNaNd; }, Status::kNaN});
    v.push_back({"r zero " + n, [i](NmpcSettings& s) { s.r[i] = 0.0; }, Status::kNaN});
    v.push_back({"r negative " + n, [i](NmpcSettings& s) { s.r[i] = -5.0; }, Status::kNaN});
    v.push_back({"u_min NaN " + n, [i](NmpcSettings& s) { s.u_min[i] = kNaNd; }, Status::kNaN});
    v.push_back({"u_max -Inf " + n, [i](NmpcSettings& s) { s.u_max[i] = -kInfd; }, Status::kNaN});
    v.push_back({"u_min > u_max " + n, [i](NmpcSettings& s) { s.u_min[i] = 0.2; s.u_max[i] = 0.1; },
                 Status::kInfeasible});
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(kNp); ++i) {
    v.push_back({"p_nominal NaN " + std::to_string(i), [i](NmpcSettings& s) { s.p_nominal[i] = kNaNd; },
                 Status::kNaN});
  }
  v.push_back({"state_bound_weight NaN", [](NmpcSettings& s) { s.state_bound_weight = kNaNd; }, Status::kNaN});
  v.push_back({"state_bound_weight < 0", [](NmpcSettings& s) { s.state_bound_weight = -1.0; }, Status::kInfeasible});
  v.push_back({"qp_tol Inf", [](NmpcSettings& s) { s.qp_tol = kInfd; }, Status::kNaN});
  v.push_back({"qp_tol < 0", [](NmpcSettings& s) { s.qp_tol = -1.0e-9; }, Status::kInfeasible});
  v.push_back({"qp_max_iter 0", [](NmpcSettings& s) { s.qp_max_iter = 0; }, Status::kInfeasible});
  v.push_back({"qp_max_iter < 0", [](NmpcSettings& s) { s.qp_max_iter = -3; }, Status::kInfeasible});
  v.push_back({"L_t NaN", [](NmpcSettings& s) { s.geometry.L_t = kNaNd; }, Status::kNaN});
  v.push_back({"L_i Inf", [](NmpcSettings& s) { s.geometry.L_i = kInfd; }, Status::kNaN});
  v.push_back({"l NaN", [](NmpcSettings& s) { s.geometry.l = kNaNd; }, Status::kNaN});
  v.push_back({"L_t zero", [](NmpcSettings& s) { s.geometry.L_t = 0.0; }, Status::kNaN});
  v.push_back({"L_i negative", [](NmpcSettings& s) { s.geometry.L_i = -1.3; }, Status::kNaN});
  return v;
}

template <typename S>
void check_bad_settings() {
  for (const BadSetting& b : bad_settings()) {
    Nmpc<S> nmpc;
    NmpcSettings good;
    ASSERT_EQ(nmpc.init(good), Status::kOk);
    ASSERT_TRUE(nmpc.initialised());
    NmpcSettings st;
    b.apply(st);
    EXPECT_EQ(nmpc.init(st), b.expected) << b.what;
    // A rejected init leaves the controller uninitialised: every call is refused.
    EXPECT_FALSE(nmpc.initialised()) << b.what;
    EXPECT_EQ(nmpc.prepare(), Status::kNotInitialised) << b.what;
    Input<S> u = Input<S>::Constant(S(7));
    EXPECT_EQ(nmpc.feedback(State<S>::Zero(), Params<S>::Ones(), StateRefs<S>::Zero(), Input<S>::Zero(), u),
              Status::kNotInitialised)
        << b.what;
    EXPECT_EQ(u, Input<S>::Zero()) << b.what;
  }
}

TEST(NmpcFaults, EveryInvalidSettingIsRejectedDouble) { check_bad_settings<double>(); }
TEST(NmpcFaults, EveryInvalidSettingIsRejectedFloat) { check_bad_settings<float>(); }

template <typename S>
struct Problem {
  State<S> x0 = State<S>::Zero();
  Params<S> p;
  StateRefs<S> xref;
  Input<S> uref = Input<S>::Zero();
  Problem() {
    p << S(1), S(1), S(1), S(1), S(0);
    for (int k = 0; k <= kN; ++k) {
      const S t = S(0.2) * static_cast<S>(k);
      xref.col(k) << t, S(0.5), S(0), t - S(2.4), S(0.5), S(0);
    }
  }
};

TEST(NmpcFaults, CallsBeforeInitAreRefused) {
  Nmpc<double> nmpc;
  const Problem<double> pr;
  Input<double> u = Input<double>::Constant(1.0);
  int gn = -1;
  EXPECT_EQ(nmpc.prepare(pr.p), Status::kNotInitialised);
  EXPECT_EQ(nmpc.solve(pr.x0, pr.p, pr.xref, pr.uref, u, 5, 1e-9, gn), Status::kNotInitialised);
  EXPECT_EQ(gn, 1);  // one feedback attempt, refused
  EXPECT_EQ(u, Input<double>::Zero());
  EXPECT_EQ(nmpc.stats().nan_faults, 0U);
}

TEST(NmpcFaults, SolveWithNaNDataReturnsNaNAndABoundedCommand) {
  Nmpc<double> nmpc;
  ASSERT_EQ(nmpc.init(NmpcSettings{}), Status::kOk);
  Problem<double> pr;
  Input<double> u;
  int gn = 0;
  ASSERT_EQ(nmpc.solve(pr.x0, pr.p, pr.xref, pr.uref, u, 50, 1e-10, gn), Status::kOk);
  EXPECT_GT(gn, 1);
  const std::uint32_t faults = nmpc.stats().nan_faults;
  Problem<double> bad = pr;
  bad.p(kMu) = kNaNd;  // the solver has a trajectory: prepare_impl(p) rejects it first
  Input<double> ub;
  EXPECT_EQ(nmpc.solve(bad.x0, bad.p, bad.xref, bad.uref, ub, 10, 1e-10, gn), Status::kNaN);
  EXPECT_EQ(gn, 0);
  EXPECT_TRUE(ub.allFinite());
  EXPECT_LE(std::abs(ub(0)), kPaperUMax[0]);
  EXPECT_LE(std::abs(ub(1)), kPaperUMax[1]);
  // From a cold start the feedback itself sees the NaN state.
  nmpc.reset();
  Problem<double> bad_x = pr;
  bad_x.x0(kYt) = kInfd;
  EXPECT_EQ(nmpc.solve(bad_x.x0, bad_x.p, bad_x.xref, bad_x.uref, ub, 10, 1e-10, gn), Status::kNaN);
  EXPECT_EQ(gn, 1);
  EXPECT_TRUE(ub.allFinite());
  EXPECT_GT(nmpc.stats().nan_faults, faults);
}

TEST(NmpcFaults, SolveHonoursTheGaussNewtonCap) {
  Nmpc<double> nmpc;
  ASSERT_EQ(nmpc.init(NmpcSettings{}), Status::kOk);
  const Problem<double> pr;
  Input<double> u;
  int gn = 0;
  // A cap of 0 is raised to one iteration; a zero tolerance cannot be met in one step.
  EXPECT_EQ(nmpc.solve(pr.x0, pr.p, pr.xref, pr.uref, u, 0, 0.0, gn), Status::kMaxIter);
  EXPECT_EQ(gn, 1);
  EXPECT_TRUE(u.allFinite());
  nmpc.reset();
  EXPECT_EQ(nmpc.solve(pr.x0, pr.p, pr.xref, pr.uref, u, 3, 0.0, gn), Status::kMaxIter);
  EXPECT_EQ(gn, 3);
}

/// The QP capped at one iteration, started far off the reference (several bounds active).
struct CappedQp {
  Nmpc<double> nmpc;
  Problem<double> pr;
  CappedQp() {
    NmpcSettings st;
    st.qp_max_iter = 1;
    EXPECT_EQ(nmpc.init(st), Status::kOk);
    pr.x0(kYt) = 3.0;
    pr.x0(kYi) = 3.0;
  }
};

TEST(NmpcFaults, QpCapOfOneCountsMaxIterEvents) {
  CappedQp c;
  Nmpc<double>& nmpc = c.nmpc;
  const Problem<double>& pr = c.pr;
  Input<double> u;
  int hit = 0;
  for (int n = 0; n < 5; ++n) {
    ASSERT_EQ(nmpc.prepare(), Status::kOk);
    const Status s = nmpc.feedback(pr.x0, pr.p, pr.xref, pr.uref, u);
    ASSERT_TRUE(s == Status::kOk || s == Status::kMaxIter);
    hit += s == Status::kMaxIter ? 1 : 0;
    EXPECT_LE(std::abs(u(0)), kPaperUMax[0] + 1e-12);
    EXPECT_LE(std::abs(u(1)), kPaperUMax[1] + 1e-12);
  }
  EXPECT_GT(hit, 0);
  EXPECT_EQ(nmpc.stats().maxiter_events, static_cast<std::uint32_t>(hit));
}

TEST(NmpcFaults, PrepareWithNonFinitePredictedParametersIsCountedAndRefused) {
  Nmpc<double> nmpc;
  Problem<double> pr;
  pr.p(kEta) = kInfd;
  EXPECT_EQ(nmpc.prepare(pr.p), Status::kNotInitialised);  // before init: not initialised
  ASSERT_EQ(nmpc.init(NmpcSettings{}), Status::kOk);
  EXPECT_EQ(nmpc.prepare(pr.p), Status::kNaN);
  EXPECT_EQ(nmpc.stats().nan_faults, 1U);
}

TEST(NmpcFaults, QpCapHitInEveryIterationRunsSolveToItsCapWithBoundedInputs) {
  CappedQp c;
  Input<double> u;
  int gn = 0;
  // A step tolerance of 1 would stop after the first iteration if the QP had finished.
  EXPECT_EQ(c.nmpc.solve(c.pr.x0, c.pr.p, c.pr.xref, c.pr.uref, u, 3, 1.0, gn), Status::kMaxIter);
  EXPECT_EQ(gn, 3);
  EXPECT_EQ(c.nmpc.stats().maxiter_events, 3U);  // every iteration hit the QP cap
  EXPECT_TRUE((u.cwiseAbs().array() <= Input<double>(kPaperUMax[0], kPaperUMax[1]).array() + 1e-12).all());
}

TEST(NmpcFaults, SoftLowerStateBoundLimitsThePrediction) {
  NmpcSettings st;
  st.x_min[kYt] = 0.3;  // the reference asks for y_t = 0 from y_t = 0.5: the bound is hit
  Nmpc<double> bounded;
  ASSERT_EQ(bounded.init(st), Status::kOk);
  Nmpc<double> free_nmpc;
  ASSERT_EQ(free_nmpc.init(NmpcSettings{}), Status::kOk);
  Problem<double> pr;
  pr.x0(kYt) = 0.5;
  pr.x0(kYi) = 0.5;
  pr.xref.row(kYt).setZero();
  pr.xref.row(kYi).setZero();
  Input<double> u;
  int gn = 0;
  ASSERT_EQ(bounded.solve(pr.x0, pr.p, pr.xref, pr.uref, u, 50, 1e-9, gn), Status::kOk);
  ASSERT_EQ(free_nmpc.solve(pr.x0, pr.p, pr.xref, pr.uref, u, 50, 1e-9, gn), Status::kOk);
  const double ymin_b = bounded.predicted_states().row(kYt).minCoeff();
  const double ymin_f = free_nmpc.predicted_states().row(kYt).minCoeff();
  EXPECT_LT(ymin_f, 0.2);
  EXPECT_GT(ymin_b, 0.29);  // soft: a small violation is allowed
}

}  // namespace
}  // namespace tt::solver
