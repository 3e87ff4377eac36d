// Moving horizon estimator, fast checks: exact data, missing and bad measurements,
// initialisation, RTI bookkeeping, no heap. Long runs are in mhe_accuracy_test.cpp.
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

TEST(MheCourse, NoiseFreeDataRecoversTruth) {
  Scenario sc;
  sc.sigma_pos = 0.0;
  sc.sigma_angle = 0.0;
  sc.sigma_v = 0.0;
  sc.dropouts = 0;
  sc.samples = 400;
  const auto d = generate(sc);
  const Trace m = run_mhe<double>(d, sv::MheSettings<double>{});
  const int from = m.first_valid + kSkip;
  EXPECT_LT(max_abs_err(m, d, 0, from, sc.samples), 2e-3);
  EXPECT_LT(max_abs_err(m, d, 3, from, sc.samples), 2e-3);
  EXPECT_LT(max_abs_err(m, d, 2, from, sc.samples) * kRad2Deg, 0.1);
  EXPECT_LT(max_abs_err(m, d, 6, from, sc.samples), 1e-3);
  EXPECT_LT(max_abs_err(m, d, 8, from, sc.samples), 1e-3);
}

TEST(MheMissing, DegradedAfterConfiguredConsecutiveMissesAndRecovers) {
  Scenario sc;
  sc.dropouts = 0;
  sc.burst_at = 300;
  sc.burst_len = 8;
  sc.samples = 340;
  const auto d = generate(sc);
  sv::MheSettings<double> st;
  st.max_consecutive_misses = 5;
  auto m = std::make_unique<sv::Mhe<double>>();
  const Trace tr = run_mhe<double>(d, st, m.get());
  for (int k = 290; k < 320; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const int misses = (k >= 300 && k < 308) ? k - 300 + 1 : 0;
    const EstimateQuality want = misses >= 5 ? EstimateQuality::kDegraded : EstimateQuality::kNominal;
    EXPECT_EQ(tr.quality[uk], want) << "sample " << k;
    EXPECT_TRUE(tr.est[uk].allFinite());
    EXPECT_LT(std::hypot(tr.est[uk](0) - d[uk].truth(0), tr.est[uk](1) - d[uk].truth(1)), 0.15)
        << "dead reckoning through the gap, sample " << k;
  }
  EXPECT_EQ(m->faults().tractor_gps_missing, 8U);
  EXPECT_EQ(m->faults().trailer_gps_missing, 8U);
  EXPECT_EQ(m->counters().estimates, static_cast<std::uint32_t>(340 - tr.first_valid));
}

TEST(MheMissing, NonFiniteInputsAreRejectedCountedAndNeverReachTheEstimate) {
  Scenario sc;
  sc.samples = 200;
  sc.dropouts = 0;
  auto d = generate(sc);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  d[100].y(0) = nan;  // flagged valid but NaN
  d[110].y(3) = inf;
  d[120].y(4) = nan;  // beta
  d[130].u_meas(0) = nan;
  d[140].y(0) = 1e9;  // absurd position
  auto m = std::make_unique<sv::Mhe<double>>();
  const Trace tr = run_mhe<double>(d, sv::MheSettings<double>{}, m.get());
  for (std::size_t k = static_cast<std::size_t>(tr.first_valid); k < d.size(); ++k) {
    EXPECT_TRUE(tr.est[k].allFinite()) << k;
    EXPECT_EQ(tr.status[k], Status::kOk) << k;
  }
  EXPECT_EQ(m->faults().nonfinite_rejected, 4U);
  EXPECT_EQ(m->faults().input_rejected, 1U);
  EXPECT_EQ(m->faults().tractor_gps_missing, 2U);  // samples 100 and 140
  EXPECT_EQ(m->faults().trailer_gps_missing, 1U);  // sample 110
  EXPECT_LT(max_abs_err(tr, d, 0, 100, 200), 0.06);
}

TEST(MheInit, StartsFromTheFirstFixesNotFromTruth) {
  Scenario sc;
  sc.samples = 60;
  const auto d = generate(sc);
  auto m = std::make_unique<sv::Mhe<double>>();
  const Trace tr = run_mhe<double>(d, sv::MheSettings<double>{}, m.get());
  // The first N samples fill the window; the first estimate comes with sample N.
  EXPECT_EQ(tr.first_valid, tt::solver::mhe::kHorizon);
  for (int k = 0; k < tr.first_valid; ++k) {
    EXPECT_EQ(tr.quality[static_cast<std::size_t>(k)], EstimateQuality::kInitialising);
  }
  const auto k0 = static_cast<std::size_t>(tr.first_valid);
  EXPECT_LT(std::abs(tr.est[k0](2) - d[k0].truth(2)) * kRad2Deg, 3.0);
  EXPECT_LT(std::abs(tr.est[k0](5) - d[k0].truth(5)) * kRad2Deg, 3.0);
}

