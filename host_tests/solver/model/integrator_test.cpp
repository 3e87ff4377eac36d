// Integrator with forward sensitivities: against a plain dense RK4 on the augmented
// (state + variational) system, against central finite differences, and the accuracy that
// chose kRk4Steps (docs/nmpc.md).
#include "solver/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace tt::solver {
namespace {

using S = double;
constexpr int kNz = kNx + kNu + kNp;  // 13 sensitivity columns
using Gmat = Eigen::Matrix<S, kNx, kNz>;

// Textbook RK4 on x' = f, G' = [Ac Ac Bc Pc] with G = [dx/dx0 dx/du dx/dp]; no structure used.
void reference_rk4(const Model<S>& m, const State<S>& x0, const Input<S>& u, const Params<S>& p,
                   S dt, int steps, State<S>& x, Gmat& G) {
  x = x0;
  G.setZero();
  G.leftCols<kNx>().setIdentity();
  const S h = dt / steps;
  auto deriv = [&](const State<S>& xs, const Gmat& Gs, State<S>& dx, Gmat& dG) {
    StateJac<S> Ac;
    InputJac<S> Bc;
    ParamJac<S> Pc;
    m.jacobians(xs, u, p, dx, Ac, Bc, Pc);
    dG = Ac * Gs;
    dG.middleCols<kNu>(kNx) += Bc;
    dG.rightCols<kNp>() += Pc;
  };
  for (int i = 0; i < steps; ++i) {
    State<S> k1, k2, k3, k4;
    Gmat K1, K2, K3, K4;
    deriv(x, G, k1, K1);
    deriv(x + 0.5 * h * k1, G + 0.5 * h * K1, k2, K2);
    deriv(x + 0.5 * h * k2, G + 0.5 * h * K2, k3, K3);
    deriv(x + h * k3, G + h * K3, k4, K4);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    G += h / 6.0 * (K1 + 2.0 * K2 + 2.0 * K3 + K4);
  }
}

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

template <int kSteps>
void check_against_reference(ModelVariant variant) {
  const Model<S> m(Geometry{}, variant);
  std::mt19937 rng(42U);
  for (int trial = 0; trial < 100; ++trial) {
    const Point pt = random_point(rng);
    Sensitivities<S> s;
    integrate_sens<kSteps>(m, pt.x, pt.u, pt.p, kTs, s);
    State<S> xr;
    Gmat G;
    reference_rk4(m, pt.x, pt.u, pt.p, kTs, kSteps, xr, G);
    EXPECT_LT((s.x_next - xr).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((s.A - G.leftCols<kNx>()).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((s.B - G.middleCols<kNu>(kNx)).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((s.P - G.rightCols<kNp>()).cwiseAbs().maxCoeff(), 1e-13);
    State<S> xn;
    integrate<kSteps>(m, pt.x, pt.u, pt.p, kTs, xn);
    EXPECT_EQ(xn, s.x_next);
  }
}

TEST(Integrator, EqualsTextbookRk4WithVariationalEquations) {
  check_against_reference<1>(ModelVariant::kPaperEq1);
  check_against_reference<2>(ModelVariant::kPaperEq1);
  check_against_reference<3>(ModelVariant::kDerived);
}

TEST(Integrator, SensitivitiesMatchCentralFiniteDifferences) {
  const Model<S> m;
  std::mt19937 rng(5U);
  const S h = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Point pt = random_point(rng);
    Sensitivities<S> s;
    integrate_sens(m, pt.x, pt.u, pt.p, kTs, s);
    for (int j = 0; j < kNz; ++j) {
      Point a = pt;
      Point b = pt;
      if (j < kNx) {
        a.x(j) += h;
        b.x(j) -= h;
      } else if (j < kNx + kNu) {
        a.u(j - kNx) += h;
        b.u(j - kNx) -= h;
      } else {
        a.p(j - kNx - kNu) += h;
        b.p(j - kNx - kNu) -= h;
      }
      State<S> xa;
      State<S> xb;
      integrate(m, a.x, a.u, a.p, kTs, xa);
      integrate(m, b.x, b.u, b.p, kTs, xb);
      const State<S> fd = (xa - xb) / (2.0 * h);
      State<S> an;
      if (j < kNx) {
        an = s.A.col(j);
      } else if (j < kNx + kNu) {
        an = s.B.col(j - kNx);
      } else {
        an = s.P.col(j - kNx - kNu);
      }
      EXPECT_LT((fd - an).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial << " column " << j;
    }
  }
}

// The accuracy that chose kRk4Steps: worst one-interval position error against a converged
// reference (RK4 with 256 steps) over the operating envelope (|delta| at its bounds, v <= 2).
TEST(Integrator, ChosenStepCountIsAccurateEnough) {
  const Model<S> m(Geometry{}, ModelVariant::kDerived);
  std::mt19937 rng(11U);
  S worst1 = 0.0;
  S worst2 = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Point pt = random_point(rng);
    pt.u << (trial % 2 == 0 ? 0.6109 : -0.6109), (trial % 3 == 0 ? 0.4363 : -0.4363);
    pt.p(kV) = 2.0;
    pt.p(kMu) = 1.0;
    pt.p(kKappa) = 1.0;
    pt.p(kEta) = 1.0;
    State<S> x1;
    State<S> x2;
    State<S> xr;
    integrate<1>(m, pt.x, pt.u, pt.p, kTs, x1);
    integrate<2>(m, pt.x, pt.u, pt.p, kTs, x2);
    integrate<256>(m, pt.x, pt.u, pt.p, kTs, xr);
    worst1 = std::max(worst1, (x1 - xr).cwiseAbs().maxCoeff());
    worst2 = std::max(worst2, (x2 - xr).cwiseAbs().maxCoeff());
  }
  std::printf("RK4 worst one-interval error at v = 2 m/s, full lock: 1 step %.3e, 2 steps %.3e\n",
              worst1, worst2);
  // One step: below 5e-6 m per interval at twice the paper's speed and full lock (< 1e-4 m over
  // the 15-interval horizon; the error scales with v^5), i.e. at the level of float32's
  // resolution of a 100 m coordinate (~8e-6 m) and three orders below the 1 cm tracking goal.
  EXPECT_LT(worst1, 5e-6);
  EXPECT_LT(worst2, worst1);
}

TEST(Integrator, FloatAgreesWithDouble) {
  const Model<float> mf;
  const Model<double> md;
  std::mt19937 rng(3U);
  for (int trial = 0; trial < 50; ++trial) {
    const Point pt = random_point(rng);
    Sensitivities<float> sf;
    Sensitivities<double> sd;
    integrate_sens(mf, State<float>(pt.x.cast<float>()), Input<float>(pt.u.cast<float>()),
                   Params<float>(pt.p.cast<float>()), static_cast<float>(kTs), sf);
    integrate_sens(md, pt.x, pt.u, pt.p, kTs, sd);
    EXPECT_LT((sf.x_next.cast<double>() - sd.x_next).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((sf.A.cast<double>() - sd.A).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((sf.B.cast<double>() - sd.B).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((sf.P.cast<double>() - sd.P).cwiseAbs().maxCoeff(), 1e-5);
  }
}

}  // namespace
}  // namespace tt::solver
