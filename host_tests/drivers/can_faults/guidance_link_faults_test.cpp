// The guidance link's and the CAN node's input checks, frame by frame, against a scripted bus:
// every rejected configuration field, frames that are not Machine Info or not for us, a valve in
// lockout, a curvature beyond the message range, receive errors and the bus-state counters.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>

#include "drivers/can/actuator_command.hpp"
#include "drivers/can/can_node.hpp"
#include "drivers/can/guidance_link.hpp"
#include "drivers/can/isobus_guidance.hpp"
#include "drivers/can/j1939.hpp"

namespace can = tt::drivers::can;
namespace iso = tt::drivers::isobus;
namespace hal = tt::drivers::hal;
namespace j1939 = tt::drivers::j1939;
using tt::fx::Q16_16;

namespace {

constexpr std::uint8_t kOwn = 0x2CU;
constexpr std::uint8_t kValve = 0x13U;

/// A bus that hands out a scripted list of receive results and records what was sent.
class ScriptBus final : public hal::CanBus {
 public:
  hal::CanTxResult send(const hal::CanFrame& f) noexcept override {
    last_sent = f;
    ++sent;
    return tx_result;
  }
  hal::CanRxResult receive(hal::CanFrame& out) noexcept override {
    if (next >= count) {
      return hal::CanRxResult::Empty;
    }
    const Entry& e = script[next];
    ++next;
    out = e.frame;
    return e.result;
  }
  hal::CanStatus status() const noexcept override {
    hal::CanStatus s;
    s.state = state;
    return s;
  }
  void push(hal::CanRxResult r, const hal::CanFrame& f = hal::CanFrame{}) {
    script[count] = Entry{r, f};
    ++count;
  }

