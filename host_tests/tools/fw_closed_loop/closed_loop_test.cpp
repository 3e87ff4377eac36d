// The whole firmware (real NMHE + CeNMPC) in closed loop with the nominal kinematic model.
// No cycle clock (deterministic: no slips); assertions on path-following counts and bounds.
#include "fw_closed_loop/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "recorder_decode/recorder_decode.hpp"

namespace {

using tt::tools::ClosedLoopOptions;
using tt::tools::run_closed_loop;

constexpr double kDeg = 3.14159265358979 / 180.0;

TEST(FwClosedLoop, EngagesAndFollowsTheFirstStraightAndArc) {
  ClosedLoopOptions o;
  o.use_wall_clock = false;
  o.duration_s = 60.0;  // first straight and most of the first arc
  const auto r = run_closed_loop(o);
  ASSERT_EQ(r.init, tt::fw::InitStatus::kOk);
  EXPECT_GT(r.engaged_at_s, 0.0);
  EXPECT_LT(r.engaged_at_s, 10.0);
  EXPECT_EQ(r.final_mode, tt::fw::Mode::kEngaged);
  EXPECT_TRUE(r.all_outputs_finite);
  EXPECT_GT(r.samples_straight, 50U);
  EXPECT_GT(r.samples_arc, 50U);
  EXPECT_LT(r.mean_abs_xte_straight_t, 0.05);
  EXPECT_LT(r.mean_abs_xte_arc_t, 0.08);
  EXPECT_LT(r.max_abs_xte_t, 0.2);
  EXPECT_LE(r.max_abs_delta_t_ref, 35.0 * kDeg + 1e-6);
  EXPECT_LE(r.max_abs_delta_i_ref, 25.0 * kDeg + 1e-6);
  EXPECT_EQ(r.slips, 0U);
  // Fallbacks only while the NMHE fills its first window (before engage).
  EXPECT_LE(r.fallbacks, 16U);
  // The recorder image decodes to the same records.
  tt::tools::DecodedLog log;
  std::string err;
  ASSERT_TRUE(tt::tools::decode_recorder(r.recorder_image, log, err)) << err;
  ASSERT_EQ(log.records.size(), r.records.size());
  EXPECT_EQ(log.records.back().t_us, r.records.back().t_us);
  EXPECT_GE(r.records.size(), 295U);  // 5 Hz for 60 s
}

}  // namespace
