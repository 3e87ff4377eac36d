// The guidance system's end of the ISO 11783-7 curvature interface to one steering valve:
// source-address filtering of Guidance Machine Info, its receive timeout, the engage /
// reset handshake, and the periodic Guidance System Command (latest value wins, never
// blocking, repeated transmit failures raise a fault).
//
// Handshake (guidance system side):
//   WaitValve     valve not ready (no fresh Machine Info, lockout active, readiness != On,
//                 or reset still requested): command "not intended to steer"
//   Ready         valve ready, engage not requested: "not intended to steer"
//   Engaged       engage requested while Ready: "intended to steer" with the curvature
//   ResetPending  the valve asked for a reset (Request Reset Command Status = On), dropped
//                 readiness, engaged a lockout, stopped reporting (timeout) or our transmit
//                 path failed: "not intended to steer" until the valve clears its reset
//                 request AND the engage request has been released; then WaitValve.
// The valve's exit reason code (SPN 5725) is latched at each disengagement.
#pragma once

#include <cstdint>

#include "drivers/can/isobus_guidance.hpp"
#include "drivers/can/tx_mailbox.hpp"
#include "drivers/hal/can.hpp"

namespace tt::drivers::can {

struct GuidanceLinkConfig {
  std::uint8_t own_address = 0x2CU;        ///< our J1939 source address
  std::uint8_t valve_address = 0x13U;      ///< the steering valve's source address
  std::uint32_t command_period_us = 50000U;  ///< <= 100 ms (ISO 11783-7)
  std::uint32_t info_timeout_us = 300000U;   ///< Machine Info older than this = valve lost
  std::uint16_t tx_fault_after = 5U;         ///< consecutive transmit failures -> fault
};

/// Range checks; false with `field` set to the first bad field's name.
[[nodiscard]] bool validate(const GuidanceLinkConfig& c, const char** field) noexcept;

enum class GuidanceState : std::uint8_t { WaitValve = 0U, Ready = 1U, Engaged = 2U, ResetPending = 3U };

enum class DisengageCause : std::uint8_t {
  None = 0U,
  Released = 1U,       ///< engage request withdrawn by the firmware (normal)
  ValveReset = 2U,     ///< valve requested a reset
  ValveNotReady = 3U,  ///< readiness dropped or lockout engaged
  InfoTimeout = 4U,    ///< Machine Info receive timeout
  TxFault = 5U,        ///< our command could not be sent repeatedly
};

struct GuidanceCounters {
  std::uint32_t info_frames = 0U;        ///< accepted Machine Info frames
  std::uint32_t unexpected_source = 0U;  ///< Machine Info from another source address (ignored)
  std::uint32_t bad_dlc = 0U;            ///< Machine Info with DLC != 8 (ignored)
  std::uint32_t not_for_us = 0U;         ///< addressed to another node (ignored, not a fault)
  std::uint32_t timeouts = 0U;           ///< transitions into receive timeout
  std::uint32_t engagements = 0U;
  std::uint32_t valve_disengagements = 0U;  ///< disengagements not requested by us
  std::uint32_t commands_clamped = 0U;      ///< curvature outside the message range
};

class GuidanceLink {
 public:
  explicit GuidanceLink(const GuidanceLinkConfig& cfg) noexcept : cfg_(cfg), tx_(cfg.tx_fault_after) {}

  /// Offer a received frame. Returns true if it was a Guidance Machine Info frame (accepted
  /// or rejected and counted); false if the frame is not ours to look at.
  bool on_frame(const hal::CanFrame& frame, std::uint64_t now_us) noexcept;

  void set_curvature(isobus::Curvature km_inv) noexcept;
  void request_engage(bool engage) noexcept { engage_request_ = engage; }

  /// Run once per control cycle: timeouts, handshake, and the command when due.
  void service(hal::CanBus& bus, std::uint64_t now_us) noexcept;

  [[nodiscard]] GuidanceState state() const noexcept { return state_; }
  [[nodiscard]] bool engaged() const noexcept { return state_ == GuidanceState::Engaged; }
  [[nodiscard]] bool info_fresh() const noexcept { return info_ok_; }
  [[nodiscard]] const isobus::MachineInfo& last_info() const noexcept { return info_; }
  /// Receive time of the last accepted Machine Info (0 before the first one).
  [[nodiscard]] std::uint64_t last_info_us() const noexcept { return last_info_us_; }
  [[nodiscard]] std::uint8_t latched_exit_reason() const noexcept { return latched_exit_reason_; }
  [[nodiscard]] DisengageCause last_cause() const noexcept { return last_cause_; }
  [[nodiscard]] const GuidanceCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const TxMailbox& tx() const noexcept { return tx_; }
  [[nodiscard]] const GuidanceLinkConfig& config() const noexcept { return cfg_; }

 private:
  [[nodiscard]] bool valve_ready() const noexcept;
  void disengage(DisengageCause cause) noexcept;

  GuidanceLinkConfig cfg_;
  TxMailbox tx_;
  isobus::MachineInfo info_{};
  GuidanceCounters counters_{};
  isobus::Curvature curvature_{};
  std::uint64_t last_info_us_ = 0U;
  std::uint64_t last_tx_us_ = 0U;
  GuidanceState state_ = GuidanceState::WaitValve;
  DisengageCause last_cause_ = DisengageCause::None;
  std::uint8_t latched_exit_reason_ = static_cast<std::uint8_t>(isobus::ExitReason::NotAvailable);
  bool info_ok_ = false;
  bool engage_request_ = false;
  bool engage_armed_ = true;  ///< cleared at a valve-side disengagement until the request is released
  bool tx_started_ = false;
};

}  // namespace tt::drivers::can
