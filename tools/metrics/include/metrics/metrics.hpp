// Path-following error statistics for the field-run report (PAPER-NOTES items 18-20).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "course/course.hpp"

namespace tt::metrics {

/// Statistics of a set of signed cross-track errors e_k [m].
struct ErrorStats {
  std::size_t n = 0U;
  double mean_abs = 0.0;     ///< mean |e| = mean Euclidean distance to the path (paper's metric)
  double rms = 0.0;          ///< sqrt(mean e^2)
  double p95 = 0.0;          ///< 95th percentile of |e| (linear interpolation, numpy's default)
  double max_abs = 0.0;
  double mean_signed = 0.0;  ///< mean e (positive: left of the path)
  double std_signed = 0.0;   ///< population standard deviation of e
};

[[nodiscard]] ErrorStats compute_stats(const std::vector<double>& errors);
/// Linear-interpolation percentile (q in [0, 100]) of the given values (copied and sorted).
[[nodiscard]] double percentile(std::vector<double> values, double q);

/// One evaluated sample of a tracked point.
struct TrackSample {
  double time = 0.0;
  double distance = 0.0;   ///< travelled by the tractor when sampled [m]
  course::Match match{};
};

/// Split by the matched segment's kind.
struct SplitStats {
  ErrorStats straight{};
  ErrorStats curved{};
  ErrorStats all{};
};

/// Stats over samples; samples with distance < `exclude_below` are left out (0 = keep all).
[[nodiscard]] SplitStats split_stats(const std::vector<TrackSample>& samples, double exclude_below);

/// Track a sequence of points along a course (segment tracking from start_index).
[[nodiscard]] std::vector<TrackSample> track(const course::Course& course, std::size_t start_index,
                                             const std::vector<double>& t, const std::vector<double>& dist,
                                             const std::vector<double>& x, const std::vector<double>& y);

}  // namespace tt::metrics
