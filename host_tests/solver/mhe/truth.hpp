// Host-only truth generator for the estimator tests (not the project's plant simulator):
// the paper's figure-8 course (PAPER-NOTES 17: two R = 10 m circles, centres 2c = 50 m apart,
// joined by crossing tangents), a pure-pursuit driver, the estimator's own model eq. (1)
// integrated with 4 RK4 steps per sample (the estimator uses 1), the paper's sensor noise and
// GPS dropouts. Everything is seeded and deterministic.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "solver/integrator.hpp"
#include "solver/mhe_types.hpp"
#include "solver/model.hpp"

namespace tt::test::mhe_truth {

namespace sv = tt::solver;
namespace mh = tt::solver::mhe;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// Figure-8 course as line and arc segments, parametrised by arc length.
class Course {
 public:
  explicit Course(double c = 25.0, double R = 10.0) : R_(R) {
    alpha_ = std::asin(R / c);
    ls_ = std::sqrt(c * c - R * R);
    arc_ = R * (kPi + 2.0 * alpha_);
    c_ = c;
  }
  [[nodiscard]] double length() const { return 4.0 * ls_ + 2.0 * arc_; }

  /// Position, heading and curvature at arc length s (wraps around the lap).
  void at(double s, double& x, double& y, double& hdg, double& curv) const {
    const double L = length();
    s = std::fmod(s, L);
    if (s < 0) {
      s += L;
    }
    const double ca = std::cos(alpha_);
    const double sa = std::sin(alpha_);
    // 1: origin -> T1 along +alpha
    if (s < ls_) {
      x = s * ca;
      y = s * sa;
      hdg = alpha_;
      curv = 0.0;
      return;
    }
    s -= ls_;
    // 2: clockwise arc around (c, 0) from T1 to T2
    if (s < arc_) {
      const double a0 = std::atan2(ls_ * sa, ls_ * ca - c_);  // angle of T1 from the centre
      const double a = a0 - s / R_;
      x = c_ + R_ * std::cos(a);
      y = R_ * std::sin(a);
      hdg = alpha_ - s / R_;
      curv = -1.0 / R_;
      return;
    }
    s -= arc_;
    // 3: T2 -> origin -> T3 along pi - alpha (two straight halves)
    if (s < 2.0 * ls_) {
      const double d = s - ls_;  // signed distance from the origin
      x = -d * ca;
      y = d * sa;
      hdg = alpha_ - (kPi + 2.0 * alpha_);
      curv = 0.0;
      return;
    }
    s -= 2.0 * ls_;
    // 4: counter-clockwise arc around (-c, 0) from T3 to T4
    if (s < arc_) {
      const double a0 = std::atan2(ls_ * sa, -ls_ * ca + c_);
      const double a = a0 + s / R_;
      x = -c_ + R_ * std::cos(a);
      y = R_ * std::sin(a);
      hdg = alpha_ - (kPi + 2.0 * alpha_) + s / R_;
      curv = 1.0 / R_;
      return;
    }
    s -= arc_;
    // 5: T4 -> origin along +alpha
    const double d = ls_ - s;
    x = -d * ca;
    y = -d * sa;
    hdg = alpha_;
    curv = 0.0;
  }

