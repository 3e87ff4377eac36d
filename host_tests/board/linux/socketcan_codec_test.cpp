#include <gtest/gtest.h>

#include <cerrno>

#include "drivers/can/isobus_guidance.hpp"
#include "drivers/can/j1939.hpp"
#include "socketcan_linux.hpp"

namespace lc = tt::board::linux_can;
namespace hal = tt::drivers::hal;

TEST(SocketCanCodec, FrameConversionBothWays) {
  hal::CanFrame f{};
  f.id = 0x0CAD132CU;
  f.extended = true;
  f.dlc = 8U;
  for (std::uint8_t i = 0U; i < 8U; ++i) {
    f.data[i] = static_cast<std::uint8_t>(0xA0U + i);
  }
  can_frame k{};
  ASSERT_TRUE(lc::to_kernel(f, k));
  EXPECT_EQ(k.can_id, 0x0CAD132CU | CAN_EFF_FLAG);
  EXPECT_EQ(k.can_dlc, 8U);
  EXPECT_EQ(k.data[7], 0xA7U);
  hal::CanFrame back{};
  ASSERT_TRUE(lc::from_kernel(k, back));
  EXPECT_EQ(back.id, f.id);
  EXPECT_TRUE(back.extended);
  EXPECT_FALSE(back.remote);
  EXPECT_EQ(back.data, f.data);
  // 11-bit and remote frames; bytes beyond the DLC are zeroed.
  hal::CanFrame s{};
  s.extended = false;
  s.remote = true;
  s.id = 0x7FFU;
  s.dlc = 2U;
  s.data = {1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_TRUE(lc::to_kernel(s, k));
  EXPECT_EQ(k.can_id, 0x7FFU | CAN_RTR_FLAG);
  EXPECT_EQ(k.data[2], 0U);
  ASSERT_TRUE(lc::from_kernel(k, back));
  EXPECT_FALSE(back.extended);
  EXPECT_TRUE(back.remote);
  EXPECT_EQ(back.id, 0x7FFU);
}

TEST(SocketCanCodec, RejectsInvalidFrames) {
  can_frame k{};
  k.can_id = 0x123U;
  hal::CanFrame f{};
  f.dlc = 9U;
  EXPECT_FALSE(lc::to_kernel(f, k));
  EXPECT_EQ(k.can_id, 0x123U);  // untouched
  f.dlc = 8U;
  f.extended = false;
  f.id = 0x800U;
  EXPECT_FALSE(lc::to_kernel(f, k));
  f.extended = true;
  f.id = 0x20000000U;
  EXPECT_FALSE(lc::to_kernel(f, k));
  can_frame e{};
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  e.can_dlc = 8U;
  EXPECT_FALSE(lc::from_kernel(e, f));
  can_frame bad{};
  bad.can_dlc = 12U;
  EXPECT_FALSE(lc::from_kernel(bad, f));
}

TEST(SocketCanCodec, J1939FiltersMatchPgnAndSource) {
  const lc::J1939Filter in[] = {
      {tt::drivers::isobus::kPgnGuidanceMachineInfo, 0x13U, false},  // PDU1
      {0xFEF1U, 0U, true},                                           // PDU2, any source
  };
  can_filter f[lc::kMaxFilters]{};
  ASSERT_EQ(lc::build_filters(in, 2U, f, lc::kMaxFilters), 2U);
  const auto eff = [](std::uint32_t id) { return static_cast<canid_t>(id | CAN_EFF_FLAG); };
  // Guidance Machine Info from the valve: any priority, any destination.
  EXPECT_TRUE(lc::filter_matches(f[0], eff(0x0CAC2C13U)));
  EXPECT_TRUE(lc::filter_matches(f[0], eff(0x18ACFF13U)));
  // ... but not from another source, not another PGN, not 11-bit, not remote.
  EXPECT_FALSE(lc::filter_matches(f[0], eff(0x0CAC2C99U)));
  EXPECT_FALSE(lc::filter_matches(f[0], eff(0x0CAD2C13U)));
  EXPECT_FALSE(lc::filter_matches(f[0], 0x013U));
  EXPECT_FALSE(lc::filter_matches(f[0], eff(0x0CAC2C13U) | CAN_RTR_FLAG));
  // PDU2 filter: the group extension is part of the PGN.
  EXPECT_TRUE(lc::filter_matches(f[1], eff(0x18FEF100U)));
  EXPECT_TRUE(lc::filter_matches(f[1], eff(0x18FEF1AAU)));
  EXPECT_FALSE(lc::filter_matches(f[1], eff(0x18FEF200U)));
  // Capacity is respected.
  EXPECT_EQ(lc::build_filters(in, 2U, f, 1U), 1U);
}

TEST(SocketCanCodec, ErrorMaskSelectsStateChangesNotBusErrors) {
  const can_err_mask_t m = lc::error_mask();
  EXPECT_NE(m & CAN_ERR_BUSOFF, 0U);
  EXPECT_NE(m & CAN_ERR_CRTL, 0U);
  EXPECT_NE(m & CAN_ERR_RESTARTED, 0U);
  EXPECT_NE(m & CAN_ERR_TX_TIMEOUT, 0U);
  EXPECT_EQ(m & CAN_ERR_BUSERROR, 0U);
}

TEST(SocketCanCodec, ErrorFramesDriveTheBusState) {
  hal::CanStatus st{};
  st.state = hal::CanBusState::ErrorActive;
  can_frame w{};
  w.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT;
  w.can_dlc = CAN_ERR_DLC;
  w.data[1] = CAN_ERR_CRTL_TX_WARNING;
  w.data[6] = 100U;
  w.data[7] = 3U;
  lc::ErrorEvent ev{};
  ASSERT_TRUE(lc::decode_error(w, ev));
  EXPECT_TRUE(ev.warning);
  EXPECT_TRUE(ev.has_counters);
  lc::apply_error(ev, st);
  EXPECT_EQ(st.state, hal::CanBusState::ErrorWarning);
  EXPECT_EQ(st.tx_error_count, 100U);
  EXPECT_EQ(st.rx_error_count, 3U);
  can_frame p = w;
  p.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  p.data[6] = 130U;
  ASSERT_TRUE(lc::decode_error(p, ev));
  lc::apply_error(ev, st);
  EXPECT_EQ(st.state, hal::CanBusState::ErrorPassive);
  can_frame off{};
  off.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  off.can_dlc = CAN_ERR_DLC;
  ASSERT_TRUE(lc::decode_error(off, ev));
  EXPECT_TRUE(ev.bus_off);
  lc::apply_error(ev, st);
  lc::apply_error(ev, st);  // repeated: one event
  EXPECT_EQ(st.state, hal::CanBusState::BusOff);
  EXPECT_EQ(st.bus_off_events, 1U);
  can_frame rs{};
  rs.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  rs.can_dlc = CAN_ERR_DLC;
  ASSERT_TRUE(lc::decode_error(rs, ev));
  lc::apply_error(ev, st);
  EXPECT_EQ(st.state, hal::CanBusState::ErrorActive);
  EXPECT_EQ(st.tx_error_count, 0U);
  can_frame ov{};
  ov.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  ov.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  ASSERT_TRUE(lc::decode_error(ov, ev));
  lc::apply_error(ev, st);
  EXPECT_EQ(st.rx_overruns, 1U);
  EXPECT_EQ(st.state, hal::CanBusState::ErrorActive);
  can_frame data{};
  data.can_id = 0x123U;
  EXPECT_FALSE(lc::decode_error(data, ev));
}

TEST(SocketCanCodec, TransmitErrnoClassification) {
  EXPECT_EQ(lc::classify_tx_errno(EAGAIN, hal::CanBusState::ErrorActive), hal::CanTxResult::QueueFull);
  EXPECT_EQ(lc::classify_tx_errno(ENOBUFS, hal::CanBusState::ErrorActive), hal::CanTxResult::QueueFull);
  EXPECT_EQ(lc::classify_tx_errno(ENETDOWN, hal::CanBusState::ErrorActive), hal::CanTxResult::BusOff);
  EXPECT_EQ(lc::classify_tx_errno(EIO, hal::CanBusState::BusOff), hal::CanTxResult::BusOff);
  EXPECT_EQ(lc::classify_tx_errno(EINVAL, hal::CanBusState::ErrorActive), hal::CanTxResult::InvalidFrame);
  EXPECT_EQ(lc::classify_tx_errno(EBADF, hal::CanBusState::ErrorActive), hal::CanTxResult::Error);
}
