#include "drivers/can/tx_mailbox.hpp"

#include <gtest/gtest.h>

#include "sim_can.hpp"

using tt::board::sim::SimCanBus;
using tt::drivers::can::TxMailbox;
using tt::drivers::hal::CanBusState;
using tt::drivers::hal::CanFrame;
using tt::drivers::hal::CanTxResult;

namespace {
CanFrame frame(std::uint8_t v) {
  CanFrame f{};
  f.id = 0x18FF0001U;
  f.dlc = 1U;
  f.data[0] = v;
  return f;
}
}  // namespace

TEST(TxMailbox, FullQueueNeverBlocksAndLatestValueWins) {
  SimCanBus bus;
  bus.set_tx_capacity(1U);
  bus.stall_tx(true);
  TxMailbox mb(3U);
  mb.stage(frame(1));
  EXPECT_EQ(mb.flush(bus), CanTxResult::Ok);  // fills the only slot
  for (std::uint8_t v = 2U; v < 6U; ++v) {
    mb.stage(frame(v));
    EXPECT_EQ(mb.flush(bus), CanTxResult::QueueFull);
    EXPECT_TRUE(mb.pending());
  }
  EXPECT_EQ(mb.counters().queue_full, 4U);
  EXPECT_EQ(mb.counters().overwritten, 3U);  // 2, 3, 4 were replaced before they went out
  EXPECT_TRUE(mb.fault());
  EXPECT_EQ(mb.counters().fault_events, 1U);
  // The wire drains; the next flush sends the newest value and clears the fault.
  bus.stall_tx(false);
  bus.step(0U);
  EXPECT_EQ(mb.flush(bus), CanTxResult::Ok);
  EXPECT_FALSE(mb.fault());
  EXPECT_FALSE(mb.pending());
  bus.step(1U);
  ASSERT_EQ(bus.captured().size(), 2U);
  EXPECT_EQ(bus.captured().at(0).data[0], 1U);
  EXPECT_EQ(bus.captured().at(1).data[0], 5U);
}

TEST(TxMailbox, BusOffCountsAndInvalidIsDropped) {
  SimCanBus bus;
  TxMailbox mb(2U);
  bus.set_bus_state(CanBusState::BusOff, 256U, 0U);
  mb.stage(frame(7));
  EXPECT_EQ(mb.flush(bus), CanTxResult::BusOff);
  EXPECT_FALSE(mb.fault());
  EXPECT_EQ(mb.flush(bus), CanTxResult::BusOff);
  EXPECT_TRUE(mb.fault());
  EXPECT_EQ(mb.counters().bus_off, 2U);
  bus.set_bus_state(CanBusState::ErrorActive, 0U, 0U);
  EXPECT_EQ(mb.flush(bus), CanTxResult::Ok);
  EXPECT_FALSE(mb.fault());
  CanFrame bad = frame(1);
  bad.dlc = 9U;
  mb.stage(bad);
  EXPECT_EQ(mb.flush(bus), CanTxResult::InvalidFrame);
  EXPECT_FALSE(mb.pending());  // not retried
  EXPECT_EQ(mb.counters().invalid, 1U);
  EXPECT_EQ(mb.flush(bus), CanTxResult::Ok);  // nothing pending
  EXPECT_EQ(mb.counters().sent, 1U);
}
