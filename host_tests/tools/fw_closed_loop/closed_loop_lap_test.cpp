// The whole firmware (real NMHE + CeNMPC) in closed loop with the nominal kinematic model.
// Whole lap, both generators (label long). No cycle clock (deterministic: no slips); assertions on path-following counts and bounds.
#include "fw_closed_loop/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "recorder_decode/recorder_decode.hpp"

namespace {

using tt::tools::ClosedLoopOptions;
using tt::tools::run_closed_loop;



TEST(FwClosedLoop, TimeConsistentBeatsThePaperLookaheadOnArcs) {
  ClosedLoopOptions o;
  o.use_wall_clock = false;
  o.duration_s = 200.0;  // a whole lap: ends in SAFE_STOP at the end of the path
  const auto t = run_closed_loop(o);
  o.generator = tt::fw::RefGenerator::kPaperLookahead;
  const auto p = run_closed_loop(o);
  EXPECT_EQ(t.final_mode, tt::fw::Mode::kSafeStop);
  EXPECT_EQ(t.final_faults_latched, tt::fw::kFaultEndOfPath);
  EXPECT_EQ(p.final_faults_latched, tt::fw::kFaultEndOfPath);
  EXPECT_LT(t.mean_abs_xte_arc_t, 0.5 * p.mean_abs_xte_arc_t);
  EXPECT_LT(t.mean_abs_xte_arc_i, 0.5 * p.mean_abs_xte_arc_i);
}

}  // namespace
