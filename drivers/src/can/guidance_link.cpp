#include "drivers/can/guidance_link.hpp"

#include "base/counter.hpp"
#include "drivers/can/j1939.hpp"

namespace tt::drivers::can {

bool validate(const GuidanceLinkConfig& c, const char** field) noexcept {
  const char* bad = nullptr;
  if (c.own_address >= j1939::kNullAddress) {
    bad = "own_address";
  } else if (c.valve_address >= j1939::kNullAddress || c.valve_address == c.own_address) {
    bad = "valve_address";
  } else if (c.command_period_us == 0U || c.command_period_us > isobus::kMaxCommandPeriodUs) {
    bad = "command_period_us";
  } else if (c.info_timeout_us < c.command_period_us || c.info_timeout_us > 5000000U) {
    bad = "info_timeout_us";
  } else if (c.tx_fault_after == 0U || c.tx_fault_after > 1000U) {
    bad = "tx_fault_after";
  }
  if (field != nullptr) {
    *field = bad;
  }
  return bad == nullptr;
}

bool GuidanceLink::on_frame(const hal::CanFrame& frame, std::uint64_t now_us) noexcept {
  if (!frame.extended || frame.remote) {
    return false;
  }
  const j1939::Id id = j1939::unpack(frame.id);
  if (id.pgn != isobus::kPgnGuidanceMachineInfo) {
    return false;
  }
  if (id.destination != j1939::kGlobalAddress && id.destination != cfg_.own_address) {
    ++counters_.not_for_us;
    return true;
  }
  if (id.source != cfg_.valve_address) {
    ++counters_.unexpected_source;
    return true;
  }
  if (frame.dlc != 8U) {
    ++counters_.bad_dlc;
    return true;
  }
  info_ = isobus::decode_machine_info(frame);
  info_ok_ = true;
  last_info_us_ = now_us;
  base::count_sat(counters_.info_frames);
  return true;
}

void GuidanceLink::set_curvature(isobus::Curvature km_inv) noexcept {
  bool clamped = false;
  static_cast<void>(isobus::encode_curvature(km_inv, &clamped));
  if (clamped) {
    ++counters_.commands_clamped;
  }
  curvature_ = km_inv;  // encode_system_command clamps again; the count is taken here once
}

bool GuidanceLink::valve_ready() const noexcept {
  return info_ok_ && info_.lockout != isobus::TwoBit::On && info_.readiness == isobus::TwoBit::On;
}

void GuidanceLink::disengage(DisengageCause cause) noexcept {
  last_cause_ = cause;
  latched_exit_reason_ = info_.exit_reason;
  if (cause == DisengageCause::Released) {
    state_ = GuidanceState::Ready;
    return;
  }
  ++counters_.valve_disengagements;
  engage_armed_ = false;
  state_ = GuidanceState::ResetPending;
}

void GuidanceLink::service(hal::CanBus& bus, std::uint64_t now_us) noexcept {
  // 1. Receive timeout (also before the first Machine Info ever arrives).
  if (info_ok_ && (now_us - last_info_us_) > cfg_.info_timeout_us) {
    info_ok_ = false;
    ++counters_.timeouts;
  }
  if (!engage_request_) {
    engage_armed_ = true;
  }
  const bool reset_requested = info_.reset_request == isobus::TwoBit::On;

  // 2. Handshake.
  switch (state_) {
    case GuidanceState::WaitValve:
      if (valve_ready() && !reset_requested) {
        state_ = GuidanceState::Ready;
      }
      break;
    case GuidanceState::Ready:
      if (!valve_ready() || reset_requested) {
        state_ = GuidanceState::WaitValve;
      } else if (engage_request_ && engage_armed_) {
        state_ = GuidanceState::Engaged;
        last_cause_ = DisengageCause::None;
        ++counters_.engagements;
      } else {
        // stay Ready
      }
      break;
    case GuidanceState::Engaged:
      if (!info_ok_) {
        disengage(DisengageCause::InfoTimeout);
      } else if (reset_requested) {
        disengage(DisengageCause::ValveReset);
      } else if (!valve_ready()) {
        disengage(DisengageCause::ValveNotReady);
      } else if (tx_.fault()) {
        disengage(DisengageCause::TxFault);
      } else if (!engage_request_) {
        disengage(DisengageCause::Released);
      } else {
        // stay Engaged
      }
      break;
    case GuidanceState::ResetPending:
    default:
      if (info_ok_ && !reset_requested && engage_armed_) {
        state_ = GuidanceState::WaitValve;
      }
      break;
  }

  // 3. Command: due every period; a refused frame is re-staged with the newest value and
  //    retried on every call until it goes out.
  const bool due = !tx_started_ || (now_us - last_tx_us_) >= cfg_.command_period_us;
  if (due || tx_.pending()) {
    if (due) {
      tx_started_ = true;
      last_tx_us_ = now_us;
    }
    tx_.stage(isobus::encode_system_command(curvature_, state_ == GuidanceState::Engaged, cfg_.own_address,
                                            cfg_.valve_address));
    static_cast<void>(tx_.flush(bus));
  }
}

}  // namespace tt::drivers::can
