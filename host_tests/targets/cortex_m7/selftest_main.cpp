// Cortex-M7 self-test image: checks on the target itself that the fixed-point library is
// bit-exact with the host (same digest) and that the timing probes run on the SysTick clock.
#include <cstdint>

#include "base/perf_counter.hpp"
#include "board/cycle_clock.hpp"
#include "fixed_point_digest.hpp"
#include "semihosting.hpp"
#include "stack_paint.hpp"
#include "solver/status.hpp"

namespace sh = tt::board::semihost;

extern "C" int tt_image_main() {
  tt::board::cycle_clock_init();
  const tt::perf::CycleClock clk = tt::board::cycle_clock();
  int failures = 0;

  tt::perf::ElapsedCounter probe("digest");
  probe.begin(clk);
  const std::uint32_t digest = tt::test::fixed_point_digest();
  const std::uint32_t ticks = probe.end(clk);

  sh::write("fixed-point digest ");
  sh::write_hex(digest);
  sh::write(" golden ");
  sh::write_hex(tt::test::kGoldenDigest);
  if (digest != tt::test::kGoldenDigest) {
    sh::write_line(" FAIL");
    ++failures;
  } else {
    sh::write_line(" ok");
  }
  sh::write("digest of ");
  sh::write_uint(tt::test::kDigestOperations);
  sh::write(" iterations: ");
  sh::write_uint(ticks);
  sh::write(" SysTick ticks (");
  sh::write_uint(static_cast<std::uint64_t>(ticks) * 40U);
  sh::write_line(" instructions at -icount shift=0)");
  if (ticks == 0U) {
    sh::write_line("cycle clock did not advance FAIL");
    ++failures;
  }
  if (tt::solver::to_string(tt::solver::Status::kMaxIter)[0] != 'm') {
    ++failures;
  }
  const std::uint32_t used = tt::board::stack_high_water();
  sh::write("stack high-water: ");
  sh::write_uint(used);
  sh::write(" of ");
  sh::write_uint(tt::board::stack_size());
  sh::write_line(" bytes");
  if (used == 0U || used >= tt::board::stack_size()) {
    sh::write_line("stack painting implausible FAIL");
    ++failures;
  }
  sh::write_line(failures == 0 ? "m7 selftest: PASS" : "m7 selftest: FAILED");
  return failures == 0 ? 0 : 1;
}
