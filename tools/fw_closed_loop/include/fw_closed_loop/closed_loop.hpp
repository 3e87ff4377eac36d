// Closed loop of the whole firmware (tt::fw::App, real NMHE + CeNMPC, 100 Hz loops,
// supervisor, recorder) on a simulated board with a nominal kinematic model:
//   plant kEq1 (default, "the nominal kinematic model"): eq. (1) itself with mu = kappa =
//     eta = 1 and the hitch angle beta held at 0 (eq. (1) treats beta as an input; the trailer
//     positions integrate independently, PAPER-NOTES 4), Euler at 1 ms;
//   plant kChain: tractor of eq. (1) and the exact holonomic hitch chain (M, d, L_i;
//     PAPER-NOTES 2, 4) with psi = phi - joint_sign * delta_i (phi the drawbar heading);
//     joint_sign = +1 is PAPER-NOTES 5's convention (beta + delta_i = theta - psi);
//   steering actuators: angle rate = rate_max * valve command (tractor 20 deg/s, trailer
//   10 deg/s), 1 deg sensor quantisation; pedal rate = 2 * valve, speed lag v' = (2 pedal - v)/1 s;
//   GNSS: both antennas exact (optional white noise), 5 Hz, with a latency; CAN always alive.
// The operator drives straight (pedal 0.5) in STANDBY until the firmware is ready(), then
// presses engage. Host-only (allocates, uses the wall clock for the timing probes).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/app.hpp"

namespace tt::tools {

enum class PlantKind { kEq1, kChain };

struct ClosedLoopOptions {
  PlantKind plant = PlantKind::kEq1;
  double joint_sign = 1.0;              ///< chain plant: sign of delta_i in psi = phi - s delta_i
  double duration_s = 190.0;            ///< simulated time
  fw::RefGenerator generator = fw::RefGenerator::kTimeConsistent;
  double c_m = 25.0;                    ///< figure-8 half distance between circle centres
  double r_m = 10.0;                    ///< figure-8 radius
  double gnss_latency_s = 0.0;          ///< fix time -> availability
  double gnss_noise_m = 0.0;            ///< white noise sigma on each coordinate
  std::uint32_t seed = 1U;
  double start_s_m = 3.0;               ///< tractor start on the path (trailer 2.4 m behind)
  double start_offset_m = 0.0;          ///< initial lateral offset (left +)
  bool closed_path = false;             ///< laps on the closed figure 8 (no end-of-path stop)
  double hitch_m_m = 0.0;               ///< rear axle -> RJ1 (reading B of PAPER-NOTES 2)
  double hitch_d_m = 1.1;               ///< RJ1 -> RJ2 (drawbar)
  bool use_wall_clock = true;           ///< timing probes on the board clock (else a null clock)
  fw::AppConfig config = fw::default_config();  ///< path is rebuilt from c_m/r_m
};

struct ClosedLoopResult {
  fw::InitStatus init = fw::InitStatus::kOk;
  fw::Mode final_mode = fw::Mode::kInit;
  double engaged_at_s = -1.0;
  double stopped_at_s = -1.0;
  std::uint32_t final_faults_latched = 0U;
  std::vector<fw::Record> records;      ///< flight recorder content at the end
  std::vector<std::uint8_t> recorder_image;
  // Path-following (tractor / trailer antenna, exact per segment) while ENGAGED after the
  // acquisition (first 5 m after engage excluded):
  double mean_abs_xte_straight_t = 0.0, mean_abs_xte_arc_t = 0.0;
  double mean_abs_xte_straight_i = 0.0, mean_abs_xte_arc_i = 0.0;
  double max_abs_xte_t = 0.0, max_abs_xte_i = 0.0;
  std::uint32_t samples_straight = 0U, samples_arc = 0U;
  double max_abs_delta_t_ref = 0.0, max_abs_delta_i_ref = 0.0;
  bool all_outputs_finite = true;
  std::uint32_t fallbacks = 0U;
  std::uint32_t slips = 0U;
  fw::Telemetry telemetry{};
  struct TaskRow {
    std::string name;
    std::uint32_t divider = 0U, phase = 0U, budget_us = 0U, runs = 0U, slips = 0U;
    double exec_max_us = 0.0, exec_mean_us = 0.0, interval_min_us = 0.0, interval_max_us = 0.0;
  };
  std::vector<TaskRow> tasks;
  double worst_frame_us = 0.0;          ///< max measured whole-frame time
  double worst_phase_sum_us = 0.0;      ///< max over phases of the sum of task maxima
  double nmpc_prep_max_us = 0.0, nmpc_fb_max_us = 0.0, mhe_prep_max_us = 0.0, mhe_fb_max_us = 0.0;
  double est_fb_total_max_us = 0.0;
};

ClosedLoopResult run_closed_loop(const ClosedLoopOptions& opt);

}  // namespace tt::tools
