// The firmware's App (firmware/include/firmware/app.hpp) as a controller-under-test: the one
// adapter between the plant's sensor frame and the App's SensorInputs / ActuatorOutputs.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

#include <string>

#include "board/cycle_clock.hpp"
#include "drivers/gnss/gnss_driver.hpp"
#include "drivers/sensors/angle_sensors.hpp"
#include "gnss_sim.hpp"
#include "sim_adc.hpp"
#include "field_run/controller.hpp"
#include "firmware/app.hpp"
#include "firmware/driver_adapters.hpp"

namespace tt::field_run {

namespace {

struct Acc {
  std::uint64_t n = 0U;
  double min = std::numeric_limits<double>::infinity(), max = 0.0, sum = 0.0;
  void add(double v) {
    ++n;
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v;
  }
  TimingRow row(const std::string& g, const std::string& name, double budget = 0.0, std::uint64_t over = 0U) const {
    return TimingRow{g, name, n, n ? min : 0.0, n ? sum / static_cast<double>(n) : 0.0, max, budget, over};
  }
};

fw::PathSpec to_path(const course::Course& c) {
  fw::PathSpec p{};
  const auto& segs = c.segments();
  if (segs.size() > fw::kMaxSegments) {
    throw std::runtime_error(fmt::format("firmware path: the course has {} segments, the firmware takes at most {}",
                                         segs.size(), fw::kMaxSegments));
  }
  p.x0_m = static_cast<float>(segs.front().x0);
  p.y0_m = static_cast<float>(segs.front().y0);
  p.heading0_rad = static_cast<float>(segs.front().heading0);
  // A closed course is the firmware's closed path (laps, tracker across the seam); an open one
  // ends with the firmware's end-of-path stop.
  p.closed = c.closed();
  for (const course::Segment& s : segs) {
    p.seg[p.count] = fw::SegmentSpec{static_cast<float>(s.length), static_cast<float>(s.curvature())};
    ++p.count;
  }
  return p;
}

// The field's geodetic origin (the paper's group is at KU Leuven): ENU of the course = ENU of
// the GNSS driver's local frame.
constexpr double kOriginLat = 50.8633, kOriginLon = 4.6806, kOriginH = 60.0, kGeoidSep = 47.0;

/// One NMEA GGA sentence (8 decimals of arc-minutes, about 0.02 mm) for a fix at epoch time t.
std::string gga(double t, const drivers::gnss::Geodetic* g) {
  const double tod = 43200.0 + t;  // the run starts at 12:00:00 UTC
  const int hh = static_cast<int>(tod / 3600.0) % 24;
  const int mm = static_cast<int>(std::fmod(tod, 3600.0) / 60.0);
  const double ss = std::fmod(tod, 60.0);
  std::string body;
  if (g == nullptr) {
    body = fmt::format("GPGGA,{:02d}{:02d}{:05.2f},,,,,0,00,,,M,,M,,", hh, mm, ss);
  } else {
    const double alat = std::fabs(g->lat_deg), alon = std::fabs(g->lon_deg);
    const int dlat = static_cast<int>(alat), dlon = static_cast<int>(alon);
    body = fmt::format("GPGGA,{:02d}{:02d}{:05.2f},{:02d}{:011.8f},{},{:03d}{:011.8f},{},4,14,0.7,{:.4f},M,{:.3f},M,1.0,0001",
                       hh, mm, ss, dlat, (alat - dlat) * 60.0, g->lat_deg >= 0.0 ? 'N' : 'S', dlon,
                       (alon - dlon) * 60.0, g->lon_deg >= 0.0 ? 'E' : 'W', g->height_m - kGeoidSep, kGeoidSep);
  }
  unsigned cs = 0U;
  for (char c : body) {
    cs ^= static_cast<unsigned char>(c);
  }
  return fmt::format("${}*{:02X}\r\n", body, cs);
}

drivers::gnss::GnssConfig gnss_config() {
  drivers::gnss::GnssConfig c{};
  c.origin_valid = true;
  c.origin = drivers::gnss::Geodetic{kOriginLat, kOriginLon, kOriginH};
  c.origin_from_first_fix = false;
  return c;
}

// Angle sensors on the simulated board (board/sim) and read by the firmware's sensor drivers.
// The plant's readings (offset and 1 deg resolution applied) set the sensor models' angles;
// the ADC quantises (12 bit, 5 V); calibrations match the models exactly (the gains are exact
// in Q16.16): potentiometer 0.05 V/deg, joint sensor 0.04 V/deg, hitch sensor 0.02 V/deg.
constexpr std::uint8_t kChSteer = 0U, kChJoint = 1U, kChHitch = 2U;

drivers::sensors::PotCalibration pot_cal() {
  drivers::sensors::PotCalibration c{};
  c.offset_counts = 2048;
  c.gain_deg_per_count = fx::Q16_16::from_double(5.0 / 4096.0 / 0.05);
  return c;
}
drivers::sensors::InductiveCalibration inductive_cal(double volts_per_deg, int max_abs_deg) {
  drivers::sensors::InductiveCalibration c{};
  c.zero_counts = 2048;
  c.gain_deg_per_count = fx::Q16_16::from_double(5.0 / 4096.0 / volts_per_deg);
  c.max_abs_angle_deg = fx::Q16_16::from_int(max_abs_deg);
  return c;
}

// Simulated time in ns for the virtual clock (one App per process uses it at a time).
std::uint64_t g_virtual_ns = 0U;
std::uint32_t virtual_now() { return static_cast<std::uint32_t>(g_virtual_ns & 0xFFFFFFFFULL); }

// The "ctl" commissioning of the firmware for a field run (docs/ctl.md, each item measured there).
// Values a commissioning engineer measures on the vehicle are taken from the scenario's actuator
// description (the valve deadband and the steering step response), as a calibration would.
void apply_ctl_tuning(const scenario::Scenario& sc, fw::AppConfig& cfg) {
  // 1. Valve deadband compensation of both 100 Hz steering loops: add the commissioned deadband
  //    to every command above 2 % (below it the loop is on target within the 1 deg sensor step).
  constexpr double kDeadbandThreshold = 0.02;
  cfg.loops.steer_t.deadband = sc.plant.tractor_actuator.deadband;
  cfg.loops.steer_t.deadband_threshold = kDeadbandThreshold;
  cfg.loops.steer_i.deadband = sc.plant.trailer_actuator.deadband;
  cfg.loops.steer_i.deadband_threshold = kDeadbandThreshold;
  // 2. Delay compensation: the CeNMPC's first input acts after the estimate's age plus the
  //    steering's dead time and valve lag plus half a control period (first-order-plus-dead-
  //    time reading of the tractor's steering step response).
  constexpr double kHalfPeriod = 0.1;
  cfg.est_ctrl.predict_lead_s = static_cast<float>(sc.plant.tractor_actuator.dead_time +
                                                   sc.plant.tractor_actuator.valve_lag + kHalfPeriod);
  // 3. Tractor position weights (stage and terminal) three times the paper's: measured optimum
  //    of the seed sweeps with the delay compensation and the steering bias of item 6 (without
  //    item 6, x2 was the optimum and x4 marginally stable; with it, x3 and x4 are stable for
  //    leads of 0.25-0.4 s, docs/ctl.md 7.3).
  constexpr double kTractorPositionWeightScale = 3.0;
  for (const std::size_t k : {std::size_t{0}, std::size_t{1}}) {
    cfg.nmpc.q[k] *= kTractorPositionWeightScale;
    cfg.nmpc.s[k] *= kTractorPositionWeightScale;
  }
  // 4. Trailer joint: input reference = the hitch chain's steady-state joint angle from the
  //    path curvature (docs/ctl.md section 8; 20.6 deg on R = 10 m, which puts the trailer axle
  //    on the arc instead of 7 cm inside it), with the chain's measured geometry M and d, and
  //    the joint's full 25 deg bound. Before, without this feed-forward, the joint was limited
  //    to +-0.1 rad: eq. (1) with beta held over the horizon predicts a trailer authority of
  //    the joint that the chain does not have (docs/ctl.md section 2), and with the full bound
  //    and the eq. (1) feed-forward the CeNMPC drove the joint into its bound.
  constexpr float kTrailerJointLimitRad = 0.4363323F;  // 25 deg
  cfg.guidance.joint_ff = fw::JointFeedForward::kChain;
  cfg.vehicle.hitch_offset_m = static_cast<float>(sc.plant.geometry.hitch_offset);
  cfg.vehicle.drawbar_m = static_cast<float>(sc.plant.geometry.drawbar);
  cfg.vehicle.delta_i_max_rad = kTrailerJointLimitRad;
  // 5. Steering trim (integral action through the tractor's input reference), 10 s: the
  //    measured optimum of 3 / 10 / 30 s.
  constexpr float kTrimTauS = 10.0F;
  cfg.guidance.trim_tau_s = kTrimTauS;
  // 6. Offset-free steering (docs/ctl.md section 7): the NMHE estimates an additive bias of the
  //    tractor's steering angle (the 0.5 deg sensor zero offset and the front sliding angle,
  //    which the slips cannot represent), and the task corrects the angle by it for the
  //    references and the CeNMPC and converts the published reference back.
  //    Random walk of 0.17 deg per sample: it follows the terrain's sliding angles (10 m
  //    correlation) better than the solver's default 0.1 deg (docs/ctl.md 7.3).
  constexpr float kSteerBiasWalkRad = 0.003F;
  cfg.mhe.estimate_steer_bias = true;
  cfg.mhe.sigma_process(solver::mhe::kSBiasT) = kSteerBiasWalkRad;
  cfg.est_ctrl.steer_bias_from_estimator = true;
  // 7. NMHE weights for this sensor set (measured by the seed sweeps of docs/ctl.md 7.3): the
  //    articulation pseudo-measurement theta - psi = beta + delta_i at 4 deg instead of 1 deg
  //    (its residual carries the joint sensor's zero offset and 1 deg steps, and the NMHE's
  //    theta is the course angle, which differs from the heading by the crab angle), and the
  //    GPS positions at 2.5 cm instead of the paper's 3 cm (2 cm noise and a 1 cm slow bias).
  constexpr float kSigmaHitchRad = 0.07F;
  constexpr float kSigmaGpsM = 0.025F;
  cfg.mhe.sigma_hitch = kSigmaHitchRad;
  for (const int c : {0, 1, 2, 3}) {
    cfg.mhe.sigma_y(c) = kSigmaGpsM;
  }
  // 8. NMHE trailer GPS positions at 10 cm (with item 4, docs/ctl.md section 8): while the joint
  //    moves to and from its 20 deg feed-forward, eq. (1)'s trailer channel (section 2)
  //    mispredicts the trailer, and at 2.5 cm its GPS residuals can pull the states the trailer
  //    shares with the tractor (theta through the articulation, b_t through the l-term; my
  //    reading, not isolated). Measured: ten-seed means flat between 7.5 and 15 cm.
  constexpr float kSigmaTrailerGpsM = 0.1F;
  cfg.mhe.sigma_y(solver::mhe::kYXi) = kSigmaTrailerGpsM;
  cfg.mhe.sigma_y(solver::mhe::kYYi) = kSigmaTrailerGpsM;
}

class FirmwareController final : public ControllerUnderTest {
 public:
  explicit FirmwareController(ClockMode mode)
      : app_(std::make_unique<fw::App>()),
        mode_(mode),
        gnss_cfg_(gnss_config()),
        drv_t_(std::make_unique<drivers::gnss::GnssDriver>(uart_t_, gnss_cfg_)),
        drv_i_(std::make_unique<drivers::gnss::GnssDriver>(uart_i_, gnss_cfg_)) {
    (void)frame_.set_origin(gnss_cfg_.origin);
    if (!pot_.configure(pot_cal()) || !joint_.configure(inductive_cal(0.04, 45)) ||
        !hitch_.configure(inductive_cal(0.02, 85))) {
      throw std::runtime_error("firmware adapter: a sensor calibration was rejected by the drivers");
    }
  }

