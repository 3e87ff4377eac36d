// Latest-value-wins transmit mailbox for one periodic CAN message.
//
// The control loop stages the newest frame every cycle and flushes once. A full queue never
// blocks: the frame stays pending and is retried on the next flush unless a newer frame
// replaces it first (the latest value wins, stale commands are never queued behind it).
// `fault_after` consecutive failed flushes raise a fault; one successful send clears it.
#pragma once

#include <cstdint>

#include "base/counter.hpp"
#include "drivers/hal/can.hpp"

namespace tt::drivers::can {

struct TxCounters {
  std::uint32_t sent = 0U;          ///< frames accepted by the bus
  std::uint32_t failures = 0U;      ///< flushes refused (queue full, bus-off, error)
  std::uint32_t queue_full = 0U;    ///< of which QueueFull
  std::uint32_t bus_off = 0U;       ///< of which BusOff
  std::uint32_t invalid = 0U;       ///< frames rejected as invalid (dropped, not retried)
  std::uint32_t overwritten = 0U;   ///< pending frames replaced by a newer one before sending
  std::uint32_t fault_events = 0U;  ///< transitions into the fault state
};

class TxMailbox {
 public:
  explicit constexpr TxMailbox(std::uint16_t fault_after = 5U) noexcept
      : fault_after_(fault_after == 0U ? std::uint16_t{1U} : fault_after) {}

  /// Replace whatever is pending with `frame`.
  void stage(const hal::CanFrame& frame) noexcept {
    if (pending_) {
      ++counters_.overwritten;
    }
    frame_ = frame;
    pending_ = true;
  }

  /// Try to send the pending frame once; never blocks. Returns the bus result
  /// (Ok when nothing was pending).
  hal::CanTxResult flush(hal::CanBus& bus) noexcept {
    if (!pending_) {
      return hal::CanTxResult::Ok;
    }
    const hal::CanTxResult r = bus.send(frame_);
    switch (r) {
      case hal::CanTxResult::Ok:
        pending_ = false;
        base::count_sat(counters_.sent);
        consecutive_ = 0U;
        fault_ = false;
        break;
      case hal::CanTxResult::InvalidFrame:
        pending_ = false;  // a malformed frame is never retried
        ++counters_.invalid;
        note_failure();
        break;
      case hal::CanTxResult::QueueFull:
        ++counters_.queue_full;
        note_failure();
        break;
      case hal::CanTxResult::BusOff:
        ++counters_.bus_off;
        note_failure();
        break;
      case hal::CanTxResult::Error:
      default:
        note_failure();
        break;
    }
    return r;
  }

  [[nodiscard]] bool pending() const noexcept { return pending_; }
  [[nodiscard]] bool fault() const noexcept { return fault_; }
  [[nodiscard]] std::uint16_t consecutive_failures() const noexcept { return consecutive_; }
  [[nodiscard]] const TxCounters& counters() const noexcept { return counters_; }

 private:
  void note_failure() noexcept {
    ++counters_.failures;
    if (consecutive_ < 0xFFFFU) {
      ++consecutive_;
    }
    if (!fault_ && consecutive_ >= fault_after_) {
      fault_ = true;
      ++counters_.fault_events;
    }
  }

  hal::CanFrame frame_{};
  TxCounters counters_{};
  std::uint16_t fault_after_;
  std::uint16_t consecutive_ = 0U;
  bool pending_ = false;
  bool fault_ = false;
};

}  // namespace tt::drivers::can
