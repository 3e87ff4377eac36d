// Host twin of m7_fw_app (host_tests/targets/pil):
//   pil_twin run             runs the same 60 s closed loop on the host, trace to stdout
//   pil_twin replay FILE     feeds the fixed-point loop inputs recorded in FILE (the image's
//                            trace, "L" lines) into PidFx / SpeedCascade and checks that every
//                            output is reproduced bit for bit; exit 0 only if all are
// The perf counters are not meaningful here (the clock is a fixed stub): only the trace is.
#include <cstdio>
#include <cstring>

#include "firmware/app.hpp"
#include "pil_loop.hpp"

namespace {

tt::fw::App g_app;

std::uint32_t stub_now() { return 0U; }

void sink(const char* line) { std::printf("%s\n", line); }

int run() {
  const tt::perf::CycleClock clk{&stub_now, 25000000U};
  if (g_app.init(tt::pil::pil_config(), clk) != tt::fw::InitStatus::kOk) {
    std::fprintf(stderr, "pil_twin: init failed\n");
    return 1;
  }
  tt::pil::RunSummary r{};
  tt::pil::run_closed_loop(g_app, &sink, r);
  std::printf("SUMMARY engaged %d engage_tick %u max_xte_mm %u non_finite %u loop_lines %u cycle_lines %u\n",
              r.engaged ? 1 : 0, r.engage_tick, static_cast<unsigned>(r.max_xte_m * 1000.0F), r.non_finite,
              r.loop_lines, r.cycle_lines);
  return r.engaged && r.non_finite == 0U ? 0 : 1;
}

int replay(const char* path) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    std::fprintf(stderr, "pil_twin: cannot open %s\n", path);
    return 2;
  }
  tt::pil::LoopReplay r{};
  if (!tt::pil::replay_configure(tt::pil::pil_config(), r)) {
    std::fclose(f);
    std::fprintf(stderr, "pil_twin: loop gains rejected\n");
    return 2;
  }
  static char line[4096];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (line[0] == 'L' && line[1] == ' ') {
      tt::pil::replay_loop_line(line + 2, r);
    }
  }
  std::fclose(f);
  std::printf("replay: %u ticks, %u mismatches, %u malformed", r.lines, r.mismatches, r.malformed);
  if (r.mismatches != 0U) {
    std::printf(", first at tick %u", r.first_mismatch_tick);
  }
  std::printf("\n");
  return r.lines == tt::pil::kTicks && r.mismatches == 0U && r.malformed == 0U ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "run") == 0) {
    return run();
  }
  if (argc == 3 && std::strcmp(argv[1], "replay") == 0) {
    return replay(argv[2]);
  }
  std::fprintf(stderr, "usage: pil_twin run | pil_twin replay TRACE\n");
  return 2;
}
