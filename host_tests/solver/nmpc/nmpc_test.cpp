// Nmpc<S>: nominal closed loop on the figure-8, RTI vs converged Gauss-Newton, float32 vs
// float64, bad input, no heap on the solve path, deterministic iteration counts.
#include "solver/nmpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "alloc_guard.hpp"
#include "closed_loop.hpp"

namespace tt::solver {
namespace {

TEST(NmpcClosedLoop, Figure8NominalSettlesBelowOneCentimetreOnStraights) {
  test::LoopOptions opt;
  const test::LoopLog log = test::run_closed_loop<double>(opt);
  ASSERT_EQ(log.bad_status, 0);
  EXPECT_TRUE(log.bounds_ok);
  const double L = test::Figure8{}.segment(0).length;
  const double straight = test::max_on_straights(log, 15.0, 3.0, L);
  std::printf("double RTI: max tractor distance on straights [15 m, L - 3 m] %.5f m, "
              "[10 m, L] %.5f m, mean on arcs %.5f m\n",
              straight, test::max_on_straights(log, 10.0, 0.0, L), test::mean_on_arcs(log));
  EXPECT_LT(straight, 0.01);
}


// The geometry-derived variant (minus sign on the l-term) as controller and plant.
TEST(NmpcClosedLoop, DerivedVariantAlsoSettlesOnStraights) {
  test::LoopOptions opt;
  opt.settings.variant = ModelVariant::kDerived;
  const test::LoopLog log = test::run_closed_loop<float>(opt);
  ASSERT_EQ(log.bad_status, 0);
  EXPECT_TRUE(log.bounds_ok);
  const double L = test::Figure8{}.segment(0).length;
  const double straight = test::max_on_straights(log, 15.0, 3.0, L);
  std::printf("derived variant (float): max tractor distance on straights %.5f m, mean on arcs %.5f m\n",
              straight, test::mean_on_arcs(log));
  EXPECT_LT(straight, 0.01);
}

// float32 (target) against float64 along the same closed-loop run (one lap).
TEST(NmpcClosedLoop, Float32AgreesWithFloat64) {
  test::LoopOptions opt;
  const test::LoopLog ld = test::run_closed_loop<double>(opt);
  const test::LoopLog lf = test::run_closed_loop<float>(opt);
  ASSERT_EQ(ld.bad_status, 0);
  ASSERT_EQ(lf.bad_status, 0);
  EXPECT_TRUE(lf.bounds_ok);
  double du = 0.0;
  double dx = 0.0;
  for (std::size_t n = 0; n < ld.ut.size(); ++n) {
    du = std::max(du, std::max(std::abs(ld.ut[n] - lf.ut[n]), std::abs(ld.ui[n] - lf.ui[n])));
    dx = std::max(dx, std::hypot(ld.xt[n] - lf.xt[n], ld.yt[n] - lf.yt[n]));
  }
  std::printf("float32 vs float64 closed loop: max |du| %.3e rad, max tractor position gap %.3e m\n",
              du, dx);
  EXPECT_LT(du, 1e-3);  // stated tolerance: 1e-3 rad on the commands
  EXPECT_LT(dx, 1e-3);  // and 1 mm on the tractor path
  const double L = test::Figure8{}.segment(0).length;
  EXPECT_LT(test::max_on_straights(lf, 15.0, 3.0, L), 0.01);
}

// The 1-iteration RTI controller against Gauss-Newton iterated to convergence every sample.
TEST(NmpcClosedLoop, RtiTracksWithinMarginOfConvergedGaussNewton) {
  test::LoopOptions opt;
  const test::LoopLog rti = test::run_closed_loop<double>(opt);
  opt.converge_iters = 30;
  const test::LoopLog conv = test::run_closed_loop<double>(opt);
  ASSERT_EQ(rti.bad_status, 0);
  ASSERT_EQ(conv.bad_status, 0);
  double gap = 0.0;
  double mean_rti = 0.0;
  double mean_conv = 0.0;
  for (std::size_t n = 0; n < rti.dist.size(); ++n) {
    gap = std::max(gap, std::abs(rti.dist[n] - conv.dist[n]));
    mean_rti += rti.dist[n];
    mean_conv += conv.dist[n];
  }
  mean_rti /= static_cast<double>(rti.dist.size());
  mean_conv /= static_cast<double>(conv.dist.size());
  std::printf("RTI vs converged GN: max |distance gap| %.3e m, mean distance %.5f vs %.5f m\n", gap,
              mean_rti, mean_conv);
  EXPECT_LT(gap, 5e-3);  // stated margin: 5 mm
}

TEST(Nmpc, NonFiniteInputsGiveNaNStatusAndABoundedFiniteCommand) {
  Nmpc<float> nmpc;
  ASSERT_EQ(nmpc.init(NmpcSettings{}), Status::kOk);
  StateRefs<float> xref;
  for (int k = 0; k <= kN; ++k) {
    xref.col(k) << 0.2f * static_cast<float>(k), 0.5f, 0.0f, 0.2f * static_cast<float>(k) - 2.4f, 0.5f, 0.0f;
  }
  const State<float> x0 = State<float>::Zero();
  Params<float> p;
  p << 1.0f, 1.0f, 1.0f, 1.0f, 0.0f;
  const Input<float> uref = Input<float>::Zero();
  Input<float> u;
  ASSERT_EQ(nmpc.prepare(), Status::kOk);
  ASSERT_EQ(nmpc.feedback(x0, p, xref, uref, u), Status::kOk);
  const Input<float> u_good = u;
  EXPECT_GT(u(0), 0.0f);  // reference to the left: steer left
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int which = 0; which < 4; ++which) {
    State<float> xb = x0;
    Params<float> pb = p;
    StateRefs<float> rb = xref;
    Input<float> ub = uref;
    if (which == 0) xb(kTheta) = nan;
    if (which == 1) pb(kV) = inf;
    if (which == 2) rb(kXt, 7) = nan;
    if (which == 3) ub(1) = -inf;
    ASSERT_EQ(nmpc.prepare(), Status::kOk);
    Input<float> ubad;
    EXPECT_EQ(nmpc.feedback(xb, pb, rb, ub, ubad), Status::kNaN) << which;
    EXPECT_TRUE(std::isfinite(ubad(0)) && std::isfinite(ubad(1)));
    EXPECT_LE(std::abs(ubad(0)), static_cast<float>(kPaperUMax[0]));
    EXPECT_LE(std::abs(ubad(1)), static_cast<float>(kPaperUMax[1]));
  }
  EXPECT_EQ(nmpc.stats().nan_faults, 4U);
  Input<float> ubad;
  EXPECT_EQ(nmpc.prepare(Params<float>::Constant(nan)), Status::kNaN);
  // Recovers on good data.
  ASSERT_EQ(nmpc.prepare(), Status::kOk);
  EXPECT_EQ(nmpc.feedback(x0, p, xref, uref, ubad), Status::kOk);
  EXPECT_TRUE(std::isfinite(ubad(0)));
  (void)u_good;
}

TEST(Nmpc, NotInitialisedAndInvalidSettings) {
  Nmpc<double> nmpc;
  Input<double> u;
  EXPECT_EQ(nmpc.prepare(), Status::kNotInitialised);
  EXPECT_EQ(nmpc.feedback(State<double>::Zero(), Params<double>::Ones(), StateRefs<double>::Zero(),
                          Input<double>::Zero(), u),
            Status::kNotInitialised);
  EXPECT_EQ(u, Input<double>::Zero());
  NmpcSettings bad;
  bad.u_min[0] = 1.0;
  EXPECT_EQ(nmpc.init(bad), Status::kInfeasible);
  NmpcSettings bad2;
  bad2.r[1] = 0.0;
  EXPECT_EQ(nmpc.init(bad2), Status::kNaN);
  NmpcSettings bad3;
  bad3.q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nmpc.init(bad3), Status::kNaN);
}

