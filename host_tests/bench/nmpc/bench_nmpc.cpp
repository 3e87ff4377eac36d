// Google Benchmark of the NMPC phases on the nominal figure-8 closed loop (manual timing of the
// phase only; the plant and the reference generation run outside the timed region).
//   build/host-release/host_tests/bench/nmpc/bench_nmpc --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true      (one command line)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "scenario.hpp"

namespace {

enum class Phase { kPrepare, kFeedback, kStep };

template <typename S, Phase kPhase>
void BM_Nmpc(benchmark::State& state) {
  tt::bench::Scenario<S> sc;
  using Clock = std::chrono::steady_clock;
  int qp_iter_sum = 0;
  std::vector<double> samples;
  samples.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    sc.next_inputs();
    const auto t0 = Clock::now();
    const tt::solver::Status ps = sc.nmpc.prepare();
    const auto t1 = Clock::now();
    const tt::solver::Status fs = sc.nmpc.feedback(sc.x0, sc.p, sc.xref, sc.uref, sc.u);
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(sc.u.data());
    benchmark::ClobberMemory();
    if (ps == tt::solver::Status::kNaN || fs == tt::solver::Status::kNaN) {
      state.SkipWithError("solver returned kNaN");
      break;
    }
    qp_iter_sum += sc.nmpc.stats().qp_iterations;
    std::chrono::duration<double> dt{};
    if (kPhase == Phase::kPrepare) {
      dt = t1 - t0;
    } else if (kPhase == Phase::kFeedback) {
      dt = t2 - t1;
    } else {
      dt = t2 - t0;
    }
    state.SetIterationTime(dt.count());
    samples.push_back(dt.count());
    sc.advance();
  }
  // Per-call median and 99th percentile (robust against preemption on a shared machine; the
  // benchmark's own Time column is the mean over the calls of one repetition).
  if (!samples.empty()) {
    std::sort(samples.begin(), samples.end());
    state.counters["median_us"] = samples[samples.size() / 2] * 1e6;
    state.counters["p99_us"] = samples[samples.size() * 99 / 100] * 1e6;
  }
  state.counters["qp_iter"] =
      benchmark::Counter(static_cast<double>(qp_iter_sum), benchmark::Counter::kAvgIterations);
}

BENCHMARK_TEMPLATE(BM_Nmpc, float, Phase::kStep)->Name("nmpc_step/float")->UseManualTime()->Iterations(8600);
BENCHMARK_TEMPLATE(BM_Nmpc, float, Phase::kPrepare)->Name("nmpc_prepare/float")->UseManualTime()->Iterations(8600);
BENCHMARK_TEMPLATE(BM_Nmpc, float, Phase::kFeedback)->Name("nmpc_feedback/float")->UseManualTime()->Iterations(8600);
BENCHMARK_TEMPLATE(BM_Nmpc, double, Phase::kStep)->Name("nmpc_step/double")->UseManualTime()->Iterations(8600);
BENCHMARK_TEMPLATE(BM_Nmpc, double, Phase::kPrepare)->Name("nmpc_prepare/double")->UseManualTime()->Iterations(8600);
BENCHMARK_TEMPLATE(BM_Nmpc, double, Phase::kFeedback)->Name("nmpc_feedback/double")->UseManualTime()->Iterations(8600);

}  // namespace

BENCHMARK_MAIN();
