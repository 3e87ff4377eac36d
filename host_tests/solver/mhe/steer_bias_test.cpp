// The NMHE's optional additive tractor steering bias b_t (mhe_types.hpp, off by default) and
// the offset-free closed loop it gives with the CeNMPC (the firmware's use, docs/ctl.md
// section 7): Jacobian against finite differences, recovery of a steady steering-sensor zero
// offset, the paper's estimator when off, and the removal of the steady tracking offset.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "run_helpers.hpp"
#include "solver/nmpc.hpp"

namespace {

using namespace tt::test::mhe_truth;
using tt::solver::Status;

constexpr double kOffset = 1.0 * kDeg;  // sensor zero offset: measured = true + offset

// The transition's Jacobian (incl. the b_t column) against central differences.
TEST(MheSteerBias, TransitionJacobianMatchesFiniteDifferences) {
  const sv::Model<double> model(sv::Geometry{}, sv::ModelVariant::kDerived);
  sv::MheVec<double> s;
  s << 1.0, 2.0, 0.3, -1.2, 1.5, 0.1, 1.1, 0.05, -0.02, 0.9, 0.8, 0.95;
  sv::Input<double> u;
  u << 0.12, -0.04;
  for (const bool with_bias : {false, true}) {
    sv::MheVec<double> sn;
    sv::MheMat<double> X;
    Eigen::Matrix<double, mh::kNs, tt::solver::kNu> Bu;
    mh::transition(model, s, u, 0.2, sn, &X, &Bu, with_bias);
    for (int j = 0; j < mh::kNs; ++j) {
      const double h = 1e-6;
      sv::MheVec<double> sp = s;
      sv::MheVec<double> sm = s;
      sp(j) += h;
      sm(j) -= h;
      sv::MheVec<double> fp;
      sv::MheVec<double> fm;
      mh::transition<double>(model, sp, u, 0.2, fp, nullptr, nullptr, with_bias);
      mh::transition<double>(model, sm, u, 0.2, fm, nullptr, nullptr, with_bias);
      const sv::MheVec<double> fd = (fp - fm) / (2.0 * h);
      for (int i = 0; i < mh::kNs; ++i) {
        EXPECT_NEAR(X(i, j), fd(i), 1e-7) << "bias " << with_bias << " d s" << i << " / d s" << j;
      }
    }
    if (!with_bias) {
      EXPECT_EQ(X.col(mh::kSBiasT), sv::MheVec<double>::Unit(mh::kSBiasT));  // decoupled
    } else {
      EXPECT_EQ(X.col(mh::kSBiasT).head<6>(), Bu.col(0).head<6>());  // b_t acts as delta_t
      EXPECT_NE(X(mh::kSTheta, mh::kSBiasT), 0.0);
    }
  }
}

// First sample index from which |b_t - truth| stays below tol (-1: never).
int settles_at(const Trace& tr, double truth, double tol) {
  int last_out = -1;
  for (std::size_t k = 0; k < tr.est.size(); ++k) {
    const double e = std::abs(tr.est[k](mh::kSBiasT) - truth);
    if (!(e < tol)) {
      last_out = static_cast<int>(k);
    }
  }
  return last_out + 1 < static_cast<int>(tr.est.size()) ? last_out + 1 : -1;
}

// A 1 deg zero offset of the steering sensor on the figure-8 lap (GPS 3 cm, angles 0.5 deg
// noise): the estimator with b_t (slow random walk) recovers -offset to 0.35 deg within 30 s of
// its first estimate and its yaw is better than without; with the default settings b_t stays 0.
// (The estimate keeps a small bias towards larger |b_t| that grows with the angle noise:
// 0.15 deg here, 0.3 deg with 1 deg noise.)
TEST(MheSteerBias, RecoversASteadySteeringOffsetOnTheCourse) {
  Scenario sc;
  sc.steer_offset = kOffset;
  sc.samples = 500;  // 100 s
  sc.sigma_angle = 0.5 * kDeg;
  const auto d = generate(sc);
  sv::MheSettings<double> on;
  on.estimate_steer_bias = true;
  on.sigma_process(mh::kSBiasT) = 0.0005;  // a steady offset: a slow random walk
  const Trace m = run_mhe<double>(d, on);
  ASSERT_GE(m.first_valid, 0);
  const int k = settles_at(m, -kOffset, 0.35 * kDeg);
  ASSERT_GE(k, 0) << "b_t never settled";
  EXPECT_LE(k - m.first_valid, 150) << "settled " << (k - m.first_valid) * 0.2 << " s after the first estimate";

  const Trace off = run_mhe<double>(d, sv::MheSettings<double>{});
  for (std::size_t i = static_cast<std::size_t>(off.first_valid); i < off.est.size(); ++i) {
    ASSERT_EQ(off.est[i](mh::kSBiasT), 0.0) << "sample " << i;
  }
  const int from = m.first_valid + 150;
  EXPECT_LT(rms(m, d, mh::kSTheta, from), 0.7 * rms(off, d, mh::kSTheta, from));
}

// Off (the default) the extension does not change the estimator: same estimates on data
// without an offset whatever the b_t settings, as long as estimate_steer_bias is false.
TEST(MheSteerBias, OffByDefaultIgnoresItsSettings) {
  Scenario sc;
  sc.samples = 200;
  const auto d = generate(sc);
  sv::MheSettings<double> a;
  sv::MheSettings<double> b;
  b.sigma_init(mh::kSBiasT) = 0.5;
  b.sigma_process(mh::kSBiasT) = 0.1;
  ASSERT_FALSE(a.estimate_steer_bias);
  const Trace ta = run_mhe<double>(d, a);
  const Trace tb = run_mhe<double>(d, b);
  ASSERT_EQ(ta.first_valid, tb.first_valid);
  for (std::size_t k = static_cast<std::size_t>(ta.first_valid); k < d.size(); ++k) {
    for (int i = 0; i < mh::kNs; ++i) {
      ASSERT_NEAR(ta.est[k](i), tb.est[k](i), 1e-9) << "sample " << k << " s" << i;
    }
  }
}

// Closed loop NMHE -> CeNMPC on a straight line (y = 0) with the eq. (1) plant whose steering
// sensor reads 1 deg high (the 100 Hz loop tracks the measured angle exactly, so the wheels
// sit 1 deg below every reference). Without b_t the loop keeps a steady lateral offset; with
// b_t, used as the firmware does (corrected angle = measured + b_t for the CeNMPC, published
// reference = plan - b_t), the offset goes.
struct StraightResult {
  double mean_lateral = 0.0;  // signed tractor y over the last 20 s [m]
  double bias = 0.0;          // b_t at the end [rad]
  int bad = 0;                // non-kOk solver calls after the first estimate
};

StraightResult run_straight(bool use_bias) {
  namespace s = tt::solver;
  const s::Model<double> plant;
  s::NmpcSettings ns;
  auto nmpc = std::make_unique<s::Nmpc<double>>();
  auto mhe = std::make_unique<s::Mhe<double>>();
  sv::MheSettings<double> ms;
  ms.estimate_steer_bias = use_bias;
  EXPECT_EQ(nmpc->init(ns), Status::kOk);
  mhe->init(ms);
  std::mt19937 rng(7U);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double v = 1.0;
  s::State<double> x;
  x << 0.0, 0.2, 0.0, -2.4, 0.2, 0.0;  // 20 cm left of the line
  s::Input<double> ref = s::Input<double>::Zero();  // published (measured-space) reference
  StraightResult r;
  double sum = 0.0;
  int n = 0;
  constexpr int kSamples = 400;  // 80 s
  for (int k = 0; k < kSamples; ++k) {
    // Sensors: GPS 1 cm, the steering sensor reads the true angle + offset (= the reference).
    s::Measurement<double> y;
    y << x(s::kXt) + 0.01 * n01(rng), x(s::kYt) + 0.01 * n01(rng), x(s::kXi) + 0.01 * n01(rng),
        x(s::kYi) + 0.01 * n01(rng), x(s::kTheta) - x(s::kPsi) - ref(1), v;
    const s::Input<double> u_meas = ref;
    (void)mhe->prepare();
    s::Estimate<double> e;
    const Status ms_st = mhe->feedback(y, s::kAllValid, u_meas, e);
    s::Input<double> plan = ref;
    if (e.valid()) {
      r.bad += ms_st == Status::kOk ? 0 : 1;
      const double b = use_bias ? e.steer_bias : 0.0;
      s::StateRefs<double> xref;
      for (int j = 0; j <= s::kN; ++j) {
        const double xa = e.x(s::kXt) + v * s::kTs * j;
        xref.col(j) << xa, 0.0, 0.0, xa - 2.4, 0.0, 0.0;
      }
      s::Input<double> uref;
      uref << u_meas(0) + b, u_meas(1);
      s::Input<double> u;
      (void)nmpc->prepare();
      r.bad += nmpc->feedback(e.x, e.p, xref, uref, u) == Status::kOk ? 0 : 1;
      plan << u(0) - b, u(1);
      r.bias = e.steer_bias;
    }
    ref = plan;
    // Plant: the wheels at the measured-space reference minus the sensor offset.
    s::Input<double> u_true;
    u_true << ref(0) - kOffset, ref(1);
    s::Params<double> p;
    p << v, 1.0, 1.0, 1.0, x(s::kTheta) - x(s::kPsi) - ref(1);
    s::State<double> xn;
    s::integrate(plant, x, u_true, p, s::kTs, xn);
    x = xn;
    if (k >= kSamples - 100) {
      sum += x(s::kYt);
      ++n;
    }
  }
  r.mean_lateral = sum / n;
  return r;
}

TEST(OffsetFree, EstimatedSteeringBiasRemovesTheSteadyOffset) {
  const StraightResult without = run_straight(false);
  const StraightResult with = run_straight(true);
  EXPECT_EQ(without.bad, 0);
  EXPECT_EQ(with.bad, 0);
  EXPECT_GT(std::abs(without.mean_lateral), 0.02) << "the offset should bias the paper's loop";
  EXPECT_LT(std::abs(with.mean_lateral), 0.005);
  EXPECT_LT(std::abs(with.mean_lateral), 0.2 * std::abs(without.mean_lateral));
  EXPECT_NEAR(with.bias, -kOffset, 0.2 * kDeg);  // true = measured + b_t
}

}  // namespace
