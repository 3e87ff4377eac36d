// Pure SocketCAN logic: no system calls here.
#include <cerrno>
#include <cstring>

#include "drivers/can/j1939.hpp"
#include "socketcan_linux.hpp"

namespace tt::board::linux_can {

bool to_kernel(const hal::CanFrame& in, can_frame& out) noexcept {
  if (in.dlc > CAN_MAX_DLEN) {
    return false;
  }
  if (in.extended ? (in.id > CAN_EFF_MASK) : (in.id > CAN_SFF_MASK)) {
    return false;
  }
  can_frame f{};
  f.can_id = in.id | (in.extended ? CAN_EFF_FLAG : 0U) | (in.remote ? CAN_RTR_FLAG : 0U);
  f.can_dlc = in.dlc;
  for (std::size_t i = 0U; i < CAN_MAX_DLEN; ++i) {
    f.data[i] = i < in.dlc ? in.data[i] : std::uint8_t{0U};
  }
  out = f;
  return true;
}

bool from_kernel(const can_frame& in, hal::CanFrame& out) noexcept {
  if ((in.can_id & CAN_ERR_FLAG) != 0U || in.can_dlc > CAN_MAX_DLEN) {
    return false;
  }
  hal::CanFrame f{};
  f.extended = (in.can_id & CAN_EFF_FLAG) != 0U;
  f.remote = (in.can_id & CAN_RTR_FLAG) != 0U;
  f.id = in.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.dlc = in.can_dlc;
  for (std::size_t i = 0U; i < CAN_MAX_DLEN; ++i) {
    f.data[i] = i < in.can_dlc ? in.data[i] : std::uint8_t{0U};
  }
  out = f;
  return true;
}

std::size_t build_filters(const J1939Filter* in, std::size_t n, can_filter* out, std::size_t cap) noexcept {
  std::size_t k = 0U;
  for (std::size_t i = 0U; i < n && i < kMaxFilters && k < cap; ++i) {
    const J1939Filter& j = in[i];
    const std::uint32_t pgn = j.pgn & 0x3FFFFU;
    std::uint32_t mask = drivers::j1939::is_pdu1(pgn) ? 0x03FF0000U : 0x03FFFF00U;  // EDP, DP, PF (, PS)
    if (!j.any_source) {
      mask |= 0xFFU;
    }
    out[k].can_id = ((pgn << 8U) | j.source) | CAN_EFF_FLAG;
    out[k].can_mask = mask | CAN_EFF_FLAG | CAN_RTR_FLAG;  // extended data frames only
    ++k;
  }
  return k;
}

bool filter_matches(const can_filter& f, canid_t can_id) noexcept {
  return (can_id & f.can_mask) == (f.can_id & f.can_mask);
}

can_err_mask_t error_mask() noexcept {
  return CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_TRX;
}

bool decode_error(const can_frame& f, ErrorEvent& ev) noexcept {
  if ((f.can_id & CAN_ERR_FLAG) == 0U) {
    return false;
  }
  ErrorEvent e{};
  const canid_t cls = f.can_id & CAN_ERR_MASK;
  e.bus_off = (cls & CAN_ERR_BUSOFF) != 0U;
  e.restarted = (cls & CAN_ERR_RESTARTED) != 0U;
  e.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0U;
  e.no_ack = (cls & CAN_ERR_ACK) != 0U;
  if ((cls & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t c = f.data[1];
    e.passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U;
    e.warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U;
    e.rx_overflow = (c & CAN_ERR_CRTL_RX_OVERFLOW) != 0U;
    e.to_active = (c & CAN_ERR_CRTL_ACTIVE) != 0U;
  }
#ifdef CAN_ERR_CNT
  e.has_counters = (cls & CAN_ERR_CNT) != 0U;
#endif
  if (e.has_counters) {
    e.tec = f.data[6];
    e.rec = f.data[7];
  }
  ev = e;
  return true;
}

void apply_error(const ErrorEvent& ev, hal::CanStatus& st) noexcept {
  if (ev.has_counters) {
    st.tx_error_count = ev.tec;
    st.rx_error_count = ev.rec;
  }
  if (ev.rx_overflow && st.rx_overruns < 0xFFFFFFFFU) {
    ++st.rx_overruns;
  }
  if (ev.bus_off) {
    if (st.state != hal::CanBusState::BusOff) {
      ++st.bus_off_events;
    }
    st.state = hal::CanBusState::BusOff;
    return;
  }
  if (ev.restarted || ev.to_active) {
    st.state = hal::CanBusState::ErrorActive;
    if (ev.restarted && !ev.has_counters) {
      st.tx_error_count = 0U;
      st.rx_error_count = 0U;
    }
  }
  if (ev.passive) {
    st.state = hal::CanBusState::ErrorPassive;
  } else if (ev.warning && st.state != hal::CanBusState::ErrorPassive && st.state != hal::CanBusState::BusOff) {
    st.state = hal::CanBusState::ErrorWarning;
  } else {
    // no state information in this frame
  }
}

hal::CanTxResult classify_tx_errno(int err, hal::CanBusState state) noexcept {
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
    return hal::CanTxResult::QueueFull;
  }
  if (state == hal::CanBusState::BusOff || err == ENETDOWN) {
    return hal::CanTxResult::BusOff;  // a bus-off controller takes the interface down
  }
  if (err == EINVAL || err == EMSGSIZE) {
    return hal::CanTxResult::InvalidFrame;
  }
  return hal::CanTxResult::Error;
}

}  // namespace tt::board::linux_can
