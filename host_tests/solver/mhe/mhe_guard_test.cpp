// Guards and rejection paths of the estimators (mhe.hpp, ekf.hpp): invalid slip
// bounds, calls out of order, iteration caps, measurements that would poison the estimate, and
// the EKF's zero-variance and non-finite guards. Short runs only (a few windows).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "run_helpers.hpp"

namespace {

using namespace tt::test::mhe_truth;
using tt::solver::EstimateQuality;
using tt::solver::Status;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Sample> short_run(int samples) {
  Scenario sc;
  sc.dropouts = 0;
  sc.samples = samples;
  return generate(sc);
}

// ---- Mhe: settings and call order ------------------------------------------------------

TEST(MheGuard, EveryInvalidSlipBoundIsRefusedByPrepareAndFeedback) {
  struct Bad {
    const char* what;
    double lo, hi;
  };
  const Bad cases[] = {{"min > max", 1.2, 1.0}, {"min zero", 0.0, 1.5}, {"min negative", -0.1, 1.5},
                       {"min NaN", kNaN, 1.5},   {"max +inf", 0.25, kInf}};
  auto m = std::make_unique<sv::Mhe<double>>();
  for (const Bad& c : cases) {
    sv::MheSettings<double> s;
    s.slip_min = c.lo;
    s.slip_max = c.hi;
    m->init(s);
    sv::Estimate<double> e;
    EXPECT_EQ(m->prepare(), Status::kInfeasible) << c.what;
    EXPECT_EQ(m->feedback(sv::Measurement<double>::Zero(), sv::kAllValid, sv::Input<double>::Zero(), e),
              Status::kInfeasible)
        << c.what;
    EXPECT_EQ(m->counters().estimates, 0U) << c.what;
    EXPECT_FALSE(m->running()) << c.what;
  }
}

TEST(MheGuard, RefineBeforeTheFirstWindowIsRefused) {
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(sv::MheSettings<double>{});
  EXPECT_EQ(m->refine(5, 1e-9), Status::kNotInitialised);
}

TEST(MheGuard, SecondPrepareOfTheSameSampleDoesNothing) {
  const auto d = short_run(40);
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(sv::MheSettings<double>{});
  std::size_t k = 0;
  for (; k < d.size() && !m->running(); ++k) {
    sv::Estimate<double> e;
    ASSERT_EQ(m->prepare(), Status::kOk);
    ASSERT_EQ(m->feedback(d[k].y, d[k].mask, d[k].u_meas, e), Status::kOk);
  }
  ASSERT_TRUE(m->running());
  ASSERT_EQ(m->prepare(), Status::kOk);
  const std::uint32_t once = m->counters().prepares;
  EXPECT_EQ(m->prepare(), Status::kOk);
  EXPECT_EQ(m->counters().prepares, once);  // not linearised twice
  sv::Estimate<double> e;
  EXPECT_EQ(m->feedback(d[k].y, d[k].mask, d[k].u_meas, e), Status::kOk);
  EXPECT_EQ(m->counters().late_prepares, 0U);
}

TEST(MheGuard, RefineIterationCountIsClampedToZeroAndToTheCap) {
  const auto d = short_run(40);
  auto m = std::make_unique<sv::Mhe<double>>();
  (void)run_mhe<double>(d, sv::MheSettings<double>{}, m.get());
  ASSERT_TRUE(m->running());
  EXPECT_EQ(m->refine(-3, 1e-9), Status::kMaxIter);  // a negative cap runs no iteration
  // A tolerance of 0 is never met: the loop stops at its cap, not at the requested 1000.
  EXPECT_EQ(m->refine(1000, 0.0), Status::kMaxIter);
  EXPECT_EQ(m->stats().gn_iterations, 100);  // Mhe::kMaxRefine
  sv::Estimate<double> e;
  m->current_estimate(e);
  EXPECT_TRUE(e.x.allFinite());
}

/// Runs 60 samples with settings s; every estimate after the first window is ok and near truth.
/// Also: the window cost with these settings is finite and positive.
void expect_tracks(const sv::MheSettings<double>& s) {
  const auto d = short_run(60);
  auto m = std::make_unique<sv::Mhe<double>>();
  const Trace tr = run_mhe<double>(d, s, m.get());
  ASSERT_GE(tr.first_valid, 0);
  for (std::size_t k = static_cast<std::size_t>(tr.first_valid); k < d.size(); ++k) {
    EXPECT_EQ(tr.status[k], Status::kOk) << k;
    EXPECT_LT(std::abs(tr.est[k](mh::kSXt) - d[k].truth(mh::kSXt)), 0.2) << k;
  }
  const double c = m->cost();
  EXPECT_TRUE(std::isfinite(c));
  EXPECT_GT(c, 0.0);
}

TEST(MheGuard, WithoutHitchPseudoMeasurementTheEstimatorStillTracks) {
  sv::MheSettings<double> s;
  s.sigma_hitch = 0.0;  // disables the articulation identity term
  expect_tracks(s);
}

TEST(MheGuard, WithTheSteeringRateTermTheEstimatorStillTracks) {
  sv::MheSettings<double> s;
  s.sigma_du << 0.02, 0.02;  // optional term, off by default
  expect_tracks(s);
}

TEST(MheGuard, ConsecutiveMissCounterSaturatesInsteadOfWrapping) {
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(sv::MheSettings<double>{});
  const sv::MeasurementValid none{};
  sv::Estimate<double> e;
  for (int k = 0; k < 60003; ++k) {  // no fix at all: the estimator keeps initialising
    ASSERT_EQ(m->feedback(sv::Measurement<double>::Zero(), none, sv::Input<double>::Zero(), e), Status::kOk);
  }
  EXPECT_EQ(e.consecutive_misses, 60000U);  // a wrap to 0 would look like a fresh fix
  EXPECT_EQ(e.quality, EstimateQuality::kInitialising);
}

// ---- Mhe: initialisation from the first window -----------------------------------------

TEST(MheInit, OldestSampleWithoutTrailerFixDelaysTheStartByOneSample) {
  auto d = short_run(40);
  const Trace clean = run_mhe<double>(d, sv::MheSettings<double>{});
  ASSERT_GE(clean.first_valid, 0);
  d[0].mask[mh::kYXi] = false;
  d[0].mask[mh::kYYi] = false;
  const Trace late = run_mhe<double>(d, sv::MheSettings<double>{});
  EXPECT_EQ(late.first_valid, clean.first_valid + 1);
}

TEST(MheInit, TrailerWithoutFixesAfterTheFirstSampleDelaysTheStart) {
  auto d = short_run(60);
  const Trace clean = run_mhe<double>(d, sv::MheSettings<double>{});
  ASSERT_GE(clean.first_valid, 0);
  for (std::size_t k = 1U; k <= 20U; ++k) {  // the tractor moves, the trailer's heading is unknown
    d[k].mask[mh::kYXi] = false;
    d[k].mask[mh::kYYi] = false;
  }
  const Trace late = run_mhe<double>(d, sv::MheSettings<double>{});
  ASSERT_GE(late.first_valid, 0);
  EXPECT_GT(late.first_valid, clean.first_valid);
  for (int k = 0; k < late.first_valid; ++k) {
    EXPECT_EQ(late.quality[static_cast<std::size_t>(k)], EstimateQuality::kInitialising) << k;
  }
}

TEST(MheInit, WithoutSpeedAndHitchMeasurementsTheyStartAtZeroAndPositionsStillFit) {
  auto d = short_run(40);
  for (Sample& s : d) {
    s.mask[mh::kYV] = false;
    s.mask[mh::kYBeta] = false;
  }
  auto m = std::make_unique<sv::Mhe<double>>();
  const Trace tr = run_mhe<double>(d, sv::MheSettings<double>{}, m.get());
  ASSERT_GE(tr.first_valid, 0);
  EXPECT_EQ(m->faults().v_missing, 40U);
  EXPECT_EQ(m->faults().beta_missing, 40U);
  const std::size_t last = d.size() - 1U;
  EXPECT_EQ(tr.status[last], Status::kOk);
  EXPECT_TRUE(tr.est[last].allFinite());
  // The speed is observable from the fixes alone.
  EXPECT_LT(std::abs(tr.est[last](mh::kSV) - d[last].truth(mh::kSV)), 0.3);
}

// ---- Mhe: a finite but absurd measurement ----------------------------------------------

TEST(MheGuard, AbsurdSpeedMeasurementNeverYieldsANonFiniteEstimate) {
  auto d = short_run(60);
  auto m = std::make_unique<sv::Mhe<double>>();
  m->init(sv::MheSettings<double>{});
  bool saw_nan_status = false;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (k >= 30U && k < 33U) {
      d[k].y(mh::kYV) = 1.0e200;  // finite, so the sanitiser lets it through
    }
    sv::Estimate<double> e;
    (void)m->prepare();
    const Status st = m->feedback(d[k].y, d[k].mask, d[k].u_meas, e);
    saw_nan_status = saw_nan_status || st == Status::kNaN;
    if (st == Status::kOk && e.valid()) {
      EXPECT_TRUE(e.x.allFinite()) << k;
      EXPECT_TRUE(e.p.allFinite()) << k;
    }
    if (st == Status::kNaN) {
      EXPECT_TRUE(e.x.allFinite()) << k;  // the safe output: prediction or zero, never NaN
    }
  }
  EXPECT_TRUE(saw_nan_status);
  EXPECT_GT(m->counters().failed_steps, 0U);
}

