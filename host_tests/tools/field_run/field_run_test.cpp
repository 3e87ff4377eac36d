// The closed-loop harness with the tools' baseline controller: determinism, run facts, bounds.
#include <gtest/gtest.h>

#include "field_run/output.hpp"
#include "field_run/run.hpp"

namespace tt::field_run {
namespace {

scenario::Scenario default_scenario() {
  return scenario::load_file(std::string(TT_SCENARIO_DIR) + "/paper_figure8.toml");
}

RunResult run_baseline(const scenario::Scenario& sc, std::uint64_t seed, bool record) {
  auto ctl = make_baseline();
  RunOptions opt{};
  opt.seed = seed;
  opt.record = record;
  return run(sc, *ctl, opt);
}

TEST(FieldRun, SameSeedGivesTheSameReportNumbers) {
  const auto sc = default_scenario();
  const RunResult a = run_baseline(sc, 11, false);
  const RunResult b = run_baseline(sc, 11, false);
  const RunResult c = run_baseline(sc, 12, false);
  EXPECT_EQ(key_metrics(a).dump(), key_metrics(b).dump());
  EXPECT_EQ(to_json(a)["metrics"].dump(), to_json(b)["metrics"].dump());
  EXPECT_NE(key_metrics(a).dump(), key_metrics(c).dump());
}

TEST(FieldRun, DefaultRunHasThePapersSampleCountsAndDropouts) {
  const auto sc = default_scenario();
  const RunResult r = run_baseline(sc, 0, true);
  EXPECT_EQ(r.seed, sc.seed);
  EXPECT_EQ(r.tractor_samples.size(), 872U);   // epochs 0..871 (174.2 s at 5 Hz)
  EXPECT_EQ(r.metrics.gps_epochs, 871U);       // epoch 871 is delivered after the run ends (latency)
  EXPECT_EQ(r.metrics.gps_missing, 11U);       // the paper lost 11 of 871
  EXPECT_EQ(r.rows.size(), 17421U);            // 100 Hz ticks
  EXPECT_EQ(r.plant_steps, 174210U);           // 1 ms plant steps
  EXPECT_GT(r.metrics.distance, 150.0);
  // excluded + kept = all; the acquisition rule removes the first 10 m only
  const auto& m = r.metrics.tractor;
  EXPECT_EQ(m.all.all.n, 872U);
  EXPECT_LT(m.excluded.all.n, m.all.all.n);
  EXPECT_GT(m.excluded.all.n, 800U);
  EXPECT_EQ(m.excluded.straight.n + m.excluded.curved.n, m.excluded.all.n);
  // both arcs and straights are visited
  EXPECT_GT(m.excluded.curved.n, 300U);
  EXPECT_GT(m.excluded.straight.n, 300U);
}

TEST(FieldRun, BaselineKeepsItsReferencesInsideTheBounds) {
  const RunResult r = run_baseline(default_scenario(), 0, false);
  EXPECT_EQ(r.metrics.ref_bound_violations, 0U);
  EXPECT_LE(r.metrics.max_ref_delta_t, 35.0 * plant::kDeg + 1e-9);
  EXPECT_LE(r.metrics.max_ref_delta_i, 25.0 * plant::kDeg + 1e-9);
  // the harness stays on the course: a bounded error is a working loop, not a goal
  EXPECT_LT(r.metrics.tractor.excluded.all.max_abs, 1.0);
}

TEST(FieldRun, GoalsAreCheckedAgainstTheirLimits) {
  RunMetrics m{};
  m.tractor.excluded.straight.mean_abs = 0.029;
  m.trailer.excluded.straight.mean_abs = 0.021;
  m.tractor.excluded.curved.mean_abs = 0.05;
  m.trailer.excluded.curved.mean_abs = 0.05;
  const auto g = check_goals(m);
  ASSERT_EQ(g.size(), 5U);
  EXPECT_TRUE(g[0].pass);
  EXPECT_FALSE(g[1].pass);
  EXPECT_TRUE(g[2].pass);
  EXPECT_TRUE(g[4].pass);
}

TEST(FieldRun, RejectsAPlantStepThatDoesNotDivideTheTick) {
  auto sc = default_scenario();
  sc.plant.dt = 0.003;
  auto ctl = make_baseline();
  EXPECT_THROW((void)run(sc, *ctl, RunOptions{}), std::runtime_error);
}

}  // namespace
}  // namespace tt::field_run
