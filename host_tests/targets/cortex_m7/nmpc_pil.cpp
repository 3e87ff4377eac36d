// Cortex-M7 processor-in-the-loop image of the NMPC (float32): 60 samples of the RTI controller
// on a nominal plant (eq. (1), 4 RK4 steps per sample) catching a straight reference from a
// 0.5 m lateral offset. Prints the solver's own timing probes (SysTick; at -icount shift=0 one
// tick = 40 instructions) and checks convergence, bounds and status. PASS = exit code 0.
#include <cmath>
#include <cstdint>

#include "board/cycle_clock.hpp"
#include "semihosting.hpp"
#include "solver/nmpc.hpp"

namespace sh = tt::board::semihost;
namespace ts = tt::solver;

namespace {
ts::Nmpc<float> g_nmpc;  // static storage: no heap, no stack pressure
}

extern "C" int tt_image_main() {
  tt::board::cycle_clock_init();
  const tt::perf::CycleClock clk = tt::board::cycle_clock();
  int failures = 0;
  if (g_nmpc.init(ts::NmpcSettings{}, clk) != ts::Status::kOk) {
    sh::write_line("nmpc init FAIL");
    return 1;
  }
  const ts::Model<float> plant;
  ts::State<float> x;
  x << 0.0f, 0.5f, 0.0f, -2.4f, 0.5f, 0.0f;
  ts::Params<float> p;
  p << 1.0f, 1.0f, 1.0f, 1.0f, 0.0f;
  ts::Input<float> u_prev = ts::Input<float>::Zero();
  ts::StateRefs<float> xref;
  constexpr int kSamples = 60;
  int not_ok = 0;
  for (int n = 0; n < kSamples; ++n) {
    for (int k = 0; k <= ts::kN; ++k) {
      const float s = x(ts::kXt) + 0.2f * static_cast<float>(k);
      const float si = x(ts::kXi) + 0.2f * static_cast<float>(k);
      xref.col(k) << s, 0.0f, 0.0f, si, 0.0f, 0.0f;
    }
    ts::Input<float> u;
    const ts::Status ps = g_nmpc.prepare();
    const ts::Status fs = g_nmpc.feedback(x, p, xref, u_prev, u);
    not_ok += (ps != ts::Status::kOk || fs != ts::Status::kOk) ? 1 : 0;
    if (!(std::abs(u(0)) <= static_cast<float>(ts::kPaperUMax[0]) &&
          std::abs(u(1)) <= static_cast<float>(ts::kPaperUMax[1]))) {
      sh::write_line("input bound violated FAIL");
      ++failures;
    }
    ts::State<float> xn;
    ts::integrate<4>(plant, x, u, p, 0.2f, xn);
    x = xn;
    u_prev = u;
  }
  const ts::NmpcTimings& t = g_nmpc.timings();
  const auto line = [](const char* name, const tt::perf::Stats& s) {
    sh::write(name);
    sh::write(" ticks min ");
    sh::write_uint(s.min_or_zero());
    sh::write(" mean ");
    sh::write_uint(s.mean());
    sh::write(" max ");
    sh::write_uint(s.max);
    sh::write(" (x40 = instructions) calls ");
    sh::write_uint(s.count);
    sh::write_line("");
  };
  line("nmpc.lin  ", t.lin.stats());
  line("nmpc.cond ", t.cond.stats());
  line("nmpc.qp   ", t.qp.stats());
  line("nmpc.prep ", t.prep.stats());
  line("nmpc.fb   ", t.fb.stats());
  line("nmpc.total", t.total.stats());
  const float err_mm = std::abs(x(ts::kYt)) * 1000.0f;
  sh::write("final lateral error [um]: ");
  sh::write_uint(static_cast<std::uint64_t>(err_mm * 1000.0f));
  sh::write_line("");
  if (not_ok != 0) {
    sh::write_line("non-ok solver status FAIL");
    ++failures;
  }
  if (!(err_mm < 10.0f)) {
    sh::write_line("did not converge to the reference FAIL");
    ++failures;
  }
  if (t.total.stats().count != static_cast<std::uint32_t>(kSamples) || t.total.stats().max == 0U) {
    sh::write_line("timing probes not filled FAIL");
    ++failures;
  }
  sh::write_line(failures == 0 ? "m7 nmpc pil: PASS" : "m7 nmpc pil: FAILED");
  return failures == 0 ? 0 : 1;
}
