// Google Benchmark of the moving horizon estimator on figure-8 data (host-release preset):
//   build/host-release/host_tests/bench/mhe/bench_mhe --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
// Each iteration is one 5 Hz estimate on the next sample; the estimator is brought to the
// running state (first window collected and initialised) before timing starts, and restarted
// outside the timed region when the data wraps around.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_data.hpp"
#include "solver/mhe.hpp"

namespace {

using tt::solver::Status;

enum class Phase { kWhole, kPrepare, kFeedback };

template <typename S, int N>
struct Runner {
  const tt::bench::MheData<S>& data;
  std::unique_ptr<tt::solver::Mhe<S, N>> mhe = std::make_unique<tt::solver::Mhe<S, N>>();
  std::size_t k = 0;
  explicit Runner(const tt::bench::MheData<S>& d) : data(d) { restart(); }
  void restart() {
    mhe->init(tt::solver::MheSettings<S>{});
    k = 0;
    while (!mhe->running()) {
      step();
    }
  }
  Status step() {
    tt::solver::Estimate<S> e;
    const Status ps = mhe->prepare();
    const Status fs = mhe->feedback(data.y[k], data.mask[k], data.u[k], e);
    ++k;
    benchmark::DoNotOptimize(e);
    return ps != Status::kOk ? ps : fs;
  }
};

template <typename S>
const tt::bench::MheData<S>& data() {
  static const tt::bench::MheData<S> d;
  return d;
}

template <typename S, int N, Phase kPhase>
void BM_Mhe(benchmark::State& state) {
  Runner<S, N> r(data<S>());
  int bad = 0;
  for (auto _ : state) {
    if (r.k >= r.data.size()) {
      state.PauseTiming();
      r.restart();
      state.ResumeTiming();
    }
    tt::solver::Estimate<S> e;
    if (kPhase == Phase::kWhole) {
      bad += r.step() == Status::kOk ? 0 : 1;
    } else if (kPhase == Phase::kPrepare) {
      bad += r.mhe->prepare() == Status::kOk ? 0 : 1;
      state.PauseTiming();
      bad += r.mhe->feedback(r.data.y[r.k], r.data.mask[r.k], r.data.u[r.k], e) == Status::kOk ? 0 : 1;
      ++r.k;
      state.ResumeTiming();
    } else {
      state.PauseTiming();
      bad += r.mhe->prepare() == Status::kOk ? 0 : 1;
      state.ResumeTiming();
      bad += r.mhe->feedback(r.data.y[r.k], r.data.mask[r.k], r.data.u[r.k], e) == Status::kOk ? 0 : 1;
      ++r.k;
    }
    benchmark::DoNotOptimize(e);
  }
  state.counters["non_ok"] = bad;
}

BENCHMARK_TEMPLATE(BM_Mhe, float, 15, Phase::kWhole)->Name("mhe_estimate/float/N15");
BENCHMARK_TEMPLATE(BM_Mhe, double, 15, Phase::kWhole)->Name("mhe_estimate/double/N15");
BENCHMARK_TEMPLATE(BM_Mhe, float, 10, Phase::kWhole)->Name("mhe_estimate/float/N10");
BENCHMARK_TEMPLATE(BM_Mhe, float, 20, Phase::kWhole)->Name("mhe_estimate/float/N20");
BENCHMARK_TEMPLATE(BM_Mhe, float, 15, Phase::kPrepare)->Name("mhe_prepare/float/N15");
BENCHMARK_TEMPLATE(BM_Mhe, float, 15, Phase::kFeedback)->Name("mhe_feedback/float/N15");
BENCHMARK_TEMPLATE(BM_Mhe, double, 15, Phase::kPrepare)->Name("mhe_prepare/double/N15");
BENCHMARK_TEMPLATE(BM_Mhe, double, 15, Phase::kFeedback)->Name("mhe_feedback/double/N15");

}  // namespace

BENCHMARK_MAIN();
