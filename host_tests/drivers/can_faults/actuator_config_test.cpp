// validate(ActuatorConfig): each field is rejected at the first value outside its range and
// accepted at its limit, the reported field names the culprit; encode_actuator_command()
// saturates the 16-bit raw value (and reports it) even for a configuration validate() refuses.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "drivers/can/actuator_command.hpp"

namespace tt::drivers::can {
namespace {

struct Case {
  std::function<void(ActuatorConfig&)> apply;
  const char* field;  // nullptr: accepted
};

std::vector<Case> cases() {
  using Q = fx::Q16_16;
  return {
      {[](ActuatorConfig& c) { c.can_id = 0x1FFFFFFFU; }, nullptr},
      {[](ActuatorConfig& c) { c.can_id = 0x20000000U; }, "can_id"},
      {[](ActuatorConfig& c) { c.min_command = c.max_command; }, "min_command"},
      {[](ActuatorConfig& c) { c.min_command = Q::from_int(101); }, "min_command"},
      {[](ActuatorConfig& c) { c.raw_offset = 32768; }, "raw_offset"},
      {[](ActuatorConfig& c) { c.raw_offset = -32769; }, "raw_offset"},
      {[](ActuatorConfig& c) { c.raw_per_unit = Q::from_int(0); }, "raw_per_unit"},
      {[](ActuatorConfig& c) { c.raw_per_unit = Q::from_int(400); }, "raw_per_unit"},   // max: 40000
      {[](ActuatorConfig& c) { c.raw_per_unit = Q::from_int(-400); }, "raw_per_unit"},  // min: 40000
      {[](ActuatorConfig& c) { c.raw_per_unit = Q::from_int(-100); }, nullptr},
      {[](ActuatorConfig& c) { c.raw_offset = 30000; }, "raw_per_unit"},  // 10000 + 30000 overflows
      {[](ActuatorConfig& c) { c.period_us = 0U; }, "period_us"},
      {[](ActuatorConfig& c) { c.period_us = 1000000U; }, nullptr},
      {[](ActuatorConfig& c) { c.period_us = 1000001U; }, "period_us"},
      {[](ActuatorConfig& c) { c.tx_fault_after = 0U; }, "tx_fault_after"},
      {[](ActuatorConfig& c) { c.tx_fault_after = 1000U; }, nullptr},
      {[](ActuatorConfig& c) { c.tx_fault_after = 1001U; }, "tx_fault_after"},
  };
}

TEST(ActuatorConfig, EachFieldIsRejectedOutsideItsRange) {
  ActuatorConfig def;
  const char* f = "unset";
  ASSERT_TRUE(validate(def, &f));
  EXPECT_EQ(f, nullptr);
  int n = 0;
  for (const Case& k : cases()) {
    ActuatorConfig c;
    k.apply(c);
    const char* field = "unset";
    const bool ok = validate(c, &field);
    EXPECT_EQ(validate(c, nullptr), ok) << n;
    if (k.field == nullptr) {
      EXPECT_TRUE(ok) << n;
      EXPECT_EQ(field, nullptr) << n;
    } else {
      EXPECT_FALSE(ok) << n;
      ASSERT_NE(field, nullptr) << n;
      EXPECT_STREQ(field, k.field) << n;
    }
    ++n;
  }
}

std::int16_t raw_of(const hal::CanFrame& f) {
  std::uint16_t u = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8U));
  std::int16_t r = 0;
  std::memcpy(&r, &u, sizeof r);
  return r;
}

TEST(ActuatorConfig, RawValueSaturatesAtInt16EvenForARefusedConfiguration) {
  ActuatorConfig c;
  c.raw_per_unit = fx::Q16_16::from_int(1000);  // +-100 -> +-100000 counts: refused by validate()
  ASSERT_FALSE(validate(c, nullptr));
  bool clamped = false;
  EXPECT_EQ(raw_of(encode_actuator_command(c, fx::Q16_16::from_int(50), true, 0U, &clamped)), 32767);
  EXPECT_TRUE(clamped);
  clamped = false;
  EXPECT_EQ(raw_of(encode_actuator_command(c, fx::Q16_16::from_int(-50), true, 0U, &clamped)), -32768);
  EXPECT_TRUE(clamped);
  clamped = true;
  EXPECT_EQ(raw_of(encode_actuator_command(c, fx::Q16_16::from_int(1), true, 0U, &clamped)), 1000);
  EXPECT_FALSE(clamped);
  // The command itself is clamped to its range first (valid configuration).
  ActuatorConfig v;
  EXPECT_EQ(raw_of(encode_actuator_command(v, fx::Q16_16::from_int(500), false, 3U, &clamped)), 10000);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(raw_of(encode_actuator_command(v, fx::Q16_16::from_int(-500), false, 3U, nullptr)), -10000);
}

}  // namespace
}  // namespace tt::drivers::can
