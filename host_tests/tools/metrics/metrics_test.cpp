#include <gtest/gtest.h>

#include <cmath>

#include "metrics/metrics.hpp"

namespace tt::metrics {
namespace {

TEST(ErrorStats, HandComputedCase) {
  const ErrorStats s = compute_stats({0.1, -0.2, 0.3, -0.4});
  EXPECT_EQ(s.n, 4U);
  EXPECT_NEAR(s.mean_abs, 0.25, 1e-12);
  EXPECT_NEAR(s.mean_signed, -0.05, 1e-12);
  EXPECT_NEAR(s.rms, std::sqrt(0.075), 1e-12);
  EXPECT_NEAR(s.max_abs, 0.4, 1e-12);
  EXPECT_NEAR(s.p95, 0.385, 1e-12);  // |e| sorted 0.1..0.4, position 0.95 * 3 = 2.85
  EXPECT_NEAR(s.std_signed, std::sqrt(0.0725), 1e-12);
}

TEST(ErrorStats, EmptyAndSingle) {
  EXPECT_EQ(compute_stats({}).n, 0U);
  const ErrorStats one = compute_stats({-0.07});
  EXPECT_NEAR(one.mean_abs, 0.07, 1e-15);
  EXPECT_NEAR(one.p95, 0.07, 1e-15);
  EXPECT_NEAR(one.std_signed, 0.0, 1e-15);
}

TEST(Percentile, InterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(percentile({5.0, 1.0, 3.0}, 50.0), 3.0);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0}, 25.0), 1.25);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0}, 100.0), 2.0);
}

TEST(SplitStats, SplitsByMatchedSegmentAndExcludesAcquisition) {
  // line of 10 m then a left arc R = 10
  const course::Course c(0.0, 0.0, 0.0,
                         {{course::Kind::Line, 10.0, 0.0, 0.0}, {course::Kind::Arc, 0.0, 10.0, 1.0}}, false);
  // samples: on the line at x = 1, 5, 9 with lateral 0.5, 0.02, -0.04; on the arc 0.1 inside
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> d{1.0, 5.0, 9.0, 12.0};
  const double a = -1.5707963267948966 + 0.2;
  const std::vector<double> x{1.0, 5.0, 9.0, 10.0 + 9.9 * std::cos(a)};
  const std::vector<double> y{0.5, 0.02, -0.04, 10.0 + 9.9 * std::sin(a)};
  const auto samples = track(c, 0, t, d, x, y);
  ASSERT_EQ(samples.size(), 4U);
  EXPECT_EQ(samples[3].match.kind, course::Kind::Arc);
  const SplitStats all = split_stats(samples, 0.0);
  EXPECT_EQ(all.straight.n, 3U);
  EXPECT_NEAR(all.straight.mean_abs, (0.5 + 0.02 + 0.04) / 3.0, 1e-12);
  EXPECT_EQ(all.curved.n, 1U);
  EXPECT_NEAR(all.curved.mean_abs, 0.1, 1e-12);
  const SplitStats excl = split_stats(samples, 2.0);  // the first sample is acquisition
  EXPECT_EQ(excl.straight.n, 2U);
  EXPECT_NEAR(excl.straight.mean_abs, 0.03, 1e-12);
  EXPECT_NEAR(excl.straight.mean_signed, -0.01, 1e-12);
  EXPECT_EQ(excl.all.n, 3U);
}

TEST(Track, RejectsMismatchedSeries) {
  const course::Course c = course::Course::figure8(10.0, 25.0);
  EXPECT_THROW((void)track(c, 0, {0.0}, {0.0}, {0.0, 1.0}, {0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace tt::metrics
