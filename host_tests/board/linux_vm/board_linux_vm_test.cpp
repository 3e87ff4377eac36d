// Runs inside the VM (Debian kernel, vcan0, capture on /dev/ttyS1): the board's real drivers.
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>

#include "drivers/can/can_node.hpp"
#include "drivers/can/isobus_guidance.hpp"
#include "drivers/can/j1939.hpp"
#include "drivers/gnss/gnss_driver.hpp"
#include "socketcan_linux.hpp"
#include "tick_linux.hpp"
#include "uart_linux.hpp"

namespace lc = tt::board::linux_can;
namespace hal = tt::drivers::hal;
namespace iso = tt::drivers::isobus;

namespace {

hal::CanFrame machine_info(std::uint8_t source, bool reset_required) {
  iso::MachineInfo m{};
  m.curvature_valid = true;
  m.lockout = iso::TwoBit::Off;
  m.readiness = iso::TwoBit::On;
  m.reset_request = reset_required ? iso::TwoBit::On : iso::TwoBit::Off;
  return iso::encode_machine_info(m, source, 0xFFU);
}

bool receive_within(lc::SocketCanBus& bus, hal::CanFrame& f, int ms) {
  for (int i = 0; i < ms; ++i) {
    if (bus.receive(f) == hal::CanRxResult::Frame) {
      return true;
    }
    usleep(1000);
  }
  return false;
}

const lc::J1939Filter kGmiFromValve[] = {{iso::kPgnGuidanceMachineInfo, 0x13U, false}};

}  // namespace

TEST(BoardLinuxVm, SocketCanFiltersAndTimestamps) {
  lc::SocketCanBus guidance;
  lc::SocketCanBus valve;
  const lc::OpenResult a = guidance.open("vcan0", kGmiFromValve, 1U);
  ASSERT_TRUE(a.ok) << a.step << ": " << std::strerror(a.err);
  ASSERT_TRUE(valve.open("vcan0", nullptr, 0U).ok);
  EXPECT_EQ(guidance.status().state, hal::CanBusState::ErrorActive);
  // From the expected source: delivered, with a kernel timestamp on the monotonic clock.
  tt::board::linux_time::MonotonicClock clk;
  const std::uint64_t before = clk.now_us();
  ASSERT_EQ(valve.send(machine_info(0x13U, false)), hal::CanTxResult::Ok);
  hal::CanFrame f{};
  ASSERT_TRUE(receive_within(guidance, f, 500));
  EXPECT_EQ(tt::drivers::j1939::unpack(f.id).source, 0x13U);
  EXPECT_EQ(f.dlc, 8U);
  EXPECT_GE(f.timestamp_us + 2000U, before);  // realtime -> monotonic mapping, 2 ms slack
  EXPECT_LE(f.timestamp_us, clk.now_us());
  // From another source, another PGN, an 11-bit frame: dropped by the kernel filter.
  ASSERT_EQ(valve.send(machine_info(0x99U, true)), hal::CanTxResult::Ok);
  hal::CanFrame other{};
  other.id = 0x18FEF113U;
  other.dlc = 8U;
  ASSERT_EQ(valve.send(other), hal::CanTxResult::Ok);
  hal::CanFrame std11{};
  std11.extended = false;
  std11.id = 0x13U;
  std11.dlc = 1U;
  ASSERT_EQ(valve.send(std11), hal::CanTxResult::Ok);
  EXPECT_FALSE(receive_within(guidance, f, 100));
  // The unfiltered socket sees our own command traffic.
  ASSERT_EQ(guidance.send(iso::encode_system_command(tt::fx::Q16_16::from_int(-20), true, 0x2CU, 0x13U)),
            hal::CanTxResult::Ok);
  ASSERT_TRUE(receive_within(valve, f, 500));
  EXPECT_EQ(f.id, 0x0CAD132CU);
  EXPECT_EQ(f.data[2], iso::kStatusIntended);
  EXPECT_EQ(guidance.error_frames(), 0U);
}

TEST(BoardLinuxVm, ErrorFramesReachTheBusState) {
  // A raw socket writes controller error frames onto vcan0 as a CAN driver would report them:
  // the board's socket (error filter set) consumes them into its status, never as data.
  lc::SocketCanBus guidance;
  ASSERT_TRUE(guidance.open("vcan0", kGmiFromValve, 1U).ok);
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  can_frame ef{};
  ef.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  ef.can_dlc = CAN_ERR_DLC;
  ef.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  ef.data[6] = 130U;  // TEC
  ASSERT_EQ(::write(fd, &ef, sizeof ef), static_cast<ssize_t>(sizeof ef));
  can_frame bo{};
  bo.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  bo.can_dlc = CAN_ERR_DLC;
  ASSERT_EQ(::write(fd, &bo, sizeof bo), static_cast<ssize_t>(sizeof bo));
  ::close(fd);
  hal::CanFrame f{};
  EXPECT_FALSE(receive_within(guidance, f, 200));  // consumed, not returned as data
  EXPECT_EQ(guidance.error_frames(), 2U);
  EXPECT_EQ(guidance.status().state, hal::CanBusState::BusOff);
  EXPECT_EQ(guidance.status().bus_off_events, 1U);
}

