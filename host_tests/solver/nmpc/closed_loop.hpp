// Test support: closed loop of Nmpc<S> on the nominal plant around the figure-8.
#pragma once

#include <cmath>
#include <vector>

#include "figure8.hpp"

namespace tt::test {

struct LoopLog {
  std::vector<double> dist;        // tractor distance to the path per sample [m]
  std::vector<double> dist_trl;    // trailer distance [m]
  std::vector<int> seg;            // matched segment of the tractor
  std::vector<double> s_local;     // distance travelled into that segment [m]
  std::vector<double> ut, ui;      // commands [rad]
  std::vector<double> xt, yt;      // tractor positions
  std::vector<int> qp_iter;
  std::vector<double> kkt;
  int bad_status = 0;              // feedbacks that did not return kOk
  bool bounds_ok = true;
};

struct LoopOptions {
  int samples = 880;        // one lap at 1 m/s (171 m) and a little more
  double v = 1.0;
  int converge_iters = 0;   // 0: RTI (1 GN iteration); > 0: GN to convergence each sample
  solver::NmpcSettings settings{};
  double start_offset = 0.0;  // lateral offset of the initial tractor position [m]
};

template <typename S>
LoopLog run_closed_loop(const LoopOptions& opt) {
  using namespace solver;
  LoopLog log;
  const Figure8 path;
  const Model<double> plant(opt.settings.geometry, opt.settings.variant);
  Nmpc<S> nmpc;
  if (nmpc.init(opt.settings) != Status::kOk) {
    log.bad_status = -1;
    return log;
  }
  // Start 3 m into the first straight, trailer 2.4 m behind on the path.
  State<double> x;
  {
    double px = 0, py = 0, h = 0;
    path.at(3.0, px, py, h);
    double qx = 0, qy = 0, qh = 0;
    path.at(0.6, qx, qy, qh);
    x << px - opt.start_offset * std::sin(h), py + opt.start_offset * std::cos(h), h, qx, qy, qh;
  }
  Input<double> u_prev = Input<double>::Zero();
  int seg_t = 0;
  int seg_i = 0;
  for (int n = 0; n < opt.samples; ++n) {
    double dt_path = 0, di_path = 0;
    const double s_t = path.track(seg_t, x(kXt), x(kYt), dt_path);
    const double s_i = path.track(seg_i, x(kXi), x(kYi), di_path);
    log.dist.push_back(dt_path);
    log.dist_trl.push_back(di_path);
    log.seg.push_back(seg_t);
    log.s_local.push_back(s_t - path.segment(seg_t).s0);
    log.xt.push_back(x(kXt));
    log.yt.push_back(x(kYt));
    StateRefs<S> xref;
    make_refs(path, s_t, s_i, opt.v, xref);
    Params<S> p;
    p << static_cast<S>(opt.v), S(1), S(1), S(1), S(0);
    const State<S> x0 = x.cast<S>();
    const Input<S> uref = u_prev.cast<S>();
    Input<S> u;
    Status st = Status::kOk;
    if (opt.converge_iters > 0) {
      int it = 0;
      st = nmpc.solve(x0, p, xref, uref, u, opt.converge_iters, static_cast<S>(1e-9), it);
    } else {
      const Status ps = nmpc.prepare();
      if (ps != Status::kOk) {
        ++log.bad_status;
      }
      st = nmpc.feedback(x0, p, xref, uref, u);
    }
    if (st != Status::kOk) {
      ++log.bad_status;
    }
    const Input<double> ud = u.template cast<double>();
    // Bounds as the solver holds them (in S): exact, no tolerance.
    const double b0 = static_cast<double>(static_cast<S>(opt.settings.u_max[0]));
    const double b1 = static_cast<double>(static_cast<S>(opt.settings.u_max[1]));
    if (!(std::abs(ud(0)) <= b0 && std::abs(ud(1)) <= b1)) {
      log.bounds_ok = false;
    }
    log.ut.push_back(ud(0));
    log.ui.push_back(ud(1));
    log.qp_iter.push_back(nmpc.stats().qp_iterations);
    log.kkt.push_back(static_cast<double>(nmpc.stats().kkt_residual));
    plant_step(plant, x, ud, opt.v, kTs);
    u_prev = ud;
  }
  return log;
}

/// Max tractor distance on the straights, excluding the first `settle` metres of each straight
/// (the transient out of the arc) and the last `anticipate` metres (the controller starts the
/// next turn one horizon, v t_h = 3 m, ahead); the first straight (start on the path) counts.
inline double max_on_straights(const LoopLog& log, double settle, double anticipate,
                               double straight_length) {
  double m = 0.0;
  for (std::size_t n = 0; n < log.dist.size(); ++n) {
    const bool straight = log.seg[n] == 0 || log.seg[n] == 2;
    if (straight && log.s_local[n] > settle && log.s_local[n] < straight_length - anticipate) {
      m = std::max(m, log.dist[n]);
    }
  }
  return m;
}

inline double mean_on_arcs(const LoopLog& log) {
  double sum = 0.0;
  int cnt = 0;
  for (std::size_t n = 0; n < log.dist.size(); ++n) {
    if (log.seg[n] == 1 || log.seg[n] == 3) {
      sum += log.dist[n];
      ++cnt;
    }
  }
  return cnt > 0 ? sum / cnt : 0.0;
}

}  // namespace tt::test
