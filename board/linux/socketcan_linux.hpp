// SocketCAN (Linux raw CAN sockets) behind hal::CanBus, plus the pure conversion logic it
// is built from (frame conversion, J1939 receive filters, error-frame decoding), which is
// unit-tested on machines without AF_CAN.
#pragma once

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstddef>
#include <cstdint>

#include "drivers/hal/can.hpp"

namespace tt::board::linux_can {

namespace hal = drivers::hal;

// ---------------------------------------------------------------- pure logic

/// hal frame -> kernel frame. False (and `out` untouched) for an invalid frame.
[[nodiscard]] bool to_kernel(const hal::CanFrame& in, can_frame& out) noexcept;
/// kernel frame -> hal frame. False for error frames and malformed lengths.
[[nodiscard]] bool from_kernel(const can_frame& in, hal::CanFrame& out) noexcept;

/// Receive filter on a J1939 PGN (priority ignored; for PDU1 PGNs the destination byte is
/// ignored too) and optionally one source address.
struct J1939Filter {
  std::uint32_t pgn = 0U;
  std::uint8_t source = 0U;
  bool any_source = false;
};
inline constexpr std::size_t kMaxFilters = 16U;
/// CAN_RAW_FILTER entries for the given J1939 filters; returns how many were written.
std::size_t build_filters(const J1939Filter* in, std::size_t n, can_filter* out, std::size_t cap) noexcept;
/// Kernel filter semantics (for tests): does `can_id` pass `f`?
[[nodiscard]] bool filter_matches(const can_filter& f, canid_t can_id) noexcept;

/// CAN_RAW_ERR_FILTER mask: controller state changes, bus-off, restarts, TX timeouts and
/// missing ACKs; bus-error frames are excluded (they can flood the socket).
[[nodiscard]] can_err_mask_t error_mask() noexcept;

struct ErrorEvent {
  bool bus_off = false;
  bool restarted = false;       ///< controller restarted after bus-off (restart-ms)
  bool to_active = false;       ///< controller reports error-active again
  bool passive = false;         ///< a counter passed 127
  bool warning = false;         ///< a counter passed 96
  bool rx_overflow = false;
  bool tx_timeout = false;
  bool no_ack = false;
  bool has_counters = false;    ///< data[6..7] carry TEC / REC
  std::uint8_t tec = 0U;
  std::uint8_t rec = 0U;
};
/// Decode an error frame (CAN_ERR_FLAG set). False for non-error frames.
[[nodiscard]] bool decode_error(const can_frame& f, ErrorEvent& ev) noexcept;
/// Fold an error event into the bus status (state machine of the controller's view).
void apply_error(const ErrorEvent& ev, hal::CanStatus& st) noexcept;

// ---------------------------------------------------------------- the bus

struct OpenResult {
  bool ok = false;
  int err = 0;                ///< errno of the failing step
  const char* step = "none";  ///< "ifname", "socket", "filter", "err_filter", "timestamp", "ifindex", "bind"
};

class SocketCanBus final : public hal::CanBus {
 public:
  SocketCanBus() = default;
  virtual ~SocketCanBus();  // closes the socket
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  SocketCanBus(SocketCanBus&&) = delete;
  SocketCanBus& operator=(SocketCanBus&&) = delete;

  /// Open a non-blocking raw socket on `ifname` with the given receive filters (none = all
  /// frames), error frames enabled and kernel receive timestamps (SO_TIMESTAMP).
  OpenResult open(const char* ifname, const J1939Filter* filters, std::size_t n_filters) noexcept;
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }

  [[nodiscard]] hal::CanTxResult send(const hal::CanFrame& frame) noexcept override;
  [[nodiscard]] hal::CanRxResult receive(hal::CanFrame& out) noexcept override;
  [[nodiscard]] hal::CanStatus status() const noexcept override { return status_; }
  [[nodiscard]] std::uint32_t error_frames() const noexcept { return error_frames_; }

 private:
  int fd_ = -1;
  hal::CanStatus status_{};
  std::uint32_t error_frames_ = 0U;
};

/// Classify a failed write() errno (pure; tested).
[[nodiscard]] hal::CanTxResult classify_tx_errno(int err, hal::CanBusState state) noexcept;

}  // namespace tt::board::linux_can
