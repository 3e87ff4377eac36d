#include "drivers/can/actuator_command.hpp"

#include <gtest/gtest.h>

#include "sim_can.hpp"
#include "sim_valve.hpp"

namespace can = tt::drivers::can;
using tt::fx::Q16_16;

namespace {
can::ActuatorConfig drawbar_cfg() {
  can::ActuatorConfig c{};
  c.can_id = 0x0CFF102CU;
  c.min_command = Q16_16::from_int(-30);
  c.max_command = Q16_16::from_int(30);
  c.raw_per_unit = Q16_16::from_int(100);  // 0.01 deg per count
  c.raw_offset = 0;
  c.period_us = 10000U;
  return c;
}
}  // namespace

TEST(ActuatorCommand, ScalingLayoutAndClamp) {
  const can::ActuatorConfig c = drawbar_cfg();
  bool clamped = true;
  auto f = can::encode_actuator_command(c, Q16_16::from_double(12.5), true, 3U, &clamped);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(f.id, 0x0CFF102CU);
  EXPECT_EQ(f.dlc, 8U);
  EXPECT_EQ(f.data[0], 0xE2U);  // 1250 = 0x04E2
  EXPECT_EQ(f.data[1], 0x04U);
  EXPECT_EQ(f.data[2], 0xFFU);  // enable bit set, reserved bits 1
  EXPECT_EQ(f.data[3], 0xF3U);
  f = can::encode_actuator_command(c, Q16_16::from_int(-1), false, 17U, &clamped);
  EXPECT_EQ(f.data[0], 0x9CU);  // -100 = 0xFF9C
  EXPECT_EQ(f.data[1], 0xFFU);
  EXPECT_EQ(f.data[2], 0xFEU);
  EXPECT_EQ(f.data[3], 0xF1U);  // counter wraps to 4 bits
  f = can::encode_actuator_command(c, Q16_16::from_int(45), true, 0U, &clamped);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(f.data[0], 0xB8U);  // 3000 = 0x0BB8
  EXPECT_EQ(f.data[1], 0x0BU);
  // Offset shifts the raw value; the inverse recovers the command.
  can::ActuatorConfig pedal{};
  pedal.can_id = 0x0CFF112CU;
  pedal.min_command = Q16_16::zero();
  pedal.max_command = Q16_16::from_int(100);  // percent
  pedal.raw_per_unit = Q16_16::from_int(250);
  pedal.raw_offset = -12500;
  ASSERT_TRUE(can::validate(pedal, nullptr));
  f = can::encode_actuator_command(pedal, Q16_16::from_int(50), true, 0U);
  EXPECT_EQ(f.data[0], 0U);
  EXPECT_EQ(f.data[1], 0U);
  EXPECT_EQ(can::actuator_raw_to_command(pedal, 2500), Q16_16::from_int(60));
}

TEST(ActuatorCommand, ValidateNamesTheBadField) {
  const char* field = nullptr;
  can::ActuatorConfig c = drawbar_cfg();
  EXPECT_TRUE(can::validate(c, &field));
  EXPECT_EQ(field, nullptr);
  c.can_id = 0x20000000U;
  EXPECT_FALSE(can::validate(c, &field));
  EXPECT_STREQ(field, "can_id");
  c = drawbar_cfg();
  c.min_command = c.max_command;
  EXPECT_FALSE(can::validate(c, &field));
  EXPECT_STREQ(field, "min_command");
  c = drawbar_cfg();
  c.raw_per_unit = Q16_16::from_int(2000);  // 30 * 2000 does not fit int16
  EXPECT_FALSE(can::validate(c, &field));
  EXPECT_STREQ(field, "raw_per_unit");
  c = drawbar_cfg();
  c.period_us = 0U;
  EXPECT_FALSE(can::validate(c, &field));
  EXPECT_STREQ(field, "period_us");
}

TEST(ActuatorCommand, ChannelEndToEndWithSimulatedActuator) {
  tt::board::sim::SimCanBus bus;
  const can::ActuatorConfig c = drawbar_cfg();
  tt::board::sim::SimActuator act(c);
  ASSERT_TRUE(bus.attach(act));
  can::ActuatorChannel ch(c);
  std::uint64_t t = 0U;
  for (int i = 0; i < 50; ++i, t += 10000U) {
    ch.set_command(Q16_16::from_double(0.1 * i), true);
    ch.service(bus, t);
    bus.step(t);
    EXPECT_EQ(act.command(), Q16_16::from_double(0.1 * i)) << i;  // 0.01 deg steps: 0.1 deg is exact
  }
  EXPECT_EQ(act.counters().frames, 50U);
  EXPECT_EQ(act.counters().counter_gaps, 0U);
  EXPECT_TRUE(act.enabled());
  EXPECT_EQ(ch.tx().counters().sent, 50U);
  // Out-of-range command: clamped, counted, the actuator sees the limit.
  ch.set_command(Q16_16::from_int(99), true);
  ch.service(bus, t);
  bus.step(t);
  EXPECT_EQ(act.command(), Q16_16::from_int(30));
  EXPECT_EQ(ch.counters().commands_clamped, 1U);
}
