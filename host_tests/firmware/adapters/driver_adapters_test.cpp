// Driver -> firmware message adapters.
#include "firmware/driver_adapters.hpp"

#include <gtest/gtest.h>

namespace {

tt::drivers::gnss::GnssSample fix(std::uint32_t seq, std::uint64_t t, tt::drivers::gnss::FixQuality q, float e, float n) {
  tt::drivers::gnss::GnssSample s{};
  s.valid = true;
  s.fix.position_valid = true;
  s.fix.quality = q;
  s.sample_time_us = t;
  s.sequence = seq;
  s.enu_valid = true;
  s.enu.east_m = e;
  s.enu.north_m = n;
  return s;
}

TEST(DriverAdapters, GnssPairBecomesOneFix) {
  using Q = tt::drivers::gnss::FixQuality;
  const auto a = fix(7U, 1000U, Q::kRtkFixed, 1.5F, -2.0F);
  const auto b = fix(9U, 990U, Q::kRtkFloat, -1.0F, -2.5F);
  const tt::fw::GnssSample g = tt::fw::to_fw_gnss(a, b);
  EXPECT_EQ(g.quality, tt::fw::FixQuality::kRtkFloat);  // the worse of the two
  EXPECT_EQ(g.t_us, 990U);
  EXPECT_TRUE(g.tractor_valid && g.trailer_valid);
  EXPECT_FLOAT_EQ(g.x_t_m, 1.5F);
  EXPECT_FLOAT_EQ(g.y_i_m, -2.5F);
  // A new epoch on either receiver changes seq.
  EXPECT_NE(tt::fw::to_fw_gnss(fix(8U, 1200U, Q::kRtkFixed, 0, 0), b).seq, g.seq);
  EXPECT_NE(tt::fw::to_fw_gnss(a, fix(10U, 1200U, Q::kRtkFixed, 0, 0)).seq, g.seq);
  // No ENU origin yet: position not usable.
  auto c = a;
  c.enu_valid = false;
  EXPECT_FALSE(tt::fw::to_fw_gnss(c, b).tractor_valid);
}

TEST(DriverAdapters, EveryReceiverQualityMapsAndThePairTakesTheWorse) {
  using Q = tt::drivers::gnss::FixQuality;
  using F = tt::fw::FixQuality;
  struct Map {
    Q in;
    F out;
  };
  const Map maps[] = {{Q::kNone, F::kNone}, {Q::kSingle, F::kSingle}, {Q::kDgnss, F::kDgps},
                      {Q::kRtkFloat, F::kRtkFloat}, {Q::kRtkFixed, F::kRtkFixed},
                      {static_cast<Q>(200U), F::kNone}};  // a corrupted value: no fix
  const auto best = fix(1U, 1000U, Q::kRtkFixed, 0.0F, 0.0F);
  for (const Map& m : maps) {
    const auto q = fix(2U, 1000U, m.in, 0.0F, 0.0F);
    EXPECT_EQ(tt::fw::to_fw_gnss(q, best).quality, m.out) << static_cast<int>(m.in);  // tractor worse
    EXPECT_EQ(tt::fw::to_fw_gnss(best, q).quality, m.out) << static_cast<int>(m.in);  // trailer worse
  }
}

TEST(DriverAdapters, FixWithoutPositionOrFromAnInvalidSampleIsNotUsable) {
  using Q = tt::drivers::gnss::FixQuality;
  const auto a = fix(7U, 1000U, Q::kRtkFixed, 1.5F, -2.0F);
  auto no_pos = a;
  no_pos.fix.position_valid = false;
  const tt::fw::GnssSample g = tt::fw::to_fw_gnss(no_pos, no_pos);
  EXPECT_FALSE(g.tractor_valid);
  EXPECT_FALSE(g.trailer_valid);
  auto invalid = a;
  invalid.valid = false;
  const tt::fw::GnssSample h = tt::fw::to_fw_gnss(a, invalid);
  EXPECT_TRUE(h.tractor_valid);
  EXPECT_FALSE(h.trailer_valid);
  EXPECT_EQ(h.quality, tt::fw::FixQuality::kNone);  // the invalid receiver counts as no fix
}

TEST(DriverAdapters, AngleSamplesKeepValidityAndRadians) {
  tt::drivers::sensors::AngleSample t{};
  t.valid = true;
  t.angle_rad = tt::fx::Q16_16::from_double(0.25);
  tt::drivers::sensors::AngleSample i{};  // invalid (fault)
  tt::drivers::sensors::AngleSample b{};
  b.valid = true;
  b.angle_rad = tt::fx::Q16_16::from_double(-0.125);
  const auto s = tt::fw::to_fw_steering(t, i, b, 42U);
  EXPECT_EQ(s.t_us, 42U);
  EXPECT_TRUE(s.delta_t_valid);
  EXPECT_FALSE(s.delta_i_valid);
  EXPECT_FLOAT_EQ(s.delta_t_rad, 0.25F);
  EXPECT_FLOAT_EQ(s.beta_rad, -0.125F);
}

}  // namespace
