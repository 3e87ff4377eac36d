// BoxQp: KKT optimality on random strictly convex QPs, feasibility under the iteration cap,
// warm start, NaN detection.
#include "solver/box_qp.hpp"

#include <gtest/gtest.h>

#include <random>

namespace tt::solver {
namespace {

constexpr int kN = 30;
using Qp = BoxQp<double, kN>;

void random_qp(std::mt19937& rng, Qp::Mat& H, Qp::Vec& g, Qp::Vec& lb, Qp::Vec& ub) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Qp::Mat M;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      M(i, j) = nd(rng);
    }
  }
  H = M * M.transpose() + 0.1 * Qp::Mat::Identity();
  for (int i = 0; i < kN; ++i) {
    g(i) = 5.0 * nd(rng);
    lb(i) = -0.5 - 0.5 * std::abs(nd(rng));
    ub(i) = 0.5 + 0.5 * std::abs(nd(rng));
  }
}

// Independent KKT check: z feasible, multipliers q = H z + g with the right sign on the bounds,
// zero on free variables.
double kkt_violation(const Qp::Mat& H, const Qp::Vec& g, const Qp::Vec& lb, const Qp::Vec& ub,
                     const Qp::Vec& z) {
  const Qp::Vec q = H * z + g;
  double v = 0.0;
  for (int i = 0; i < kN; ++i) {
    v = std::max(v, std::max(lb(i) - z(i), z(i) - ub(i)));
    if (z(i) <= lb(i)) {
      v = std::max(v, -q(i));
    } else if (z(i) >= ub(i)) {
      v = std::max(v, q(i));
    } else {
      v = std::max(v, std::abs(q(i)));
    }
  }
  return v;
}

TEST(BoxQp, RandomProblemsReachTheKktPoint) {
  std::mt19937 rng(2024U);
  int total_active = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Qp::Mat H;
    Qp::Vec g, lb, ub;
    random_qp(rng, H, g, lb, ub);
    Qp qp;
    Qp::WorkingSet ws;
    ws.fill(Qp::Bound::kFree);
    Qp::Vec z = Qp::Vec::Zero();
    const Qp::Result r = qp.solve(H, g, lb, ub, z, ws, 4 * kN, 1e-12);
    ASSERT_EQ(r.status, Status::kOk) << "trial " << trial;
    EXPECT_LT(kkt_violation(H, g, lb, ub, z), 1e-9);
    EXPECT_LT(r.kkt_residual, 1e-9);
    total_active += r.active;
    // Warm start from the optimal working set: one solve confirms it.
    Qp::Vec z2 = Qp::Vec::Zero();
    Qp::WorkingSet ws2 = ws;
    Qp qp2;
    const Qp::Result r2 = qp2.solve(H, g, lb, ub, z2, ws2, 4 * kN, 1e-12);
    EXPECT_EQ(r2.status, Status::kOk);
    EXPECT_EQ(r2.iterations, 1);
    EXPECT_LT((z2 - z).cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_GT(total_active, 50);  // the problems do exercise the bounds
}

TEST(BoxQp, IterationCapKeepsTheIterateFeasible) {
  std::mt19937 rng(77U);
  int capped = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Qp::Mat H;
    Qp::Vec g, lb, ub;
    random_qp(rng, H, g, lb, ub);
    g *= 10.0;  // many active bounds
    Qp qp;
    Qp::WorkingSet ws;
    ws.fill(Qp::Bound::kFree);
    Qp::Vec z = Qp::Vec::Zero();
    const Qp::Result r = qp.solve(H, g, lb, ub, z, ws, 2, 1e-12);
    EXPECT_LE(r.iterations, 2);
    capped += r.status == Status::kMaxIter ? 1 : 0;
    for (int i = 0; i < kN; ++i) {
      EXPECT_GE(z(i), lb(i));
      EXPECT_LE(z(i), ub(i));
    }
    EXPECT_GT(r.kkt_residual, 0.0);
  }
  EXPECT_EQ(capped, 20);
}

TEST(BoxQp, NonFiniteDataIsReportedAsNaN) {
  std::mt19937 rng(5U);
  Qp::Mat H;
  Qp::Vec g, lb, ub;
  random_qp(rng, H, g, lb, ub);
  H(3, 3) = std::numeric_limits<double>::quiet_NaN();
  Qp qp;
  Qp::WorkingSet ws;
  ws.fill(Qp::Bound::kFree);
  Qp::Vec z = Qp::Vec::Zero();
  const Qp::Result r = qp.solve(H, g, lb, ub, z, ws, 10, 1e-12);
  EXPECT_EQ(r.status, Status::kNaN);
}

}  // namespace
}  // namespace tt::solver