  void init(const scenario::Scenario& sc) override {
    if (mode_ == ClockMode::Real) {
      board::cycle_clock_init();
      clock_ = board::cycle_clock();
    } else {
      g_virtual_ns = 0U;
      clock_ = perf::CycleClock{&virtual_now, 1000000000U};
    }
    fw::AppConfig cfg = fw::default_config();
    cfg.path = to_path(sc.course);
    // The path starts where the course starts; a run starting further along is not supported
    // by the firmware's path (it acquires from its start).
    cfg.guidance.generator = sc.controller.reference == "paper" ? fw::RefGenerator::kPaperLookahead
                                                                : fw::RefGenerator::kTimeConsistent;
    cfg.guidance.lookahead_m = static_cast<float>(sc.controller.look_ahead);
    cfg.guidance.cruise_speed_mps = static_cast<float>(sc.speed);
    cfg.vehicle.L_t_m = static_cast<float>(sc.plant.geometry.wheelbase);
    cfg.vehicle.L_i_m = static_cast<float>(sc.plant.geometry.trailer_length);
    // l stays 1.1 m as printed (PAPER-NOTES item 2); only the sign is a variant.
    cfg.vehicle.l_sign = sc.controller.trailer_sign == "derived" ? -1.0F : 1.0F;
    if (sc.controller.tuning == "ctl") {
      apply_ctl_tuning(sc, cfg);
    }
    const fw::InitStatus st = app_->init(cfg, clock_);
    if (st != fw::InitStatus::kOk) {
      throw std::runtime_error(std::string("firmware App::init failed: ") + fw::to_string(st) +
                               (st == fw::InitStatus::kNoSolvers
                                    ? " (this build of the firmware binds no NMHE/CeNMPC; nothing to run)"
                                    : ""));
    }
  }

