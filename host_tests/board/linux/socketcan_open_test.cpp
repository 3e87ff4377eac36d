// Opening a SocketCAN socket where the kernel has no AF_CAN (this build machine, qemu-user)
// or no such interface must fail cleanly with the step and errno; the bus then refuses I/O
// and the CAN node turns that into counted faults.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

#include "drivers/can/can_node.hpp"
#include "socketcan_linux.hpp"

namespace lc = tt::board::linux_can;
namespace hal = tt::drivers::hal;

TEST(SocketCanOpen, FailsCleanlyAndReportsWhy) {
  lc::SocketCanBus bus;
  const lc::J1939Filter f[] = {{0xAC00U, 0x13U, false}};
  const lc::OpenResult r = bus.open("ttnone0", f, 1U);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.err, 0);
  // Without AF_CAN the socket() call fails; with AF_CAN the interface does not exist.
  const bool socket_step = std::strcmp(r.step, "socket") == 0 && r.err == EAFNOSUPPORT;
  const bool ifindex_step = std::strcmp(r.step, "ifindex") == 0 && r.err == ENODEV;
  EXPECT_TRUE(socket_step || ifindex_step) << r.step << ": " << std::strerror(r.err);
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.status().state, hal::CanBusState::Stopped);
  hal::CanFrame fr{};
  fr.id = 0x18FF0000U;
  EXPECT_EQ(bus.send(fr), hal::CanTxResult::Error);
  EXPECT_EQ(bus.receive(fr), hal::CanRxResult::Error);
}

TEST(SocketCanOpen, RejectsBadInterfaceNamesBeforeAnySyscall) {
  lc::SocketCanBus bus;
  EXPECT_STREQ(bus.open("", nullptr, 0U).step, "ifname");
  EXPECT_STREQ(bus.open("a-very-long-interface-name", nullptr, 0U).step, "ifname");
  EXPECT_STREQ(bus.open(nullptr, nullptr, 0U).step, "ifname");
}

TEST(SocketCanOpen, CanNodeOverAClosedBusCountsFaults) {
  lc::SocketCanBus bus;
  static_cast<void>(bus.open("ttnone0", nullptr, 0U));
  tt::drivers::can::CanNode node{tt::drivers::can::CanNodeConfig{}};
  std::uint64_t t = 0U;
  for (int i = 0; i < 10; ++i, t += 10000U) {
    node.poll(bus, t);
    node.service(bus, t);
  }
  EXPECT_EQ(node.counters().rx_errors, 10U);
  EXPECT_TRUE(node.fault());
  EXPECT_TRUE(node.drawbar().fault());
  EXPECT_FALSE(node.guidance().engaged());
}