// ---- TrailerEkf ------------------------------------------------------------------------

/// Settings with no prior, input or measurement variance: every innovation variance is 0.
sv::MheSettings<double> zero_variance() {
  sv::MheSettings<double> s;
  s.sigma_init.setZero();
  s.sigma_u.setZero();
  s.sigma_y.setZero();
  return s;
}

sv::MheVec<double> at_rest() {
  sv::MheVec<double> s0 = sv::MheVec<double>::Zero();
  s0(mh::kSMu) = s0(mh::kSKappa) = s0(mh::kSEta) = 1.0;
  return s0;
}

TEST(EkfGuard, CallsBeforeInitAreRefusedAndReportInitialising) {
  sv::TrailerEkf<double> ekf;
  EXPECT_EQ(ekf.predict(sv::Input<double>::Zero()), Status::kNotInitialised);
  EXPECT_EQ(ekf.update(sv::Measurement<double>::Zero(), sv::kAllValid, sv::Input<double>::Zero()),
            Status::kNotInitialised);
  sv::Estimate<double> e;
  ekf.estimate(e);
  EXPECT_EQ(e.quality, EstimateQuality::kInitialising);
  ekf.init(sv::MheSettings<double>{}, sv::MheVec<double>::Zero());
  ekf.estimate(e);
  EXPECT_EQ(e.quality, EstimateQuality::kNominal);
}