  void tick(std::uint64_t now_us, const plant::SensorFrame& s, plant::PlantCommand& out) override {
    if (mode_ == ClockMode::Virtual) {
      g_virtual_ns = now_us * 1000U;
    }
    fw::SensorInputs in{};
    // GNSS through the drivers: the simulated receivers write NMEA GGA to their serial lines,
    // the firmware's GnssDriver reads them through the UART HAL, and the firmware's
    // to_fw_gnss() builds the fix (t_us = time the sentence was read, as on the vehicle).
    if (s.gps_new) {
      const plant::GpsFix& f = s.gps;
      if (f.valid) {
        const auto gt = frame_.from_enu(f.tractor_x, f.tractor_y, 0.0);
        const auto gi = frame_.from_enu(f.trailer_x, f.trailer_y, 0.0);
        uart_t_.push(gga(f.time, &gt));
        uart_i_.push(gga(f.time, &gi));
      } else {
        uart_t_.push(gga(f.time, nullptr));
        uart_i_.push(gga(f.time, nullptr));
      }
    }
    drv_t_->poll(now_us);
    drv_i_->poll(now_us);
    const auto st = drv_t_->latest(now_us);
    const auto si = drv_i_->latest(now_us);
    if (st.valid && si.valid) {
      in.gnss = fw::to_fw_gnss(st, si);
    }
    // Angles through the simulated ADC and the firmware's sensor drivers. Stuck detection of
    // the inductive sensors is not armed (motion_expected = false): the App does not publish
    // when it expects the joint to move.
    pot_model_.set_angle_deg(s.steer_tractor / plant::kDeg);
    joint_model_.set_angle_deg(s.steer_trailer / plant::kDeg);
    hitch_model_.set_angle_deg(s.hitch / plant::kDeg);
    const auto a_t = pot_.sample(adc_, kChSteer);
    const auto a_i = joint_.sample(adc_, kChJoint, false);
    const auto a_b = hitch_.sample(adc_, kChHitch, false);
    in.steer = fw::to_fw_steering(a_t, a_i, a_b, now_us);
    in.speed.t_us = now_us;
    in.speed.speed_valid = in.speed.pedal_valid = true;
    in.speed.v_mps = static_cast<float>(s.wheel_speed);
    in.speed.pedal_pos = static_cast<float>(s.pedal);
    in.can.last_rx_us = now_us;
    in.raw.steer_pot_counts = static_cast<std::uint16_t>(a_t.counts);
    in.raw.joint_counts = static_cast<std::uint16_t>(a_i.counts);
    in.raw.hitch_counts = static_cast<std::uint16_t>(a_b.counts);
    // The operator: engages as soon as the firmware reports ready (a rising edge), once.
    const fw::Telemetry& t0 = app_->telemetry();
    const bool want_engage = !engage_sent_ && t0.ready && app_->mode() == fw::Mode::kStandby;
    in.op.engage = want_engage;
    if (want_engage) {
      engage_sent_ = true;
      engage_us_ = now_us;
    }
    fw::ActuatorOutputs o{};
    app_->tick(now_us, in, o);
    out.tractor_valve = o.steer_valve_t.to_double();
    out.trailer_valve = o.steer_valve_i.to_double();
    out.pedal_valve = o.throttle_valve.to_double();
    if (o.safe_stop) {
      ++safe_stop_ticks_;
    }
    // Per-cycle solver timing (the App publishes the last cycle's figures).
    const fw::Telemetry& t = app_->telemetry();
    if (t.est_ctrl.cmd.seq != last_cmd_seq_) {
      last_cmd_seq_ = t.est_ctrl.cmd.seq;
      const auto& mt = t.est_ctrl.mhe_times;
      const auto& nt = t.est_ctrl.nmpc_times;
      const double mp = clock_.to_us(mt.prepare_ticks), mf = clock_.to_us(mt.feedback_ticks);
      const double np = clock_.to_us(nt.prepare_ticks), nf = clock_.to_us(nt.feedback_ticks);
      // Only cycles in which the solver ran (a feedback took time) enter its rows; cycles the
      // supervisor skipped (STANDBY, SAFE_STOP) are counted apart.
      if (mt.feedback_ticks > 0U) {
        mhe_prep_.add(mp);
        mhe_fb_.add(mf);
        mhe_all_.add(mp + mf);
        mhe_iter_.add(static_cast<double>(mt.iterations));
      }
      if (nt.feedback_ticks > 0U) {
        nmpc_prep_.add(np);
        nmpc_fb_.add(nf);
        nmpc_all_.add(np + nf);
        nmpc_iter_.add(static_cast<double>(nt.iterations));
      }
      if (mt.feedback_ticks > 0U || nt.feedback_ticks > 0U) {
        both_.add(mp + mf + np + nf);
      }
      ++cycles_;
      if (t.est_ctrl.fallback) {
        ++fallback_cycles_;
      }
    }
  }

