// Benchmark scenario: the nominal figure-8 closed loop (host_tests/solver/nmpc/figure8.hpp),
// one sample at a time, so that every timed call sees a realistic warm start.
#pragma once

#include "figure8.hpp"

namespace tt::bench {

template <typename S>
class Scenario {
 public:
  Scenario() { restart(); }
  void restart() {
    using namespace solver;
    (void)nmpc.init(NmpcSettings{});
    double px = 0, py = 0, h = 0, qx = 0, qy = 0, qh = 0;
    path_.at(3.0, px, py, h);
    path_.at(0.6, qx, qy, qh);
    x_ << px, py, h, qx, qy, qh;
    u_prev_.setZero();
    seg_t_ = 0;
    seg_i_ = 0;
    n_ = 0;
  }
  /// Build the inputs of the next sample (references, x0, p, uref).
  void next_inputs() {
    using namespace solver;
    if (n_ >= kSamples) {
      restart();
    }
    double d = 0;
    const double s_t = path_.track(seg_t_, x_(kXt), x_(kYt), d);
    const double s_i = path_.track(seg_i_, x_(kXi), x_(kYi), d);
    test::make_refs(path_, s_t, s_i, 1.0, xref);
    x0 = x_.cast<S>();
    p << S(1), S(1), S(1), S(1), S(0);
    uref = u_prev_.cast<S>();
  }
  /// Apply the command to the plant.
  void advance() {
    const solver::Input<double> ud = u.template cast<double>();
    test::plant_step(plant_, x_, ud, 1.0, solver::kTs);
    u_prev_ = ud;
    ++n_;
  }

  static constexpr int kSamples = 860;  // one lap
  solver::Nmpc<S> nmpc;
  solver::State<S> x0;
  solver::Params<S> p;
  solver::StateRefs<S> xref;
  solver::Input<S> uref;
  solver::Input<S> u;

 private:
  test::Figure8 path_{};
  solver::Model<double> plant_{};
  solver::State<double> x_;
  solver::Input<double> u_prev_;
  int seg_t_ = 0;
  int seg_i_ = 0;
  int n_ = 0;
};

}  // namespace tt::bench