TEST(EkfGuard, NonFiniteStateIsReportedByPredictAndUpdate) {
  sv::TrailerEkf<double> ekf;
  sv::MheVec<double> s0 = at_rest();
  s0(mh::kSV) = kNaN;
  ekf.init(sv::MheSettings<double>{}, s0);
  EXPECT_EQ(ekf.predict(sv::Input<double>::Zero()), Status::kNaN);
  sv::MeasurementValid none{};
  EXPECT_EQ(ekf.update(sv::Measurement<double>::Zero(), none, sv::Input<double>::Zero()), Status::kNaN);
}

TEST(EkfGuard, ZeroInnovationVarianceIsRejectedNotDividedBy) {
  sv::MheSettings<double> s = zero_variance();
  s.sigma_hitch = 0.0;  // no pseudo-measurement: the first measurement row divides
  sv::TrailerEkf<double> ekf;
  ekf.init(s, at_rest());
  EXPECT_EQ(ekf.update(sv::Measurement<double>::Zero(), sv::kAllValid, sv::Input<double>::Zero()),
            Status::kNaN);
  sv::MeasurementValid none{};
  EXPECT_EQ(ekf.update(sv::Measurement<double>::Zero(), none, sv::Input<double>::Zero()), Status::kOk);
}

TEST(EkfGuard, ZeroVarianceHitchPseudoMeasurementIsRejected) {
  sv::MheSettings<double> s = zero_variance();
  s.sigma_hitch = 1e-200;  // r2 underflows to 0 and Sigma is 0: the denominator is 0
  sv::TrailerEkf<double> ekf;
  ekf.init(s, at_rest());
  sv::MeasurementValid none{};
  EXPECT_EQ(ekf.update(sv::Measurement<double>::Zero(), none, sv::Input<double>::Zero()), Status::kNaN);
  // A NaN measured hitch angle skips the pseudo-measurement instead.
  EXPECT_EQ(ekf.update(sv::Measurement<double>::Zero(), none, sv::Input<double>(0.0, kNaN)), Status::kOk);
}

}  // namespace