  [[nodiscard]] std::vector<std::uint8_t> flight_log() const override {
    std::vector<std::uint8_t> out(app_->recorder().export_size());
    out.resize(app_->recorder().export_to(out.data(), out.size()));
    return out;
  }

  [[nodiscard]] Telemetry telemetry() const override {
    const fw::Telemetry& t = app_->telemetry();
    Telemetry o{};
    o.engaged = t.mode == fw::Mode::kEngaged || t.mode == fw::Mode::kDegraded;
    o.ref_delta_t = t.applied_ref.delta_t_ref_rad;
    o.ref_delta_i = t.applied_ref.delta_i_ref_rad;
    o.ref_speed = t.applied_ref.speed_ref_mps;
    const fw::EstimateMsg& e = t.est_ctrl.est;
    o.estimate_valid = e.converged;
    o.est_x = e.x[0];
    o.est_y = e.x[1];
    o.est_theta = e.x[2];
    o.est_xi = e.x[3];
    o.est_yi = e.x[4];
    o.est_psi = e.x[5];
    o.est_mu = e.mu;
    o.est_kappa = e.kappa;
    o.est_eta = e.eta;
    o.est_beta = e.beta_rad;
    o.est_v = e.v_mps;
    o.mode = static_cast<std::uint32_t>(t.mode);
    return o;
  }

