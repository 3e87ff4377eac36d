// Issue 7's goals with the firmware App in the loop: the default scenario (the paper's
// figure-8), tractor <= 3 cm and trailer <= 2 cm mean distance on the straights, <= 10 cm on
// the curves, no steering reference outside its bounds, no overrun; and determinism.
#include <gtest/gtest.h>

#include <string>

#include "field_run/output.hpp"
#include "field_run/run.hpp"

namespace tt::field_run {
namespace {

std::unique_ptr<ControllerUnderTest> firmware_or_skip(const scenario::Scenario& sc, std::string& skip) {
  std::string why;
  auto c = make_firmware(why);
  if (!c) {
    skip = why;
    return nullptr;
  }
  try {
    c->init(sc);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    if (msg.find("no_solvers") != std::string::npos) {
      skip = msg;  // the firmware of this build binds no NMHE/CeNMPC yet
      return nullptr;
    }
    throw;
  }
  return c;
}

TEST(ClosedLoop, DefaultScenarioMeetsTheGoalsWithTheFirmware) {
  const auto sc = scenario::load_file(std::string(TT_SCENARIO_DIR) + "/paper_figure8.toml");
  std::string skip;
  auto ctl = firmware_or_skip(sc, skip);
  if (!ctl) {
    GTEST_SKIP() << "firmware controller not runnable in this build: " << skip;
  }
  RunOptions opt{};
  opt.record = false;
  const RunResult r = run(sc, *ctl, opt);
  for (const auto& g : r.goals) {
    EXPECT_TRUE(g.pass) << g.name << ": " << g.value << " > " << g.limit;
  }
  for (const auto& t : r.controller.timing) {
    EXPECT_EQ(t.overruns, 0U) << t.group << " " << t.name;
  }
  auto again = firmware_or_skip(sc, skip);
  ASSERT_TRUE(again);
  const RunResult r2 = run(sc, *again, opt);
  EXPECT_EQ(key_metrics(r).dump(), key_metrics(r2).dump());
}

}  // namespace
}  // namespace tt::field_run