// Bounds hold with a far-off start (bounds active over much of the horizon) and QP cap 1.
TEST(Nmpc, InputsStayWithinBoundsWhenTheQpCapIsHit) {
  test::LoopOptions opt;
  opt.samples = 150;
  opt.start_offset = 4.0;
  opt.settings.qp_max_iter = 1;
  const test::LoopLog log = test::run_closed_loop<float>(opt);
  EXPECT_TRUE(log.bounds_ok);
  EXPECT_GT(log.bad_status, 0);  // some samples did hit the cap (kMaxIter)
  int at_bound = 0;
  for (double ut : log.ut) {
    at_bound += std::abs(ut) >= opt.settings.u_max[0] - 1e-6 ? 1 : 0;
  }
  EXPECT_GT(at_bound, 0);
}

TEST(Nmpc, SolvePathDoesNotAllocateAndIsDeterministic) {
  test::LoopOptions opt;
  Nmpc<float> a;
  Nmpc<float> b;
  ASSERT_EQ(a.init(opt.settings), Status::kOk);
  ASSERT_EQ(b.init(opt.settings), Status::kOk);
  StateRefs<float> xref;
  for (int k = 0; k <= kN; ++k) {
    xref.col(k) << 0.2f * static_cast<float>(k), 1.0f, 0.0f, 0.2f * static_cast<float>(k) - 2.4f, -0.5f, 0.0f;
  }
  Params<float> p;
  p << 1.0f, 0.9f, 0.95f, 0.9f, 0.02f;
  State<float> x0 = State<float>::Zero();
  x0(kXi) = -2.4f;
  const Input<float> uref = Input<float>::Zero();
  Input<float> ua;
  Input<float> ub;
  tt::test::AllocGuard guard;
  for (int n = 0; n < 20; ++n) {
    ASSERT_NE(a.prepare(), Status::kNaN);
    ASSERT_NE(a.feedback(x0, p, xref, uref, ua), Status::kNaN);
    ASSERT_NE(b.prepare(), Status::kNaN);
    ASSERT_NE(b.feedback(x0, p, xref, uref, ub), Status::kNaN);
    EXPECT_EQ(ua, ub);  // bit-identical
    EXPECT_EQ(a.stats().qp_iterations, b.stats().qp_iterations);
    EXPECT_GE(a.stats().qp_iterations, 1);
    x0(kXt) += 0.2f;
    x0(kXi) += 0.2f;
    xref.row(kXt).array() += 0.2f;
    xref.row(kXi).array() += 0.2f;
  }
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_EQ(a.timings().prep.stats().count, 21U);  // 20 calls + the cold start inside feedback 1
  EXPECT_EQ(a.timings().fb.stats().count, 20U);
  EXPECT_EQ(a.timings().total.stats().count, 20U);
  EXPECT_LT((a.predicted_states().col(0) -
             (x0 - State<float>((State<float>() << 0.2f, 0, 0, 0.2f, 0, 0).finished())))
                .cwiseAbs()
                .maxCoeff(),
            1e-5f);
}

