#include "metrics/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tt::metrics {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1U);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1U, values.size() - 1U);
  const double frac = pos - static_cast<double>(lo);
  return values[lo] + frac * (values[hi] - values[lo]);
}

ErrorStats compute_stats(const std::vector<double>& errors) {
  ErrorStats s{};
  s.n = errors.size();
  if (errors.empty()) {
    return s;
  }
  double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0;
  std::vector<double> absv;
  absv.reserve(errors.size());
  for (double e : errors) {
    sum += e;
    sum_abs += std::fabs(e);
    sum_sq += e * e;
    absv.push_back(std::fabs(e));
    s.max_abs = std::max(s.max_abs, std::fabs(e));
  }
  const double n = static_cast<double>(errors.size());
  s.mean_abs = sum_abs / n;
  s.mean_signed = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double e : errors) {
    var += (e - s.mean_signed) * (e - s.mean_signed);
  }
  s.std_signed = std::sqrt(var / n);
  s.p95 = percentile(std::move(absv), 95.0);
  return s;
}

SplitStats split_stats(const std::vector<TrackSample>& samples, double exclude_below) {
  std::vector<double> st, cu, all;
  for (const auto& s : samples) {
    if (s.distance < exclude_below) {
      continue;
    }
    (s.match.kind == course::Kind::Line ? st : cu).push_back(s.match.lateral);
    all.push_back(s.match.lateral);
  }
  return SplitStats{compute_stats(st), compute_stats(cu), compute_stats(all)};
}

std::vector<TrackSample> track(const course::Course& course, std::size_t start_index,
                               const std::vector<double>& t, const std::vector<double>& dist,
                               const std::vector<double>& x, const std::vector<double>& y) {
  if (t.size() != x.size() || t.size() != y.size() || t.size() != dist.size()) {
    throw std::invalid_argument("metrics::track: series of different lengths");
  }
  course::SegmentTracker tr(course, start_index);
  std::vector<TrackSample> out;
  out.reserve(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    out.push_back(TrackSample{t[k], dist[k], tr.update(x[k], y[k])});
  }
  return out;
}

}  // namespace tt::metrics
