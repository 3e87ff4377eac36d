// Processor-in-the-loop closed loop shared by the Cortex-M7 image (m7_fw_app) and its host
// twin (pil_twin, host_tests/targets/cortex_m7/twin/): tt::fw::App against a compact float
// plant of eq. (1), the same source compiled for both, so their traces can be compared.
//
// Trace (one line each, every number in hexadecimal):
//   C <tick> <mode> <mhe st> <nmpc st> <ref src> <25 float32 bit patterns>   every 5 Hz cycle
//       estimate x_t y_t theta x_i y_i psi v mu kappa eta beta,
//       references delta_t_ref delta_i_ref speed_ref xte_tractor xte_trailer,
//       plant x_t y_t theta x_i y_i psi delta_t delta_i v
//   L <tick> <mode before> <mode after> <valid flags> <11 raw Q16.16>     every 100 Hz tick
//       inputs delta_t_ref delta_t_meas delta_i_ref delta_i_meas speed_ref v pedal,
//       outputs pedal_sp u_steer_t u_steer_i u_throttle
// The L lines carry everything the fixed-point loops saw and produced: replay_loop_line()
// feeds the inputs into fresh PidFx / SpeedCascade objects and checks the outputs bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/perf_counter.hpp"
#include "firmware/app.hpp"

namespace tt::pil {

/// Simulated time of the PIL run: 6000 ticks of 10 ms = 60 s.
inline constexpr std::uint32_t kTicks = 6000U;
/// Characters of the longest trace line (C line: 6 + 5 fields + 25 floats of 9 characters).
inline constexpr std::size_t kLineCapacity = 320U;

/// Where the trace goes (semihosting on the image, stdout on the host).
using LineSink = void (*)(const char* line);

struct RunSummary {
  bool engaged = false;
  std::uint32_t engage_tick = 0U;
  std::uint32_t non_finite = 0U;
  float max_xte_m = 0.0F;
  std::uint32_t startup_worst_frame_ticks = 0U;  ///< before engage (NMHE window fill, cold NMPC)
  std::uint32_t startup_est_fb_ticks = 0U;
  std::uint32_t loop_lines = 0U;
  std::uint32_t cycle_lines = 0U;
};

/// Runs kTicks ticks of `app` (already init()ed) against the plant; writes the trace through
/// `sink` when it is not null. Timing statistics are reset at engage (start-up apart).
void run_closed_loop(fw::App& app, LineSink sink, RunSummary& out) noexcept;

/// The application configuration of the PIL run (default_config, hitch pseudo-measurement off:
/// the compact eq. (1) plant does not tie the trailer to the hitch, PAPER-NOTES 4).
fw::AppConfig pil_config() noexcept;

/// Fixed-point loop replay.
struct LoopReplay {
  fw::PidFx steer_t{};
  fw::PidFx steer_i{};
  fw::SpeedCascade speed{};
  std::uint32_t lines = 0U;
  std::uint32_t mismatches = 0U;
  std::uint32_t first_mismatch_tick = 0U;
  std::uint32_t malformed = 0U;
};
/// Configures the replay loops exactly as App::init() does for `cfg`; false if rejected.
[[nodiscard]] bool replay_configure(const fw::AppConfig& cfg, LoopReplay& r) noexcept;
/// Replays one L line (without its leading "L "); counts a mismatch when any output differs.
void replay_loop_line(const char* fields, LoopReplay& r) noexcept;

}  // namespace tt::pil