  [[nodiscard]] ControllerReport report() const override {
    const fw::Telemetry& t = app_->telemetry();
    ControllerReport r{};
    r.name = "firmware";
    r.description = "tt::fw::App (scheduler, supervisor, NMHE + CeNMPC task, fixed-point loops) in closed loop";
    r.timing.push_back(nmpc_prep_.row("CeNMPC", "Preparation"));
    r.timing.push_back(nmpc_fb_.row("CeNMPC", "Feedback"));
    r.timing.push_back(nmpc_all_.row("CeNMPC", "Overall (per-cycle total)"));
    r.timing.push_back(mhe_prep_.row("NMHE", "Preparation"));
    r.timing.push_back(mhe_fb_.row("NMHE", "Estimation"));
    r.timing.push_back(mhe_all_.row("NMHE", "Overall (per-cycle total)"));
    r.timing.push_back(both_.row("NMHE + CeNMPC", "in series, per cycle"));
    const double tick_us = clock_.hz > 0U ? 1e6 / static_cast<double>(clock_.hz) : 0.0;
    for (std::size_t i = 0; i < fw::App::task_count(); ++i) {
      const auto& spec = app_->task_spec(i);
      const auto& st = app_->task_stats(i).exec.stats();
      const std::string group = spec.divider == 1U ? "100 Hz loops" : "5 Hz tasks";
      r.timing.push_back(TimingRow{group, spec.name, st.count, st.min_or_zero() * tick_us,
                                   static_cast<double>(st.mean()) * tick_us, st.max * tick_us,
                                   static_cast<double>(spec.budget_us), app_->task_stats(i).slips});
    }
    const auto& fe = app_->scheduler().frame_exec().stats();
    r.timing.push_back(TimingRow{"frame", "whole 10 ms frame", fe.count, fe.min_or_zero() * tick_us,
                                 static_cast<double>(fe.mean()) * tick_us, fe.max * tick_us, 10000.0,
                                 app_->scheduler().frame_slips()});
    r.counters["clock_hz"] = clock_.hz;
    r.counters["gnss_driver_fixes_tractor"] = drv_t_->stats().fixes;
    r.counters["gnss_driver_fixes_trailer"] = drv_i_->stats().fixes;
    r.counters["angle_sensor_valid_samples"] = pot_.counters().valid;
    r.counters["angle_sensor_faults"] = static_cast<double>(pot_.counters().out_of_range + joint_.counters().out_of_range +
                                                            hitch_.counters().out_of_range + joint_.counters().stuck);
    r.counters["gnss_driver_faults"] = static_cast<double>(drv_t_->stats().faults()) + drv_i_->stats().faults();
    r.counters["est_ctrl_cycles"] = static_cast<double>(cycles_);
    r.counters["frame_utilisation_max_pct"] = fe.max * tick_us / 100.0;
    r.counters["frame_utilisation_mean_pct"] = static_cast<double>(fe.mean()) * tick_us / 100.0;
    r.counters["nmpc_iterations_min"] = nmpc_iter_.n ? nmpc_iter_.min : 0.0;
    r.counters["nmpc_iterations_mean"] = nmpc_iter_.n ? nmpc_iter_.sum / static_cast<double>(nmpc_iter_.n) : 0.0;
    r.counters["nmpc_iterations_max"] = nmpc_iter_.max;
    r.counters["nmhe_iterations_mean"] = mhe_iter_.n ? mhe_iter_.sum / static_cast<double>(mhe_iter_.n) : 0.0;
    r.counters["nmhe_iterations_max"] = mhe_iter_.max;
    r.counters["solver_fallbacks"] = t.solver_fallbacks;
    r.counters["fallback_cycles_seen"] = static_cast<double>(fallback_cycles_);
    r.counters["non_finite_replaced"] = t.non_finite_replaced;
    r.counters["cycle_slips_total"] = t.slips_total;
    r.counters["missed_ticks"] = t.missed_ticks;
    r.counters["sensor_faults_gnss"] = t.sensor_faults.gnss;
    r.counters["sensor_faults_steer"] = t.sensor_faults.steer;
    r.counters["faults_latched_mask"] = t.faults_latched;
    r.counters["safe_stop_ticks"] = static_cast<double>(safe_stop_ticks_);
    r.counters["engaged_at_s"] = engage_sent_ ? static_cast<double>(engage_us_) * 1e-6 : -1.0;
    r.counters["final_mode"] = static_cast<double>(t.mode);
    r.counters["measurement_to_command_delay_max_us"] = t.delay_us.max;
    r.counters["recorder_records"] = static_cast<double>(app_->recorder().export_size());
    r.notes.push_back(std::string("final mode ") + fw::to_string(t.mode) + ", last event " + fw::to_string(t.last_event));
    if (mode_ == ClockMode::Real) {
      r.notes.push_back(
          "Clock: real (the board's cycle clock, host CLOCK_MONOTONIC_RAW). The simulation calls the ticks "
          "back to back, faster than real time, so the scheduler's interval (jitter) counters measure host "
          "calls and are not reported; a target or PIL log gives them. The supervisor's overrun handling reacts "
          "to these real times, so a loaded host can change the run.");
    } else {
      r.notes.push_back(
          "Clock: virtual (simulated time): execution times read 0 and no overrun can occur; the timing rows "
          "are not measurements. Use --clock real for the timing audit.");
    }
    return r;
  }

