// Instruction counts per NMPC phase under callgrind: one figure-8 lap (float and double), each
// prepare() and feedback() bracketed by CALLGRIND_ZERO_STATS / CALLGRIND_DUMP_STATS_AT.
// Run through callgrind_nmpc.sh, which collects the dumps and prints median / max per phase.
// Outside callgrind the client requests are no-ops. Argument "float": float only; "profile":
// float only without dumps (for callgrind_annotate --inclusive=yes).
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstring>

#include "scenario.hpp"

namespace {

bool g_dumps = true;  // "profile" argument: no per-phase dumps (whole-run profile)

template <typename S>
int run(const char* tag, int samples) {
  tt::bench::Scenario<S> sc;
  char name[64];
  int bad = 0;
  for (int n = 0; n < samples; ++n) {
    sc.next_inputs();
    if (g_dumps) {
      CALLGRIND_ZERO_STATS;
    }
    const tt::solver::Status ps = sc.nmpc.prepare();
    if (g_dumps) {
      std::snprintf(name, sizeof name, "%s-prep-%04d", tag, n);
      CALLGRIND_DUMP_STATS_AT(name);
    }
    const tt::solver::Status fs = sc.nmpc.feedback(sc.x0, sc.p, sc.xref, sc.uref, sc.u);
    if (g_dumps) {
      std::snprintf(name, sizeof name, "%s-fb-%04d", tag, n);
      CALLGRIND_DUMP_STATS_AT(name);
    }
    bad += (ps != tt::solver::Status::kOk || fs != tt::solver::Status::kOk) ? 1 : 0;
    sc.advance();
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  const int samples = tt::bench::Scenario<float>::kSamples;
  const bool only_float = argc > 1 && (std::strcmp(argv[1], "float") == 0 || std::strcmp(argv[1], "profile") == 0);
  g_dumps = !(argc > 1 && std::strcmp(argv[1], "profile") == 0);
  int bad = run<float>("float", samples);
  if (!only_float) {
    bad += run<double>("double", samples);
  }
  std::printf("samples %d, non-ok statuses %d\n", samples, bad);
  return bad == 0 ? 0 : 1;
}
