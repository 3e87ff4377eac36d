// Pre-generated figure-8 data for the MHE benchmarks (three laps, the paper's sensor noise and
// dropouts), converted once to the benchmark's scalar type.
#pragma once

#include <vector>

#include "truth.hpp"

namespace tt::bench {

template <typename S>
struct MheData {
  std::vector<solver::Measurement<S>> y;
  std::vector<solver::MeasurementValid> mask;
  std::vector<solver::Input<S>> u;
  MheData() {
    test::mhe_truth::Scenario sc;
    sc.samples = 3 * 871;
    sc.dropouts = 33;
    const auto d = test::mhe_truth::generate(sc);
    for (const auto& s : d) {
      y.push_back(s.y.template cast<S>());
      mask.push_back(s.mask);
      u.push_back(s.u_meas.template cast<S>());
    }
  }
  [[nodiscard]] std::size_t size() const { return y.size(); }
};

}  // namespace tt::bench