 private:
  std::unique_ptr<fw::App> app_;
  ClockMode mode_ = ClockMode::Real;
  perf::CycleClock clock_{};
  drivers::gnss::GnssConfig gnss_cfg_{};
  drivers::gnss::LocalFrame frame_{};
  board::sim::SimUart uart_t_{}, uart_i_{};  // the receivers' serial lines (UART HAL)
  board::sim::SimAdc adc_{12U, 5.0, 1U};
  board::sim::SimPotentiometer pot_model_{adc_, kChSteer, board::sim::SimPotParams{2.5, 0.05, 0.0, 0.0}};
  board::sim::SimInductiveSensor joint_model_{adc_, kChJoint, board::sim::SimInductiveParams{2.5, 0.04, 0.5, 4.5}};
  board::sim::SimInductiveSensor hitch_model_{adc_, kChHitch, board::sim::SimInductiveParams{2.5, 0.02, 0.5, 4.5}};
  drivers::sensors::SteeringPotentiometer pot_{};
  drivers::sensors::DrawbarAngleSensor joint_{}, hitch_{};
  std::unique_ptr<drivers::gnss::GnssDriver> drv_t_, drv_i_;
  bool engage_sent_ = false;
  std::uint64_t engage_us_ = 0U;
  std::uint32_t last_cmd_seq_ = 0U;
  std::uint64_t safe_stop_ticks_ = 0U, fallback_cycles_ = 0U, cycles_ = 0U;
  Acc mhe_prep_, mhe_fb_, mhe_all_, nmpc_prep_, nmpc_fb_, nmpc_all_, both_, mhe_iter_, nmpc_iter_;
};

}  // namespace

std::unique_ptr<ControllerUnderTest> make_firmware(std::string& why, ClockMode clock) {
  why.clear();
  return std::make_unique<FirmwareController>(clock);
}

}  // namespace tt::field_run
