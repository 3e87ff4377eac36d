// Model of eq. (1): hand-derived Jacobians against central finite differences (float64), the
// l-term sign of the two variants, and the steady articulation on R = 10 m (PAPER-NOTES 1).
#include "solver/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tt::solver {
namespace {

using S = double;

struct Point {
  State<S> x;
  Input<S> u;
  Params<S> p;
};

Point random_point(std::mt19937& rng) {
  std::uniform_real_distribution<S> pos(-20.0, 20.0);
  std::uniform_real_distribution<S> yaw(-4.0, 4.0);
  std::uniform_real_distribution<S> dt(-0.61, 0.61);
  std::uniform_real_distribution<S> di(-0.43, 0.43);
  std::uniform_real_distribution<S> slip(0.25, 1.0);
  std::uniform_real_distribution<S> v(0.2, 2.0);
  std::uniform_real_distribution<S> beta(-0.5, 0.5);
  Point pt;
  pt.x << pos(rng), pos(rng), yaw(rng), pos(rng), pos(rng), yaw(rng);
  pt.u << dt(rng), di(rng);
  pt.p << v(rng), slip(rng), slip(rng), slip(rng), beta(rng);
  return pt;
}

template <int kCols, typename Perturb>
Eigen::Matrix<S, kNx, kCols> fd_jacobian(const Model<S>& m, const Point& pt, Perturb perturb) {
  Eigen::Matrix<S, kNx, kCols> J;
  const S h = 1e-6;
  for (int j = 0; j < kCols; ++j) {
    Point a = pt;
    Point b = pt;
    perturb(a, j, h);
    perturb(b, j, -h);
    State<S> fa;
    State<S> fb;
    m.rhs(a.x, a.u, a.p, fa);
    m.rhs(b.x, b.u, b.p, fb);
    J.col(j) = (fa - fb) / (2.0 * h);
  }
  return J;
}

class ModelJacobians : public ::testing::TestWithParam<ModelVariant> {};

TEST_P(ModelJacobians, MatchCentralFiniteDifferences) {
  const Model<S> m(Geometry{}, GetParam());
  std::mt19937 rng(1234U);
  for (int trial = 0; trial < 200; ++trial) {
    const Point pt = random_point(rng);
    State<S> f;
    StateJac<S> Ac;
    InputJac<S> Bc;
    ParamJac<S> Pc;
    m.jacobians(pt.x, pt.u, pt.p, f, Ac, Bc, Pc);
    State<S> f2;
    m.rhs(pt.x, pt.u, pt.p, f2);
    EXPECT_LT((f - f2).cwiseAbs().maxCoeff(), 1e-14);
    const auto Ax = fd_jacobian<kNx>(m, pt, [](Point& q, int j, S h) { q.x(j) += h; });
    const auto Bu = fd_jacobian<kNu>(m, pt, [](Point& q, int j, S h) { q.u(j) += h; });
    const auto Pp = fd_jacobian<kNp>(m, pt, [](Point& q, int j, S h) { q.p(j) += h; });
    EXPECT_LT((Ac - Ax).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    EXPECT_LT((Bc - Bu).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    EXPECT_LT((Pc - Pp).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, ModelJacobians,
                         ::testing::Values(ModelVariant::kPaperEq1, ModelVariant::kDerived));

TEST(Model, StructuralZerosOfTheStateJacobian) {
  const Model<S> m;
  std::mt19937 rng(7U);
  const Point pt = random_point(rng);
  State<S> f;
  StateJac<S> Ac;
  InputJac<S> Bc;
  ParamJac<S> Pc;
  m.jacobians(pt.x, pt.u, pt.p, f, Ac, Bc, Pc);
  int nnz = 0;
  for (int i = 0; i < kNx; ++i) {
    for (int j = 0; j < kNx; ++j) {
      nnz += Ac(i, j) != 0.0 ? 1 : 0;
    }
  }
  EXPECT_EQ(nnz, 4);
  EXPECT_EQ(Bc.row(kXt).norm() + Bc.row(kYt).norm() + Bc.row(kXi).norm() + Bc.row(kYi).norm(), 0.0);
}

TEST(Model, LTermSignIsTheOnlyDifferenceBetweenVariants) {
  EXPECT_EQ(l_term_sign(ModelVariant::kPaperEq1), 1.0);
  EXPECT_EQ(l_term_sign(ModelVariant::kDerived), -1.0);
  const Model<S> paper(Geometry{}, ModelVariant::kPaperEq1);
  const Model<S> derived(Geometry{}, ModelVariant::kDerived);
  State<S> x = State<S>::Zero();
  Input<S> u(0.3, 0.0);
  Params<S> p;
  p << 1.0, 1.0, 1.0, 1.0, 0.0;
  State<S> fp;
  State<S> fd;
  paper.rhs(x, u, p, fp);
  derived.rhs(x, u, p, fd);
  EXPECT_EQ(fp.head<5>(), fd.head<5>());
  // beta = delta_i = 0: psi' is the l-term alone; a left steer swings the trailer right (derived).
  const S expected = (1.1 / 1.4) * std::tan(0.3) / 1.3;
  EXPECT_NEAR(fp(kPsi), expected, 1e-15);
  EXPECT_NEAR(fd(kPsi), -expected, 1e-15);
}

// Steady turn at radius R: theta' = psi' with delta_i = 0 gives the steady hitch angle beta.
S steady_articulation(ModelVariant variant, S radius) {
  const Model<S> m(Geometry{}, variant);
  const Input<S> u(std::atan(1.4 / radius), 0.0);
  S beta = 0.0;
  for (int it = 0; it < 60; ++it) {  // Newton on psi'(beta) - theta' = 0
    Params<S> p;
    p << 1.0, 1.0, 1.0, 1.0, beta;
    State<S> f;
    StateJac<S> Ac;
    InputJac<S> Bc;
    ParamJac<S> Pc;
    m.jacobians(State<S>::Zero(), u, p, f, Ac, Bc, Pc);
    beta -= (f(kPsi) - f(kTheta)) / Pc(kPsi, kBeta);
  }
  return beta;
}

TEST(Model, SteadyArticulationOnTenMetreRadius) {
  const S deg = 180.0 / M_PI;
  const S paper = steady_articulation(ModelVariant::kPaperEq1, 10.0) * deg;
  const S derived = steady_articulation(ModelVariant::kDerived, 10.0) * deg;
  // Closed forms: sin b +- (l/L_t)(L_t/R) cos b = L_i / R.
  EXPECT_NEAR(paper, (std::asin(0.13 / std::hypot(1.0, 0.11)) - std::atan(0.11)) * deg, 1e-9);
  EXPECT_NEAR(derived, (std::asin(0.13 / std::hypot(1.0, 0.11)) + std::atan(0.11)) * deg, 1e-9);
  EXPECT_GT(paper, 1.0);
  EXPECT_LT(paper, 1.5);
  EXPECT_GT(derived, 13.0);
  EXPECT_LT(derived, 15.0);
}

TEST(Model, FloatInstantiationAgreesWithDouble) {
  const Model<float> mf;
  const Model<double> md;
  std::mt19937 rng(99U);
  const Point pt = random_point(rng);
  State<float> ff;
  State<double> fd;
  mf.rhs(pt.x.cast<float>(), pt.u.cast<float>(), pt.p.cast<float>(), ff);
  md.rhs(pt.x, pt.u, pt.p, fd);
  EXPECT_LT((ff.cast<double>() - fd).cwiseAbs().maxCoeff(), 1e-5);
}

}  // namespace
}  // namespace tt::solver
