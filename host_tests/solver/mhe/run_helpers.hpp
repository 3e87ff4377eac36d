// Host-only helpers: run the MHE and the EKF over a generated data set and score them.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "solver/ekf.hpp"
#include "solver/mhe.hpp"
#include "truth.hpp"

namespace tt::test::mhe_truth {

struct Trace {
  std::vector<sv::MheVec<double>> est;  // s order; NaN rows before initialisation
  std::vector<sv::EstimateQuality> quality;
  std::vector<sv::Status> status;
  int first_valid = -1;
};

inline sv::MheVec<double> to_s(const sv::Estimate<double>& e) {
  sv::MheVec<double> s;
  s.head<6>() = e.x;
  for (int j = 0; j < sv::kNp; ++j) {
    s(mh::kParamToS[static_cast<std::size_t>(j)]) = e.p(j);
  }
  s(mh::kSBiasT) = e.steer_bias;
  return s;
}

template <typename S>
sv::Estimate<double> to_double(const sv::Estimate<S>& e) {
  sv::Estimate<double> d;
  d.x = e.x.template cast<double>();
  d.p = e.p.template cast<double>();
  d.quality = e.quality;
  d.consecutive_misses = e.consecutive_misses;
  d.sample = e.sample;
  d.steer_bias = static_cast<double>(e.steer_bias);
  return d;
}

template <typename S, int N = mh::kHorizon>
Trace run_mhe(const std::vector<Sample>& data, const sv::MheSettings<S>& settings,
              sv::Mhe<S, N>* keep = nullptr) {
  std::unique_ptr<sv::Mhe<S, N>> own;
  sv::Mhe<S, N>* m = keep;
  if (m == nullptr) {
    own = std::make_unique<sv::Mhe<S, N>>();
    m = own.get();
  }
  m->init(settings);
  Trace tr;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const sv::Status ps = m->prepare();
    sv::Estimate<S> e;
    const sv::Status fs = m->feedback(data[k].y.cast<S>(), data[k].mask,
                                      data[k].u_meas.cast<S>(), e);
    tr.status.push_back(ps != sv::Status::kOk ? ps : fs);
    tr.quality.push_back(e.quality);
    if (e.valid()) {
      if (tr.first_valid < 0) {
        tr.first_valid = static_cast<int>(k);
      }
      tr.est.push_back(to_s(to_double(e)));
    } else {
      tr.est.push_back(sv::MheVec<double>::Constant(std::nan("")));
    }
  }
  return tr;
}

/// Same initialisation rule as the MHE (first fix, yaw towards the first fix >= 0.5 m away).
inline sv::MheVec<double> first_fix_guess(const std::vector<Sample>& d, double min_disp = 0.5) {
  sv::MheVec<double> s = sv::MheVec<double>::Zero();
  s(0) = d[0].y(0);
  s(1) = d[0].y(1);
  s(3) = d[0].y(2);
  s(4) = d[0].y(3);
  bool ht = false, hi = false;
  for (std::size_t k = 1; k < d.size() && !(ht && hi); ++k) {
    if (!d[k].mask[0]) {
      continue;
    }
    const double dx = d[k].y(0) - s(0), dy = d[k].y(1) - s(1);
    const double ex = d[k].y(2) - s(3), ey = d[k].y(3) - s(4);
    if (!ht && std::hypot(dx, dy) >= min_disp) {
      s(2) = std::atan2(dy, dx);
      ht = true;
    }
    if (!hi && std::hypot(ex, ey) >= min_disp) {
      s(5) = std::atan2(ey, ex);
      hi = true;
    }
  }
  s(5) = s(2) + mh::wrap_pi(s(5) - s(2));
  s(6) = d[0].y(5);
  s(7) = d[0].y(4);
  s(mh::kSBiasT) = 0.0;
  s(mh::kSMu) = s(mh::kSKappa) = s(mh::kSEta) = 1.0;
  return s;
}

template <typename S>
Trace run_ekf(const std::vector<Sample>& data, const sv::MheSettings<S>& settings) {
  sv::TrailerEkf<S> ekf;
  ekf.init(settings, first_fix_guess(data).cast<S>());
  Trace tr;
  tr.first_valid = 0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    if (k > 0) {
      (void)ekf.predict(data[k - 1].u_meas.cast<S>());
    }
    tr.status.push_back(ekf.update(data[k].y.cast<S>(), data[k].mask, data[k].u_meas.cast<S>()));
    tr.quality.push_back(sv::EstimateQuality::kNominal);
    tr.est.push_back(ekf.state().template cast<double>());
  }
  return tr;
}

/// RMS error of s component i over samples [from, to).
inline double rms(const Trace& tr, const std::vector<Sample>& d, int i, int from, int to = -1) {
  if (to < 0) {
    to = static_cast<int>(d.size());
  }
  double acc = 0.0;
  int n = 0;
  for (int k = from; k < to; ++k) {
    const double e = tr.est[static_cast<std::size_t>(k)](i) - d[static_cast<std::size_t>(k)].truth(i);
    if (std::isfinite(e)) {
      acc += e * e;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(acc / n) : std::nan("");
}

inline double max_abs_err(const Trace& tr, const std::vector<Sample>& d, int i, int from, int to) {
  double m = 0.0;
  for (int k = from; k < to; ++k) {
    const double e = std::abs(tr.est[static_cast<std::size_t>(k)](i) - d[static_cast<std::size_t>(k)].truth(i));
    m = std::isfinite(e) ? std::max(m, e) : 1e9;
  }
  return m;
}

}  // namespace tt::test::mhe_truth
