// The tools' baseline controller (see controller.hpp). Deliberately simple and documented in
// docs/sim.md; it is a harness check, not a result.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "course/course.hpp"
#include "field_run/controller.hpp"

namespace tt::field_run {

namespace {

using Clock = std::chrono::steady_clock;

struct RunningTime {
  std::uint64_t n = 0U;
  double min = 1e300, max = 0.0, sum = 0.0;
  void add(double us) {
    ++n;
    min = std::min(min, us);
    max = std::max(max, us);
    sum += us;
  }
  TimingRow row(const std::string& group, const std::string& name, double budget) const {
    return TimingRow{group, name, n, n ? min : 0.0, n ? sum / static_cast<double>(n) : 0.0, max, budget, 0U};
  }
};

class Pi {
 public:
  Pi(double kp, double ki, double lo, double hi) : kp_(kp), ki_(ki), lo_(lo), hi_(hi) {}
  double update(double err, double dt) {
    const double u_unsat = kp_ * err + i_;
    const double u = std::clamp(u_unsat, lo_, hi_);
    if (u == u_unsat || (u_unsat > hi_ && err < 0.0) || (u_unsat < lo_ && err > 0.0)) {
      i_ += ki_ * err * dt;  // conditional integration (anti-windup)
    }
    return u;
  }

 private:
  double kp_, ki_, lo_, hi_;
  double i_ = 0.0;
};

class Baseline final : public ControllerUnderTest {
 public:
  void init(const scenario::Scenario& sc) override {
    course_ = sc.course;
    std::size_t idx = 0;
    double local = 0.0;
    course_.locate(sc.start_along, idx, local);
    tracker_ = std::make_unique<course::SegmentTracker>(course_, idx);
    const double tl = sc.plant.geometry.hitch_offset + sc.plant.geometry.drawbar + sc.plant.geometry.trailer_length;
    course_.locate(course_.closed() ? sc.start_along - tl : std::max(0.0, sc.start_along - tl), idx, local);
    trailer_tracker_ = std::make_unique<course::SegmentTracker>(course_, idx);
    speed_ref_ = sc.speed;
    wheelbase_ = sc.plant.geometry.wheelbase;  // the baseline knows the nominal wheelbase only
  }