// A 2 pi jump of the estimated yaws (with references on the same branch) changes nothing.
TEST(Nmpc, YawBranchJumpOfTheEstimateIsAbsorbed) {
  Nmpc<double> a;
  Nmpc<double> b;
  ASSERT_EQ(a.init(NmpcSettings{}), Status::kOk);
  ASSERT_EQ(b.init(NmpcSettings{}), Status::kOk);
  StateRefs<double> xref;
  for (int k = 0; k <= kN; ++k) {
    xref.col(k) << 0.2 * k, 0.5, 0.1, 0.2 * k - 2.4, 0.3, 0.1;
  }
  Params<double> p;
  p << 1.0, 1.0, 1.0, 1.0, 0.0;
  State<double> x0;
  x0 << 0.0, 0.0, 0.1, -2.4, 0.0, 0.1;
  Input<double> ua;
  Input<double> ub;
  const double two_pi = 2.0 * M_PI;
  for (int n = 0; n < 6; ++n) {
    ASSERT_EQ(a.prepare(), Status::kOk);
    ASSERT_EQ(a.feedback(x0, p, xref, Input<double>::Zero(), ua), Status::kOk);
    State<double> xw = x0;
    StateRefs<double> rw = xref;
    if (n >= 3) {  // from the 4th sample on, b's estimator reports yaws one turn up
      xw(kTheta) += two_pi;
      xw(kPsi) += two_pi;
      rw.row(kTheta).array() += two_pi;
      rw.row(kPsi).array() += two_pi;
    }
    ASSERT_EQ(b.prepare(), Status::kOk);
    ASSERT_EQ(b.feedback(xw, p, rw, Input<double>::Zero(), ub), Status::kOk);
    EXPECT_LT((ua - ub).cwiseAbs().maxCoeff(), 1e-9) << "sample " << n;
    x0.head<2>() += Eigen::Vector2d(0.2, 0.0);
    x0.segment<2>(kXi) += Eigen::Vector2d(0.2, 0.0);
    xref.row(kXt).array() += 0.2;
    xref.row(kXi).array() += 0.2;
  }
}

// Optional soft state bounds: a y_t upper bound keeps the prediction from following a
// reference beyond it (default: no state bounds).
TEST(Nmpc, SoftStateBoundLimitsThePrediction) {
  NmpcSettings st;
  st.x_max[kYt] = 0.3;
  Nmpc<double> nmpc;
  ASSERT_EQ(nmpc.init(st), Status::kOk);
  Nmpc<double> free_nmpc;
  ASSERT_EQ(free_nmpc.init(NmpcSettings{}), Status::kOk);
  StateRefs<double> xref;
  for (int k = 0; k <= kN; ++k) {
    xref.col(k) << 0.2 * k, 1.0, 0.0, 0.2 * k - 2.4, 0.0, 0.0;
  }
  Params<double> p;
  p << 1.0, 1.0, 1.0, 1.0, 0.0;
  State<double> x0 = State<double>::Zero();
  x0(kXi) = -2.4;
  Input<double> u;
  int it = 0;
  ASSERT_EQ(nmpc.solve(x0, p, xref, Input<double>::Zero(), u, 50, 1e-9, it), Status::kOk);
  ASSERT_EQ(free_nmpc.solve(x0, p, xref, Input<double>::Zero(), u, 50, 1e-9, it), Status::kOk);
  const double ymax_b = nmpc.predicted_states().row(kYt).maxCoeff();
  const double ymax_f = free_nmpc.predicted_states().row(kYt).maxCoeff();
  std::printf("soft bound y_t <= 0.3: max predicted y_t %.4f (unbounded %.4f)\n", ymax_b, ymax_f);
  EXPECT_GT(ymax_f, 0.5);
  EXPECT_LT(ymax_b, 0.31);
}

}  // namespace
}  // namespace tt::solver