TEST(MheInit, StationaryVehicleKeepsInitialising) {
  Scenario sc;
  sc.v = 0.0;
  sc.samples = 100;
  const auto d = generate(sc);
  auto m = std::make_unique<sv::Mhe<double>>();
  const Trace tr = run_mhe<double>(d, sv::MheSettings<double>{}, m.get());
  EXPECT_EQ(tr.first_valid, -1);  // the yaws cannot be initialised without travel
  EXPECT_FALSE(m->running());
}

TEST(MheInit, CallsBeforeInitAreRefused) {
  auto m = std::make_unique<sv::Mhe<float>>();
  sv::Estimate<float> e;
  EXPECT_EQ(m->prepare(), Status::kNotInitialised);
  EXPECT_EQ(m->feedback(sv::Measurement<float>::Zero(), sv::kAllValid, sv::Input<float>::Zero(), e),
            Status::kNotInitialised);
  sv::MheSettings<float> bad;
  bad.slip_min = 2.0F;
  m->init(bad);
  EXPECT_EQ(m->prepare(), Status::kInfeasible);
}

TEST(MheRti, LatePrepareIsCountedAndRefineConverges) {
  Scenario sc;
  sc.samples = 80;
  const auto d = generate(sc);
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(sv::MheSettings<double>{});
  for (std::size_t k = 0; k < d.size(); ++k) {
    sv::Estimate<double> e;
    ASSERT_EQ(m->feedback(d[k].y, d[k].mask, d[k].u_meas, e), Status::kOk);  // no prepare()
  }
  EXPECT_EQ(m->counters().late_prepares, static_cast<std::uint32_t>(80 - 1 - tt::solver::mhe::kHorizon));
  const double before = m->cost();
  ASSERT_EQ(m->refine(30, 1e-10), Status::kOk);
  const double after = m->cost();
  EXPECT_LE(after, before * (1.0 + 1e-12));
  EXPECT_LT(m->stats().step_inf, 1e-10);
}

TEST(MheHeap, NoAllocationOnTheEstimatePath) {
  Scenario sc;
  sc.samples = 120;
  sc.burst_at = 60;
  sc.burst_len = 3;
  const auto d = generate(sc);
  auto mf = std::make_unique<sv::Mhe<float>>();
  mf->init(sv::MheSettings<float>{});
  std::vector<sv::Measurement<float>> yf;
  std::vector<sv::Input<float>> uf;
  for (const auto& s : d) {
    yf.push_back(s.y.cast<float>());
    uf.push_back(s.u_meas.cast<float>());
  }
  tt::test::AllocGuard guard;
  for (std::size_t k = 0; k < d.size(); ++k) {
    sv::Estimate<float> e;
    const Status ps = mf->prepare();
    const Status fs = mf->feedback(yf[k], d[k].mask, uf[k], e);
    if (ps != Status::kOk || fs != Status::kOk) {
      break;
    }
  }
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_TRUE(mf->running());
}


std::uint32_t g_ticks = 0U;
std::uint32_t fake_now() { return g_ticks += 10U; }  // deterministic clock: +10 per read

TEST(MheTimings, EveryPhaseIsTimedOnTheSuppliedClock) {
  Scenario sc;
  sc.samples = 60;
  sc.dropouts = 0;
  sc.burst_at = 40;
  sc.burst_len = 2;
  const auto d = generate(sc);
  const tt::perf::CycleClock clock{&fake_now, 1000000U};
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(sv::MheSettings<double>{}, clock);
  std::uint32_t init_iters = 0U;
  for (std::size_t k = 0; k < d.size(); ++k) {
    ASSERT_EQ(m->prepare(), Status::kOk);
    sv::Estimate<double> e;
    ASSERT_EQ(m->feedback(d[k].y, d[k].mask, d[k].u_meas, e), Status::kOk);
    if (e.valid() && init_iters == 0U) {
      init_iters = static_cast<std::uint32_t>(m->stats().gn_iterations);
    }
  }
  ASSERT_GE(init_iters, 2U);
  const auto& t = m->timings();
  EXPECT_EQ(t.feedback.stats().count, 60U);
  EXPECT_EQ(t.prepare.stats().count, m->counters().prepares);
  EXPECT_EQ(t.arrival.stats().count, m->counters().prepares);
  EXPECT_EQ(m->counters().prepares, static_cast<std::uint32_t>(60 - 1 - tt::solver::mhe::kHorizon));
  EXPECT_EQ(m->counters().refactorizations, 2U);  // the two samples of the burst
  EXPECT_EQ(t.factor.stats().count, m->counters().prepares + 2U + init_iters);  // + refactor + init
  EXPECT_GT(t.prepare.stats().min_or_zero(), t.arrival.stats().max);  // arrival is inside prepare
  EXPECT_EQ(t.qp.stats().count, m->counters().estimates - 1U + init_iters);
}

}  // namespace
