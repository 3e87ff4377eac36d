// fw_closed_loop: run the firmware in closed loop with the nominal kinematic model and print
// path-following, timing and schedulability figures; write the flight recorder (.ttfr + .csv).
//   fw_closed_loop --generator time|paper --duration 190 --out build/fw_run
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "fw_closed_loop/closed_loop.hpp"
#include "recorder_decode/recorder_decode.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"Firmware closed loop on the nominal kinematic model"};
  tt::tools::ClosedLoopOptions opt;
  std::string gen = "time";
  std::string out_dir;
  cli.add_option("--generator", gen, "reference generator: time (time-consistent) | paper (1.6 m look-ahead)")
      ->check(CLI::IsMember({"time", "paper"}));
  cli.add_option("--duration", opt.duration_s, "simulated seconds");
  cli.add_option("--gnss-latency", opt.gnss_latency_s, "GNSS latency [s]");
  cli.add_option("--gnss-phase", opt.config.gnss_phase_ticks, "AppConfig::gnss_phase_ticks (0..19)");
  cli.add_option("--gnss-noise", opt.gnss_noise_m, "GNSS white noise sigma [m]");
  cli.add_option("--offset", opt.start_offset_m, "initial lateral offset [m]");
  cli.add_option("--seed", opt.seed, "noise seed");
  std::string hitch = "B";
  cli.add_option("--hitch", hitch, "hitch reading: A (M 0.9, d 0.2) | B (M 0, d 1.1)")->check(CLI::IsMember({"A", "B"}));
  std::string plant = "eq1";
  cli.add_option("--plant", plant, "eq1 (controller model, beta = 0) | chain (holonomic hitch chain)")
      ->check(CLI::IsMember({"eq1", "chain"}));
  cli.add_option("--joint-sign", opt.joint_sign, "chain plant: psi = phi - s * delta_i (+1: PAPER-NOTES 5)");
  cli.add_flag("--closed", opt.closed_path, "closed figure 8: run laps until --duration");
  bool no_clock = false;
  cli.add_flag("--no-clock", no_clock, "no cycle clock (no timing, no slips: deterministic)");
  bool derived = false;
  cli.add_flag("--derived-sign", derived, "controller/estimator use the derived l-term sign (PAPER-NOTES 1)");
  cli.add_option("--out", out_dir, "directory for recorder.ttfr / recorder.csv");
  CLI11_PARSE(cli, argc, argv);
  if (hitch == "A") {
    opt.hitch_m_m = 0.9;
    opt.hitch_d_m = 0.2;
  }
  opt.plant = plant == "chain" ? tt::tools::PlantKind::kChain : tt::tools::PlantKind::kEq1;
  opt.use_wall_clock = !no_clock;
  if (derived) {
    opt.config.vehicle.l_sign = -1.0F;
  }
  opt.generator = gen == "paper" ? tt::fw::RefGenerator::kPaperLookahead : tt::fw::RefGenerator::kTimeConsistent;

  const tt::tools::ClosedLoopResult r = tt::tools::run_closed_loop(opt);
  if (r.init != tt::fw::InitStatus::kOk) {
    std::cerr << "init failed: " << tt::fw::to_string(r.init) << "\n";
    return 1;
  }
  std::printf("generator %s, engaged at %.1f s, final mode %s, latched faults 0x%x, stopped at %.1f s\n", gen.c_str(),
              r.engaged_at_s, tt::fw::to_string(r.final_mode), r.final_faults_latched, r.stopped_at_s);
  std::printf("mean |xte| tractor: straight %.4f m, arcs %.4f m; trailer: straight %.4f m, arcs %.4f m (n = %u / %u)\n",
              r.mean_abs_xte_straight_t, r.mean_abs_xte_arc_t, r.mean_abs_xte_straight_i, r.mean_abs_xte_arc_i,
              r.samples_straight, r.samples_arc);
  std::printf("max |xte| tractor %.4f m, trailer %.4f m; max |ref| delta_t %.2f deg, delta_i %.2f deg\n", r.max_abs_xte_t,
              r.max_abs_xte_i, r.max_abs_delta_t_ref / 0.0174532925, r.max_abs_delta_i_ref / 0.0174532925);
  std::printf("fallbacks %u, slips %u, outputs finite %s\n", r.fallbacks, r.slips, r.all_outputs_finite ? "yes" : "NO");
  std::printf("\n| task | div | phase | budget us | runs | max us | mean us | start interval min/max us | slips |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& t : r.tasks) {
    std::printf("| %s | %u | %u | %u | %u | %.1f | %.1f | %.0f / %.0f | %u |\n", t.name.c_str(), t.divider, t.phase,
                t.budget_us, t.runs, t.exec_max_us, t.exec_mean_us, t.interval_min_us, t.interval_max_us, t.slips);
  }
  const auto& d = r.telemetry.delay_us;
  std::printf("\nworst measured frame %.1f us (%.1f %% of 10 ms); worst per-phase sum of task maxima %.1f us (%.1f %%)\n",
              r.worst_frame_us, r.worst_frame_us / 100.0, r.worst_phase_sum_us, r.worst_phase_sum_us / 100.0);
  std::printf("solver phases max: NMHE prepare %.1f us, feedback %.1f us; CeNMPC prepare %.1f us, feedback %.1f us; est_fb task %.1f us\n",
              r.mhe_prep_max_us, r.mhe_fb_max_us, r.nmpc_prep_max_us, r.nmpc_fb_max_us, r.est_fb_total_max_us);
  std::printf("measurement-to-command delay: n %u, min %u us, mean %u us, max %u us\n", d.count, d.min_or_zero(), d.mean(),
              d.max);
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    std::ofstream(out_dir + "/recorder.ttfr", std::ios::binary)
        .write(reinterpret_cast<const char*>(r.recorder_image.data()), static_cast<std::streamsize>(r.recorder_image.size()));
    tt::tools::DecodedLog log;
    std::string err;
    if (tt::tools::decode_recorder(r.recorder_image, log, err)) {
      std::ofstream os(out_dir + "/recorder.csv");
      tt::tools::write_recorder_csv(log, os);
    }
    std::printf("wrote %s/recorder.ttfr and recorder.csv (%zu records)\n", out_dir.c_str(), r.records.size());
  }
  return 0;
}
