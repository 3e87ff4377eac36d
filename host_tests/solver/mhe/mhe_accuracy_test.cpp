// Moving horizon estimator, long runs (label `long`): yaw accuracy on the paper's course and the
// EKF comparison, slip-step tracking, arrival-cost boundedness over five laps.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "alloc_guard.hpp"
#include "run_helpers.hpp"

namespace {

using namespace tt::test::mhe_truth;
using tt::solver::EstimateQuality;
using tt::solver::Status;

constexpr double kRad2Deg = 180.0 / kPi;
constexpr int kSkip = 50;  // samples after initialisation excluded as convergence (10 s)

// Pooled RMS of component i over several runs.
struct Pool {
  double sq = 0.0;
  int n = 0;
  void add(const Trace& tr, const std::vector<Sample>& d, int i, int from) {
    for (std::size_t k = static_cast<std::size_t>(from); k < d.size(); ++k) {
      const double e = tr.est[k](i) - d[k].truth(i);
      sq += e * e;
      ++n;
    }
  }
  [[nodiscard]] double rms() const { return n > 0 ? std::sqrt(sq / n) : 1e9; }
};

template <typename S>
void course_accuracy(const char* tag) {
  Pool mth, mps, eth, eps;
  Pool mslip[3], eslip[3], mpos, epos;
  double mhe_max_slip = 0.0, mhe_min_slip = 2.0, ekf_max_slip = 0.0;
  for (std::uint32_t seed = 1U; seed <= 4U; ++seed) {
    Scenario sc;
    sc.seed = seed;
    const auto d = generate(sc);
    const sv::MheSettings<S> st;
    const Trace m = run_mhe<S>(d, st);
    const Trace e = run_ekf<double>(d, sv::MheSettings<double>{});  // double EKF baseline
    ASSERT_GE(m.first_valid, tt::solver::mhe::kHorizon);
    const int from = m.first_valid + kSkip;
    mth.add(m, d, 2, from);
    mps.add(m, d, 5, from);
    eth.add(e, d, 2, from);
    eps.add(e, d, 5, from);
    mpos.add(m, d, 0, from);
    epos.add(e, d, 0, from);
    for (int j = 0; j < 3; ++j) {
      mslip[j].add(m, d, tt::solver::mhe::kSSlip0 + j, from);
      eslip[j].add(e, d, tt::solver::mhe::kSSlip0 + j, from);
    }
    for (std::size_t k = static_cast<std::size_t>(m.first_valid); k < d.size(); ++k) {
      EXPECT_EQ(m.status[k], Status::kOk) << "sample " << k;
      for (int j = tt::solver::mhe::kSSlip0; j < tt::solver::mhe::kNs; ++j) {
        mhe_max_slip = std::max(mhe_max_slip, m.est[k](j));
        mhe_min_slip = std::min(mhe_min_slip, m.est[k](j));
        ekf_max_slip = std::max(ekf_max_slip, e.est[k](j));
      }
    }
  }
  std::printf("[%s] yaw RMS deg: MHE theta %.3f psi %.3f | EKF theta %.3f psi %.3f\n", tag,
              mth.rms() * kRad2Deg, mps.rms() * kRad2Deg, eth.rms() * kRad2Deg, eps.rms() * kRad2Deg);
  std::printf("[%s] x_t RMS m: MHE %.4f EKF %.4f; slip RMS MHE %.3f %.3f %.3f EKF %.3f %.3f %.3f\n", tag,
              mpos.rms(), epos.rms(), mslip[0].rms(), mslip[1].rms(), mslip[2].rms(), eslip[0].rms(),
              eslip[1].rms(), eslip[2].rms());
  std::printf("[%s] slip range MHE [%.4f, %.4f], EKF max %.4f\n", tag, mhe_min_slip, mhe_max_slip, ekf_max_slip);
  // Issue requirement: yaw RMS of tractor and trailer <= 0.5 deg after convergence.
  EXPECT_LE(mth.rms() * kRad2Deg, 0.5);
  EXPECT_LE(mps.rms() * kRad2Deg, 0.5);
  // The MHE respects the slip bounds; the EKF (same model and noise) does not.
  EXPECT_LE(mhe_max_slip, 1.0);
  EXPECT_GE(mhe_min_slip, 0.25);
  EXPECT_GT(ekf_max_slip, 1.0);
  // ... and its errors are no larger.
  EXPECT_LE(mth.rms(), eth.rms());
  EXPECT_LE(mps.rms(), eps.rms());
  EXPECT_LE(mpos.rms(), epos.rms());
  for (int j = 0; j < 3; ++j) {
    EXPECT_LE(mslip[j].rms(), eslip[j].rms()) << "slip " << j;
  }
}

TEST(MheCourse, YawRmsAndEkfComparisonDouble) { course_accuracy<double>("double"); }
TEST(MheCourse, YawRmsAndEkfComparisonFloat) { course_accuracy<float>("float"); }

// Time at which the estimate of s(i) last left the band |err| <= tol in [t_step, t_end).
double last_exit(const Trace& m, const std::vector<Sample>& d, int i, double t_step, double t_end,
                 double tol) {
  const auto k0 = static_cast<std::size_t>(t_step / 0.2);
  const auto k1 = static_cast<std::size_t>(t_end / 0.2);
  std::size_t last = k0;
  for (std::size_t k = k0; k < k1; ++k) {
    const double e = std::abs(m.est[k](i) - d[k].truth(i));
    if (!(e <= tol)) {
      last = k + 1;
    }
  }
  return static_cast<double>(last - k0) * 0.2;
}

TEST(MheSlip, MuStepTrackedWithinTenSeconds) {
  // mu multiplies the speed in every position rate: observable whenever the vehicle moves,
  // against the encoder speed v. Steps on an arc (30 s) and on a straight (70 s).
  for (const double t_step : {30.0, 70.0}) {
    for (std::uint32_t seed = 1U; seed <= 3U; ++seed) {
      Scenario sc;
      sc.seed = seed;
      sc.step_time = t_step;
      sc.step_which = tt::solver::mhe::kSMu;
      sc.step_to = 0.7;
      const auto d = generate(sc);
      const Trace m = run_mhe<double>(d, sv::MheSettings<double>{});
      const double t = last_exit(m, d, tt::solver::mhe::kSMu, t_step, t_step + 30.0, 0.05);
      std::printf("mu step at %.0f s seed %u: within 0.05 for good after %.1f s\n", t_step, seed, t);
      EXPECT_LE(t, 10.0);
    }
  }
}

TEST(MheSlip, KappaAndEtaStepTrackedOnArc) {
  // kappa scales the tractor steering and eta the trailer steering: observable only while
  // the vehicle steers (arcs, |delta_t| ~ 8 deg, |delta_i| ~ 4 deg here). Step at 30 s on the
  // first arc (22.9 s .. 62.5 s): RMS error over [40 s, 60 s] <= 0.05 and no sample off by
  // more than 0.15 (the estimates are noisier than mu: less excitation).
  for (const int which : {tt::solver::mhe::kSKappa, tt::solver::mhe::kSEta}) {
    for (std::uint32_t seed = 1U; seed <= 3U; ++seed) {
      Scenario sc;
      sc.seed = seed;
      sc.step_time = 30.0;
      sc.step_which = which;
      sc.step_to = 0.7;
      const auto d = generate(sc);
      const Trace m = run_mhe<double>(d, sv::MheSettings<double>{});
      const double r = rms(m, d, which, 200, 300);
      const double mx = max_abs_err(m, d, which, 200, 300);
      std::printf("slip %d step seed %u: RMS [40,60] s %.3f max %.3f\n", which, seed, r, mx);
      EXPECT_LE(r, 0.05);
      EXPECT_LE(mx, 0.15);
    }
  }
}

TEST(MheArrival, WeightStaysBoundedOverALongRun) {
  // P' P (the arrival-cost weight) can never exceed the process-noise information
  // W' W = diag(1/sigma_process^2): x1 = F x0 + w has covariance >= W^-2. Check the Loewner
  // bound and the information floor at every sample of five laps (about 15 minutes).
  Scenario sc;
  sc.samples = 5 * 871;
  const auto d = generate(sc);
  const sv::MheSettings<double> st;
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(st);
  const sv::MheVec<double> winv = st.sigma_process;
  double worst_ratio = 0.0;
  double max_weight = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    ASSERT_EQ(m->prepare(), Status::kOk);
    sv::Estimate<double> e;
    ASSERT_EQ(m->feedback(d[k].y, d[k].mask, d[k].u_meas, e), Status::kOk);
    if (!m->running() || k % 5U != 0U) {
      continue;
    }
    const sv::MheMat<double> info = m->window().P.transpose() * m->window().P;
    // Scaled information W^-1 (P'P) W^-1 must have eigenvalues <= 1.
    const sv::MheMat<double> scaled = winv.asDiagonal() * info * winv.asDiagonal();
    Eigen::SelfAdjointEigenSolver<sv::MheMat<double>> es(scaled, Eigen::EigenvaluesOnly);
    worst_ratio = std::max(worst_ratio, es.eigenvalues().maxCoeff());
    max_weight = std::max(max_weight, info.diagonal().maxCoeff());
    ASSERT_TRUE(info.allFinite());
    for (int i = 0; i < tt::solver::mhe::kNs; ++i) {
      EXPECT_GE(info(i, i), 1.0 / (st.sigma_max(i) * st.sigma_max(i)) * (1.0 - 1e-9));
    }
  }
  std::printf("arrival weight: max eig of W^-1 P'P W^-1 = %.6f, largest diagonal %.1f\n", worst_ratio,
              max_weight);
  EXPECT_LE(worst_ratio, 1.0 + 1e-9);
  EXPECT_GT(worst_ratio, 0.5);  // the bound is approached, i.e. the test is not vacuous
}

}  // namespace
