// Tail-bounded QP used by the MHE's Gauss-Newton step: KKT conditions on random problems,
// agreement with an unconstrained solve when no bound is active, defined failures.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "solver/tail_box_qp.hpp"

namespace {

using tt::solver::Status;
constexpr int kNz = 41;
constexpr int kNb = 3;
using Qp = tt::solver::TailBoxQp<double, kNz, kNb>;
using MatH = Qp::MatH;
using VecZ = Qp::VecZ;
using VecB = Qp::VecB;

MatH random_spd() {
  const MatH a = MatH::Random();
  return a * a.transpose() + MatH::Identity();
}

TEST(TailBoxQp, SatisfiesKktOnRandomProblems) {
  std::srand(7U);
  int active_seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const MatH H = random_spd();
    const VecZ g = 20.0 * VecZ::Random();
    VecB lb = -VecB::Random().cwiseAbs();
    VecB ub = VecB::Random().cwiseAbs();
    Qp qp;
    ASSERT_TRUE(qp.factorize(H));
    VecZ z;
    int pattern = -1;
    ASSERT_EQ(qp.solve(g, lb, ub, z, &pattern), Status::kOk);
    const VecZ r = H * z + g;  // gradient
    const double scale = 1e-8 * (1.0 + g.cwiseAbs().maxCoeff());
    for (int i = 0; i < kNz - kNb; ++i) {
      EXPECT_NEAR(r(i), 0.0, scale) << "free head component " << i;
    }
    for (int b = 0; b < kNb; ++b) {
      const double zb = z(kNz - kNb + b);
      const double rb = r(kNz - kNb + b);
      EXPECT_GE(zb, lb(b) - 1e-12);
      EXPECT_LE(zb, ub(b) + 1e-12);
      if (std::abs(zb - lb(b)) < 1e-12) {
        EXPECT_GE(rb, -scale);  // multiplier of the lower bound >= 0
      } else if (std::abs(zb - ub(b)) < 1e-12) {
        EXPECT_LE(rb, scale);
      } else {
        EXPECT_NEAR(rb, 0.0, scale);
      }
    }
    if (pattern != 0) {
      ++active_seen;
    }
  }
  EXPECT_GT(active_seen, 50);  // the random problems do exercise the bounds
}

TEST(TailBoxQp, MatchesUnconstrainedSolveWhenBoundsInactive) {
  std::srand(11U);
  const MatH H = random_spd();
  const VecZ g = VecZ::Random();
  const VecZ ref = -H.llt().solve(g);
  Qp qp;
  ASSERT_TRUE(qp.factorize(H));
  VecZ z;
  int pattern = -1;
  const VecB big = VecB::Constant(1e6);
  ASSERT_EQ(qp.solve(g, -big, big, z, &pattern), Status::kOk);
  EXPECT_EQ(pattern, 0);
  EXPECT_LT((z - ref).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(TailBoxQp, DefinedFailures) {
  Qp qp;
  VecZ z;
  const VecZ g = VecZ::Zero();
  const VecB one = VecB::Ones();
  EXPECT_EQ(qp.solve(g, -one, one, z), Status::kNotInitialised);
  MatH bad = MatH::Identity();
  bad(5, 5) = -1.0;
  EXPECT_FALSE(qp.factorize(bad));
  bad(5, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(qp.factorize(bad));
  ASSERT_TRUE(qp.factorize(MatH::Identity()));
  EXPECT_EQ(qp.solve(g, one, -one, z), Status::kInfeasible);
  VecZ gn = g;
  gn(kNz - 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(qp.solve(gn, -one, one, z), Status::kNaN);
}

TEST(TailBoxQp, InfiniteDataIsRefusedNotTreatedAsNoBound) {
  Qp qp;
  MatH inf_pivot = MatH::Identity();
  inf_pivot(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(qp.factorize(inf_pivot));
  ASSERT_TRUE(qp.factorize(MatH::Identity()));
  VecZ z = VecZ::Constant(7.0);
  const VecZ g = VecZ::Zero();
  const VecB one = VecB::Ones();
  VecB lo = -one;
  lo(1) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(qp.solve(g, lo, one, z), Status::kNaN);
  VecB hi = one;
  hi(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(qp.solve(g, -one, hi, z), Status::kNaN);
  EXPECT_EQ(z, VecZ::Constant(7.0));  // z untouched on refusal
}

TEST(TailBoxQp, OverflowingObjectiveInEveryPatternIsNaN) {
  Qp qp;
  ASSERT_TRUE(qp.factorize(MatH::Identity()));
  VecZ g = VecZ::Zero();
  g.tail<kNb>().setConstant(1.0e308);  // finite, but g' z overflows at any bound of 1e10
  const VecB big = VecB::Constant(1.0e10);
  VecZ z;
  int pattern = -1;
  EXPECT_EQ(qp.solve(g, -big, big, z, &pattern), Status::kNaN);
  EXPECT_EQ(pattern, -1);  // no pattern reported
}

TEST(TailBoxQp, OverflowInTheFreeHeadIsNaN) {
  Qp qp;
  MatH h = MatH::Identity();
  h(0, 0) = 1.0e-20;  // positive definite, but the head variable's step is 1e20 g
  ASSERT_TRUE(qp.factorize(h));
  VecZ g = VecZ::Zero();
  g(0) = 1.0e295;  // the forward substitution stays finite (1e305), the backward one overflows
  const VecB one = VecB::Ones();
  VecZ z;
  EXPECT_EQ(qp.solve(g, -one, one, z), Status::kNaN);
}

TEST(TailBoxQp, PatternOutputIsOptional) {
  Qp qp;
  ASSERT_TRUE(qp.factorize(MatH::Identity()));
  VecZ g = VecZ::Zero();
  g(0) = 2.0;
  g(kNz - 1) = -3.0;  // pushes the last variable to its upper bound 1
  const VecB one = VecB::Ones();
  VecZ z;
  ASSERT_EQ(qp.solve(g, -one, one, z), Status::kOk);
  EXPECT_DOUBLE_EQ(z(0), -2.0);
  EXPECT_DOUBLE_EQ(z(kNz - 1), 1.0);
}

}  // namespace