 private:
  double R_, c_, alpha_, ls_, arc_;
};

struct Sample {
  sv::MheVec<double> truth;        // s after this sample's state (node value), s order
  sv::Measurement<double> y;       // measured
  sv::MeasurementValid mask{};     // what the receiver delivered
  sv::Input<double> u_meas;        // measured steering (applied over the next interval)
  sv::Input<double> u_true;
};

struct Scenario {
  double v = 1.0;              // encoder speed [m/s]
  double mu = 1.0, kappa = 1.0, eta = 1.0;
  double step_time = -1.0;     // time of a slip step (< 0: none)
  int step_which = mh::kSMu;   // which slip steps (s index)
  double step_to = 0.7;
  double sigma_pos = 0.03, sigma_angle = 1.0 * kDeg, sigma_v = 0.1;
  int dropouts = 11;           // random single GPS misses per 871 samples
  int burst_at = -1;           // start sample of a burst of misses (< 0: none)
  int burst_len = 0;
  double steer_offset = 0.0;   // zero offset of the tractor's steering sensor [rad] (truth b_t = -offset)
  double lookahead = 2.5;      // pure-pursuit look-ahead [m]
  double trailer_gain = 0.5;   // delta_i = gain * delta_t
  std::uint32_t seed = 1U;
  int samples = 871;
};

inline std::vector<Sample> generate(const Scenario& sc) {
  const Course course;
  sv::Model<double> model;
  const double dt = 0.2;
  std::mt19937 rng(sc.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<bool> miss(static_cast<std::size_t>(sc.samples), false);
  {
    std::uniform_int_distribution<int> pick(20, sc.samples - 1);
    for (int i = 0; i < sc.dropouts; ++i) {
      miss[static_cast<std::size_t>(pick(rng))] = true;
    }
    for (int i = 0; i < sc.burst_len; ++i) {
      const int k = sc.burst_at + i;
      if (k >= 0 && k < sc.samples) {
        miss[static_cast<std::size_t>(k)] = true;
      }
    }
  }
  // Initial pose on the course at s = 0, trailer 2.5 m behind.
  double x0, y0, h0, k0;
  course.at(0.0, x0, y0, h0, k0);
  sv::State<double> x;
  x << x0, y0, h0, x0 - 2.5 * std::cos(h0), y0 - 2.5 * std::sin(h0), h0;
  double s_proj = 0.0;
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(sc.samples));
  double mu = sc.mu, kappa = sc.kappa, eta = sc.eta;
  for (int k = 0; k < sc.samples; ++k) {
    const double t = k * dt;
    double slips[3] = {mu, kappa, eta};
    if (sc.step_time >= 0.0 && t >= sc.step_time) {
      slips[sc.step_which - mh::kSMu] = sc.step_to;
    }
    // Driver: pure pursuit on the tractor's rear axle.
    double best = 1e300;
    double s_best = s_proj;
    for (int i = -50; i <= 150; ++i) {
      const double s = s_proj + 0.01 * i;
      double px, py, ph, pk;
      course.at(s, px, py, ph, pk);
      const double d = (px - x(0)) * (px - x(0)) + (py - x(1)) * (py - x(1));
      if (d < best) {
        best = d;
        s_best = s;
      }
    }
    s_proj = s_best;
    double tx, ty, th, tk;
    course.at(s_proj + sc.lookahead, tx, ty, th, tk);
    const double a = std::atan2(ty - x(1), tx - x(0)) - x(2);
    const double aw = std::atan2(std::sin(a), std::cos(a));
    double dlt = std::atan(2.0 * 1.4 * std::sin(aw) / sc.lookahead);
    dlt = std::clamp(dlt, -35.0 * kDeg, 35.0 * kDeg);
    const double dli = std::clamp(sc.trailer_gain * dlt, -25.0 * kDeg, 25.0 * kDeg);
    const double beta = x(2) - x(5) - dli;  // hitch-angle identity (PAPER-NOTES 5)

    Sample smp;
    smp.truth << x, sc.v, beta, -sc.steer_offset, slips[0], slips[1], slips[2];
    smp.u_true << dlt, dli;
    const bool lost = miss[static_cast<std::size_t>(k)];
    smp.y << x(0) + sc.sigma_pos * n01(rng), x(1) + sc.sigma_pos * n01(rng),
        x(3) + sc.sigma_pos * n01(rng), x(4) + sc.sigma_pos * n01(rng),
        beta + sc.sigma_angle * n01(rng), sc.v + sc.sigma_v * n01(rng);
    smp.mask = {!lost, !lost, !lost, !lost, true, true};
    smp.u_meas << dlt + sc.steer_offset + sc.sigma_angle * n01(rng), dli + sc.sigma_angle * n01(rng);
    out.push_back(smp);

    // Advance the truth over the interval with the inputs held.
    sv::Params<double> p;
    p << sc.v, slips[0], slips[1], slips[2], beta;
    sv::State<double> xn;
    sv::integrate<4>(model, x, smp.u_true, p, dt, xn);
    x = xn;
  }
  return out;
}

}  // namespace tt::test::mhe_truth
