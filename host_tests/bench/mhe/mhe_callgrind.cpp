// Instruction counts per MHE estimate under callgrind: one figure-8 lap (float and double) after
// the first window; prepare() (with the arrival-cost update) and feedback() are each bracketed by
// CALLGRIND_ZERO_STATS / CALLGRIND_DUMP_STATS_AT. Run through callgrind_mhe.sh, which collects
// the dumps and prints median / max per phase. Outside callgrind the requests are no-ops.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <memory>

#include "bench_data.hpp"
#include "solver/mhe.hpp"

namespace {

template <typename S>
int run(const char* tag) {
  const tt::bench::MheData<S> d;
  auto mhe = std::make_unique<tt::solver::Mhe<S>>();
  mhe->init(tt::solver::MheSettings<S>{});
  char name[64];
  int bad = 0;
  int n = 0;
  for (std::size_t k = 0; k < 871; ++k) {
    tt::solver::Estimate<S> e;
    const bool timed = mhe->running();
    if (timed) {
      CALLGRIND_ZERO_STATS;
    }
    const tt::solver::Status ps = mhe->prepare();
    if (timed) {
      std::snprintf(name, sizeof name, "%s-prep-%04d", tag, n);
      CALLGRIND_DUMP_STATS_AT(name);
    }
    const tt::solver::Status fs = mhe->feedback(d.y[k], d.mask[k], d.u[k], e);
    if (timed) {
      std::snprintf(name, sizeof name, "%s-fb-%04d", tag, n);
      CALLGRIND_DUMP_STATS_AT(name);
      ++n;
    }
    bad += (ps != tt::solver::Status::kOk || fs != tt::solver::Status::kOk) ? 1 : 0;
  }
  std::printf("%s: %d estimates timed, non-ok statuses %d\n", tag, n, bad);
  return bad;
}

}  // namespace

int main() {
  int bad = run<float>("float");
  bad += run<double>("double");
  return bad == 0 ? 0 : 1;
}
