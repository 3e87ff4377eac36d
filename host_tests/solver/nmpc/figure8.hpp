// Test support (host only): the paper's figure-8 course (PAPER-NOTES 17: two R = 10 m circles
// with centres 2c = 50 m apart, joined by two crossing tangents), exact distance to the path,
// a time-consistent reference generator (PAPER-NOTES 16: references advanced along the path at
// v per node, starting at the projected point) and the nominal plant: eq. (1) itself with the
// nominal parameters (v, 1, 1, 1, beta = 0) held constant, integrated with 20 RK4 steps per
// sample (so the only mismatch to the controller's prediction is its 1-step discretisation).
// Note: closing beta = theta - psi - delta_i (PAPER-NOTES 5) inside eq. (1) with eta = 1 makes
// psi' independent of delta_i; eq. (1) treats beta as an exogenous measured input, so an exact
// hitch-chain plant belongs to the simulator, not to this nominal test.
#pragma once

#include <array>
#include <cmath>

#include "solver/integrator.hpp"
#include "solver/nmpc.hpp"

namespace tt::test {

struct Segment {
  double x0, y0, h0;  // start point and heading (unwrapped)
  double length;
  double kappa;       // 0: straight; +-1/R: arc
  double s0;          // arclength at the start
};

class Figure8 {
 public:
  static constexpr int kSegs = 4;
  explicit Figure8(double radius = 10.0, double c = 25.0) {
    const double a = std::asin(radius / c);
    const double straight = 2.0 * c * std::cos(a);
    const double arc = (M_PI + 2.0 * a) * radius;
    // Start at the left tangent point of line 1, through the crossing, then the right circle
    // clockwise, line 2 back through the crossing, the left circle counter-clockwise.
    const double px = -c * std::cos(a) * std::cos(a);
    const double py = -c * std::cos(a) * std::sin(a);
    segs_[0] = {px, py, a, straight, 0.0, 0.0};
    double x = 0, y = 0, h = 0;
    end_of(segs_[0], x, y, h);
    segs_[1] = {x, y, h, arc, -1.0 / radius, segs_[0].s0 + straight};
    end_of(segs_[1], x, y, h);
    segs_[2] = {x, y, h, straight, 0.0, segs_[1].s0 + arc};
    end_of(segs_[2], x, y, h);
    segs_[3] = {x, y, h, arc, 1.0 / radius, segs_[2].s0 + straight};
    total_ = segs_[3].s0 + arc;
  }
  [[nodiscard]] double length() const { return total_; }
  [[nodiscard]] const Segment& segment(int i) const { return segs_[static_cast<std::size_t>(i)]; }

  /// Point and heading at arclength s (wraps around laps; heading unwrapped per lap).
  void at(double s, double& x, double& y, double& h) const {
    const double lap = std::floor(s / total_);
    double r = s - lap * total_;
    int i = 0;
    while (i < kSegs - 1 && r > segs_[static_cast<std::size_t>(i + 1)].s0) {
      ++i;
    }
    point_on(segs_[static_cast<std::size_t>(i)], r - segs_[static_cast<std::size_t>(i)].s0, x, y, h);
  }

  /// Project (px, py) on segment i: local arclength (clamped) and unsigned distance.
  void project(int i, double px, double py, double& s_local, double& dist) const {
    const Segment& g = segs_[static_cast<std::size_t>(i)];
    if (g.kappa == 0.0) {
      const double t = (px - g.x0) * std::cos(g.h0) + (py - g.y0) * std::sin(g.h0);
      s_local = std::min(std::max(t, 0.0), g.length);
      const double qx = g.x0 + s_local * std::cos(g.h0);
      const double qy = g.y0 + s_local * std::sin(g.h0);
      dist = std::hypot(px - qx, py - qy);
    } else {
      const double R = 1.0 / std::abs(g.kappa);
      const double sg = g.kappa > 0 ? 1.0 : -1.0;
      const double cx = g.x0 - sg * R * std::sin(g.h0);
      const double cy = g.y0 + sg * R * std::cos(g.h0);
      const double a0 = std::atan2(g.y0 - cy, g.x0 - cx);
      const double ap = std::atan2(py - cy, px - cx);
      double da = sg * (ap - a0);
      while (da < -0.5) da += 2.0 * M_PI;  // allow small negative overshoot at the start
      while (da > 2.0 * M_PI - 0.5) da -= 2.0 * M_PI;
      s_local = std::min(std::max(da * R, 0.0), g.length);
      double qx = 0, qy = 0, qh = 0;
      point_on(g, s_local, qx, qy, qh);
      dist = std::hypot(px - qx, py - qy);
    }
  }

  /// Tracks the current segment (no jumps at the crossing): returns the global arclength of
  /// the projection and the distance; seg is updated.
  double track(int& seg, double px, double py, double& dist) const {
    double sl = 0, d = 0;
    project(seg, px, py, sl, d);
    const Segment& g = segs_[static_cast<std::size_t>(seg)];
    if (sl >= g.length - 1e-9) {
      const int nxt = (seg + 1) % kSegs;
      double sl2 = 0, d2 = 0;
      project(nxt, px, py, sl2, d2);
      if (sl2 > 0.0 || d2 <= d) {
        seg = nxt;
        sl = sl2;
        d = d2;
      }
    }
    dist = d;
    return segs_[static_cast<std::size_t>(seg)].s0 + sl;
  }

 private:
  static void point_on(const Segment& g, double s, double& x, double& y, double& h) {
    if (g.kappa == 0.0) {
      x = g.x0 + s * std::cos(g.h0);
      y = g.y0 + s * std::sin(g.h0);
      h = g.h0;
    } else {
      h = g.h0 + g.kappa * s;
      x = g.x0 + (std::sin(h) - std::sin(g.h0)) / g.kappa;
      y = g.y0 - (std::cos(h) - std::cos(g.h0)) / g.kappa;
    }
  }
  static void end_of(const Segment& g, double& x, double& y, double& h) { point_on(g, g.length, x, y, h); }

  std::array<Segment, kSegs> segs_{};
  double total_ = 0.0;
};

/// Nominal plant: eq. (1) with constant nominal parameters (v, 1, 1, 1, 0), 20 RK4 steps.
inline void plant_step(const solver::Model<double>& m, solver::State<double>& x,
                       const solver::Input<double>& u, double v, double dt) {
  solver::Params<double> p;
  p << v, 1.0, 1.0, 1.0, 0.0;
  solver::State<double> xn;
  solver::integrate<20>(m, x, u, p, dt, xn);
  x = xn;
}

/// Time-consistent references: tractor and trailer points advanced at v per node from their
/// projections s_t, s_i; yaws = path heading (their weights are zero in the paper's Q, S).
template <typename S>
void make_refs(const Figure8& path, double s_t, double s_i, double v, solver::StateRefs<S>& xref) {
  for (int k = 0; k <= solver::kN; ++k) {
    double x = 0, y = 0, h = 0;
    path.at(s_t + v * solver::kTs * k, x, y, h);
    xref(solver::kXt, k) = static_cast<S>(x);
    xref(solver::kYt, k) = static_cast<S>(y);
    xref(solver::kTheta, k) = static_cast<S>(h);
    path.at(s_i + v * solver::kTs * k, x, y, h);
    xref(solver::kXi, k) = static_cast<S>(x);
    xref(solver::kYi, k) = static_cast<S>(y);
    xref(solver::kPsi, k) = static_cast<S>(h);
  }
}

}  // namespace tt::test