  void tick(std::uint64_t now_us, const plant::SensorFrame& s, plant::PlantCommand& out) override {
    const auto t0 = Clock::now();
    const double dt = 0.01;
    // speed filter and dead reckoning with the measured steering angle
    v_f_ += (s.wheel_speed - v_f_) * 0.05;
    if (have_fix_) {
      x_ += dt * v_f_ * std::cos(th_);
      y_ += dt * v_f_ * std::sin(th_);
      th_ += dt * v_f_ * std::tan(s.steer_tractor) / wheelbase_;
    }
    if (s.gps_new) {
      ++fixes_;
      if (!s.gps.valid) {
        ++missing_;
      } else {
        const auto g0 = Clock::now();
        guidance(s);
        guidance_time_.add(std::chrono::duration<double, std::micro>(Clock::now() - g0).count());
      }
    }
    // 100 Hz PI steering loops on the measured angles, speed cascade
    out.tractor_valve = steer_t_.update(ref_t_ - s.steer_tractor, dt);
    out.trailer_valve = steer_i_.update(ref_i_ - s.steer_trailer, dt);
    // nominal pedal map (2.5 m/s per unit pedal) as feed-forward plus PI on the filtered speed
    const double pedal_ref = std::clamp(speed_ref_ / 2.5 + speed_.update(speed_ref_ - v_f_, dt), 0.0, 1.0);
    out.pedal_valve = std::clamp(8.0 * (pedal_ref - s.pedal), -1.0, 1.0);
    (void)now_us;
    loop_time_.add(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }

  [[nodiscard]] Telemetry telemetry() const override {
    Telemetry t{};
    t.engaged = have_fix_;
    t.ref_delta_t = ref_t_;
    t.ref_delta_i = ref_i_;
    t.ref_speed = speed_ref_;
    t.estimate_valid = have_fix_;
    t.est_x = x_;
    t.est_y = y_;
    t.est_theta = th_;
    t.est_v = v_f_;
    t.est_mu = std::nan("");
    t.est_kappa = std::nan("");
    t.est_eta = std::nan("");
    t.est_xi = std::nan("");
    t.est_yi = std::nan("");
    t.est_psi = std::nan("");
    t.est_beta = std::nan("");
    return t;
  }

  [[nodiscard]] ControllerReport report() const override {
    ControllerReport r{};
    r.name = "baseline";
    r.description =
        "tools/field_run baseline: fixed-gain GPS/odometry observer, pure pursuit (2.5 m) for the tractor, "
        "proportional trailer-joint law, PI steering loops, PI speed cascade. NOT the paper's CeNMPC/NMHE.";
    r.timing.push_back(guidance_time_.row("baseline", "5 Hz guidance", 200000.0));
    r.timing.push_back(loop_time_.row("100 Hz loops", "tick (guidance included)", 10000.0));
    r.counters["gps_fixes"] = static_cast<double>(fixes_);
    r.counters["gps_missing"] = static_cast<double>(missing_);
    r.notes.push_back("The baseline has no reference-generator choice: [controller] reference and look_ahead do "
                      "not change its runs.");
    return r;
  }

 private:
  void guidance(const plant::SensorFrame& s) {
    const double zx = s.gps.tractor_x;
    const double zy = s.gps.tractor_y;
    if (!have_fix_) {
      x_ = zx;
      y_ = zy;
      const course::Match m = tracker_->update(zx, zy);
      th_ = course_.heading_at(m.s);  // initial yaw from the path tangent (PAPER-NOTES item 9)
      have_fix_ = true;
    } else {
      const double ex = zx - x_;
      const double ey = zy - y_;
      const double e_lat = -std::sin(th_) * ex + std::cos(th_) * ey;
      x_ += 0.4 * ex;
      y_ += 0.4 * ey;
      th_ += 0.15 * e_lat;
    }
    // pure pursuit on the estimate
    const course::Match m = tracker_->update(x_, y_);
    constexpr double kLd = 2.5;
    double gx = 0.0, gy = 0.0;
    course_.point_at(m.s + kLd, gx, gy);
    const double alpha = std::atan2(gy - y_, gx - x_) - th_;
    const double curv = 2.0 * std::sin(alpha) / kLd;
    ref_t_ = std::clamp(std::atan(curv * wheelbase_), -35.0 * plant::kDeg, 35.0 * plant::kDeg);
    // trailer: proportional on its measured cross-track error
    const course::Match mt = trailer_tracker_->update(s.gps.trailer_x, s.gps.trailer_y);
    ref_i_ = std::clamp(0.6 * mt.lateral, -25.0 * plant::kDeg, 25.0 * plant::kDeg);
  }

  course::Course course_{};
  std::unique_ptr<course::SegmentTracker> tracker_, trailer_tracker_;
  double wheelbase_ = 1.4;
  double speed_ref_ = 1.0;
  bool have_fix_ = false;
  double x_ = 0.0, y_ = 0.0, th_ = 0.0, v_f_ = 0.0;
  double ref_t_ = 0.0, ref_i_ = 0.0;
  Pi steer_t_{12.0, 6.0, -1.0, 1.0};
  Pi steer_i_{12.0, 6.0, -1.0, 1.0};
  Pi speed_{0.4, 0.3, -0.5, 0.5};
  std::uint64_t fixes_ = 0U, missing_ = 0U;
  RunningTime guidance_time_{}, loop_time_{};
};

}  // namespace

std::unique_ptr<ControllerUnderTest> make_baseline() { return std::make_unique<Baseline>(); }

}  // namespace tt::field_run