  struct Entry {
    hal::CanRxResult result = hal::CanRxResult::Empty;
    hal::CanFrame frame{};
  };
  std::array<Entry, 16> script{};
  std::size_t count = 0U;
  std::size_t next = 0U;
  hal::CanBusState state = hal::CanBusState::ErrorActive;
  hal::CanTxResult tx_result = hal::CanTxResult::Ok;
  hal::CanFrame last_sent{};
  int sent = 0;
};

can::GuidanceLinkConfig link_cfg() {
  can::GuidanceLinkConfig c{};
  c.own_address = kOwn;
  c.valve_address = kValve;
  return c;
}

hal::CanFrame machine_info(iso::TwoBit lockout, iso::TwoBit readiness, std::uint8_t source = kValve,
                           std::uint8_t destination = j1939::kGlobalAddress) {
  iso::MachineInfo mi{};
  mi.lockout = lockout;
  mi.readiness = readiness;
  mi.reset_request = iso::TwoBit::Off;
  return iso::encode_machine_info(mi, source, destination);
}

TEST(GuidanceLinkFaults, EveryConfigurationFieldIsRejectedOutsideItsRange) {
  struct Case {
    const char* field;
    void (*apply)(can::GuidanceLinkConfig&);
  };
  const Case cases[] = {
      {"own_address", [](can::GuidanceLinkConfig& c) { c.own_address = j1939::kNullAddress; }},
      {"valve_address", [](can::GuidanceLinkConfig& c) { c.valve_address = j1939::kGlobalAddress; }},
      {"valve_address", [](can::GuidanceLinkConfig& c) { c.valve_address = c.own_address; }},
      {"command_period_us", [](can::GuidanceLinkConfig& c) { c.command_period_us = 0U; }},
      {"command_period_us", [](can::GuidanceLinkConfig& c) { c.command_period_us = 100001U; }},
      {"info_timeout_us", [](can::GuidanceLinkConfig& c) { c.info_timeout_us = c.command_period_us - 1U; }},
      {"info_timeout_us", [](can::GuidanceLinkConfig& c) { c.info_timeout_us = 5000001U; }},
      {"tx_fault_after", [](can::GuidanceLinkConfig& c) { c.tx_fault_after = 0U; }},
      {"tx_fault_after", [](can::GuidanceLinkConfig& c) { c.tx_fault_after = 1001U; }},
  };
  const char* field = "unset";
  ASSERT_TRUE(can::validate(link_cfg(), &field));
  EXPECT_EQ(field, nullptr);
  for (const Case& k : cases) {
    can::GuidanceLinkConfig c = link_cfg();
    k.apply(c);
    field = nullptr;
    EXPECT_FALSE(can::validate(c, &field)) << k.field;
    EXPECT_STREQ(field, k.field);
    EXPECT_FALSE(can::validate(c, nullptr)) << "no field pointer: still rejected";
  }
}

TEST(GuidanceLinkFaults, TheNodeRejectsABadLinkOrPedalConfigurationWithItsField) {
  can::CanNodeConfig c{};
  c.guidance = link_cfg();
  c.drawbar.can_id = 0x0CFF102CU;
  c.pedal.can_id = 0x0CFF112CU;
  const char* field = nullptr;
  ASSERT_TRUE(can::validate(c, &field));
  c.guidance.tx_fault_after = 0U;
  EXPECT_FALSE(can::validate(c, &field));
  EXPECT_STREQ(field, "tx_fault_after");
  c.guidance = link_cfg();
  c.pedal.period_us = 0U;
  EXPECT_FALSE(can::validate(c, &field));
  EXPECT_NE(field, nullptr);
  c.pedal.period_us = 10000U;
  c.pedal.can_id = c.drawbar.can_id;
  EXPECT_FALSE(can::validate(c, nullptr)) << "same identifier, no field pointer";
}

TEST(GuidanceLinkFaults, OnlyExtendedDataFramesOfMachineInfoAddressedToUsAreLookedAt) {
  can::GuidanceLink link(link_cfg());
  hal::CanFrame f = machine_info(iso::TwoBit::Off, iso::TwoBit::On);
  hal::CanFrame std_frame = f;
  std_frame.extended = false;
  EXPECT_FALSE(link.on_frame(std_frame, 0U));
  hal::CanFrame rtr = f;
  rtr.remote = true;
  EXPECT_FALSE(link.on_frame(rtr, 0U));
  j1939::Id other;
  other.pgn = 0xFE48U;  // wheel-based speed: not ours
  other.source = kValve;
  hal::CanFrame speed = f;
  speed.id = j1939::pack(other);
  EXPECT_FALSE(link.on_frame(speed, 0U));
  // Machine Info addressed to another node: taken, counted, not used.
  const hal::CanFrame elsewhere = machine_info(iso::TwoBit::Off, iso::TwoBit::On, kValve, 0x80U);
  EXPECT_TRUE(link.on_frame(elsewhere, 0U));
  EXPECT_EQ(link.counters().not_for_us, 1U);
  EXPECT_FALSE(link.info_fresh());
  // Addressed to us directly: accepted.
  const hal::CanFrame to_us = machine_info(iso::TwoBit::Off, iso::TwoBit::On, kValve, kOwn);
  EXPECT_TRUE(link.on_frame(to_us, 5U));
  EXPECT_TRUE(link.info_fresh());
  EXPECT_EQ(link.last_info_us(), 5U);
  EXPECT_EQ(link.counters().info_frames, 1U);
}

TEST(GuidanceLinkFaults, AValveInLockoutNeverBecomesReady) {
  can::GuidanceLink link(link_cfg());
  ScriptBus bus;
  ASSERT_TRUE(link.on_frame(machine_info(iso::TwoBit::On, iso::TwoBit::On), 0U));
  link.request_engage(true);
  for (std::uint64_t t = 0U; t < 200000U; t += 10000U) {
    ASSERT_TRUE(link.on_frame(machine_info(iso::TwoBit::On, iso::TwoBit::On), t));
    link.service(bus, t);
    EXPECT_EQ(link.state(), can::GuidanceState::WaitValve) << t;
  }
  EXPECT_GT(bus.sent, 0) << "the command is still sent, with intended-to-steer off";
}

TEST(GuidanceLinkFaults, ACurvatureBeyondTheMessageRangeIsCountedOnce) {
  can::GuidanceLink link(link_cfg());
  link.set_curvature(Q16_16::from_int(100));
  EXPECT_EQ(link.counters().commands_clamped, 0U);
  link.set_curvature(Q16_16::from_int(9000));  // > 8031.75 km^-1
  EXPECT_EQ(link.counters().commands_clamped, 1U);
  link.set_curvature(Q16_16::from_int(-9000));
  EXPECT_EQ(link.counters().commands_clamped, 2U);
}

TEST(GuidanceLinkFaults, TheNodeCountsReceiveErrorsStandardFramesAndBusStateTransitions) {
  can::CanNodeConfig c{};
  c.guidance = link_cfg();
  c.drawbar.can_id = 0x0CFF102CU;
  c.pedal.can_id = 0x0CFF112CU;
  can::CanNode node(c);
  ScriptBus bus;
  hal::CanFrame std_frame{};
  std_frame.extended = false;
  bus.push(hal::CanRxResult::Frame, std_frame);
  bus.push(hal::CanRxResult::Error);
  bus.push(hal::CanRxResult::Frame, machine_info(iso::TwoBit::Off, iso::TwoBit::On));  // after the error: next poll
  node.poll(bus, 0U);
  EXPECT_EQ(node.counters().standard_frames, 1U);
  EXPECT_EQ(node.counters().rx_errors, 1U);
  EXPECT_FALSE(node.guidance().info_fresh()) << "a receive error ends the poll";
  node.poll(bus, 10000U);
  EXPECT_TRUE(node.guidance().info_fresh());
  // ErrorActive -> BusOff -> ErrorWarning counts a recovery; BusOff -> Stopped does not.
  bus.state = hal::CanBusState::BusOff;
  node.poll(bus, 20000U);
  EXPECT_TRUE(node.bus_off());
  bus.state = hal::CanBusState::ErrorWarning;
  node.poll(bus, 30000U);
  EXPECT_EQ(node.counters().recoveries, 1U);
  bus.state = hal::CanBusState::BusOff;
  node.poll(bus, 40000U);
  bus.state = hal::CanBusState::Stopped;
  node.poll(bus, 50000U);
  EXPECT_EQ(node.counters().bus_off_events, 2U);
  EXPECT_EQ(node.counters().recoveries, 1U);
  EXPECT_EQ(node.bus_state(), hal::CanBusState::Stopped);
}

TEST(ActuatorChannelFaults, ARefusedFrameIsRetriedEveryCycleWithTheNewestValueAndClampsCountOnce) {
  can::ActuatorConfig c{};
  c.period_us = 50000U;
  c.tx_fault_after = 100U;
  can::ActuatorChannel ch(c);
  ScriptBus bus;
  ch.set_command(Q16_16::from_int(10), true);
  ch.service(bus, 0U);
  EXPECT_EQ(bus.sent, 1);
  ch.service(bus, 10000U);  // not due, nothing pending: silent
  EXPECT_EQ(bus.sent, 1);
  bus.tx_result = hal::CanTxResult::QueueFull;
  ch.set_command(Q16_16::from_int(500), true);  // beyond max_command 100: clamped
  ch.service(bus, 50000U);
  EXPECT_EQ(bus.sent, 2);
  EXPECT_TRUE(ch.tx().pending());
  EXPECT_EQ(ch.counters().commands_clamped, 1U);
  ch.set_command(Q16_16::from_int(-20), true);
  ch.service(bus, 60000U);  // not due but pending: retried with -20
  EXPECT_EQ(bus.sent, 3);
  const hal::CanFrame refused = bus.last_sent;
  bus.tx_result = hal::CanTxResult::Ok;
  ch.service(bus, 70000U);
  EXPECT_EQ(bus.sent, 4);
  EXPECT_FALSE(ch.tx().pending());
  EXPECT_EQ(bus.last_sent.data, refused.data) << "the retry carries the newest value";
  EXPECT_EQ(can::actuator_raw_to_command(c, static_cast<std::int16_t>(
                                              bus.last_sent.data[0] | (bus.last_sent.data[1] << 8U))),
            Q16_16::from_int(-20));
  EXPECT_EQ(ch.counters().commands_clamped, 1U) << "one clamped command, counted once";
  ch.service(bus, 80000U);
  EXPECT_EQ(bus.sent, 4);
}

TEST(ActuatorChannelFaults, RawToCommandWithAZeroScaleIsZeroNotADivisionByZero) {
  can::ActuatorConfig c{};
  c.raw_per_unit = Q16_16::zero();
  EXPECT_EQ(can::actuator_raw_to_command(c, 1234), Q16_16::zero());
}

}  // namespace