TEST(BoardLinuxVm, GuidanceHandshakeOverTheKernel) {
  lc::SocketCanBus bus;
  lc::SocketCanBus valve;
  ASSERT_TRUE(bus.open("vcan0", kGmiFromValve, 1U).ok);
  ASSERT_TRUE(valve.open("vcan0", nullptr, 0U).ok);
  tt::drivers::can::CanNode node{tt::drivers::can::CanNodeConfig{}};
  node.guidance().request_engage(true);
  node.guidance().set_curvature(tt::fx::Q16_16::from_int(50));
  tt::board::linux_time::PeriodicTick tick;
  tick.start(10000U);
  std::uint32_t intended_seen = 0U;
  std::uint32_t commands_seen = 0U;
  for (int cycle = 0; cycle < 60; ++cycle) {
    const hal::TickInfo t = tick.wait_next();
    ASSERT_TRUE(t.ok);
    node.poll(bus, t.woke_us);
    node.service(bus, t.woke_us);
    // The "valve": consume our commands, answer with Machine Info every 100 ms.
    hal::CanFrame f{};
    for (int k = 0; k < 8 && valve.receive(f) == hal::CanRxResult::Frame; ++k) {
      if (tt::drivers::j1939::unpack(f.id).pgn == iso::kPgnGuidanceSystemCommand) {
        ++commands_seen;
        intended_seen += f.data[2] == iso::kStatusIntended ? 1U : 0U;
      }
    }
    if (cycle % 10 == 0) {
      ASSERT_EQ(valve.send(machine_info(0x13U, false)), hal::CanTxResult::Ok);
    }
  }
  EXPECT_TRUE(node.guidance().engaged());
  EXPECT_GT(intended_seen, 0U);
  EXPECT_GE(commands_seen, 10U);  // 600 ms at a 50 ms period
  EXPECT_FALSE(node.fault());
  EXPECT_EQ(node.guidance().counters().unexpected_source, 0U);  // the kernel filtered them
  // The valve requests a reset: the link drops to "not intended".
  ASSERT_EQ(valve.send(machine_info(0x13U, true)), hal::CanTxResult::Ok);
  for (int cycle = 0; cycle < 10; ++cycle) {
    const hal::TickInfo t = tick.wait_next();
    node.poll(bus, t.woke_us);
    node.service(bus, t.woke_us);
  }
  EXPECT_EQ(node.guidance().state(), tt::drivers::can::GuidanceState::ResetPending);
}

TEST(BoardLinuxVm, UartReadsTheCaptureInRawMode) {
  tt::board::linux_uart::LinuxUart uart;
  const auto r = uart.open("/dev/ttyS1", 115200U);
  ASSERT_TRUE(r.ok) << r.step << ": " << std::strerror(r.err);
  std::uint8_t buf[512];
  std::size_t total = 0U;
  std::size_t dollars = 0U;
  for (int i = 0; i < 5000 && total < 4000U; ++i) {  // bounded: about 5 s
    const std::size_t n = uart.read(buf, sizeof buf);
    for (std::size_t k = 0U; k < n; ++k) {
      dollars += buf[k] == '$' ? 1U : 0U;
    }
    total += n;
    if (n == 0U) {
      usleep(1000);
    }
  }
  EXPECT_GE(total, 4000U);
  EXPECT_GT(dollars, 10U);  // NMEA sentences came through unmangled
  EXPECT_EQ(uart.errors().io, 0U);
}

TEST(BoardLinuxVm, GnssDriverDecodesFixesFromTheSerialPort) {
  // The same capture through the firmware's GNSS driver on the termios UART: fixes come out.
  tt::board::linux_uart::LinuxUart uart;
  const auto r = uart.open("/dev/ttyS1", 115200U);
  ASSERT_TRUE(r.ok) << r.step << ": " << std::strerror(r.err);
  tt::drivers::gnss::GnssDriver drv(uart, tt::drivers::gnss::GnssConfig{});
  tt::board::linux_time::MonotonicClock clk;
  for (int i = 0; i < 3000 && drv.stats().fixes < 10U; ++i) {  // bounded: about 3 s
    drv.poll(clk.now_us());
    usleep(1000);
  }
  EXPECT_GE(drv.stats().fixes, 10U);
  EXPECT_TRUE(drv.latest(clk.now_us()).valid);
  EXPECT_EQ(drv.stats().ring_overflow, 0U);
}
