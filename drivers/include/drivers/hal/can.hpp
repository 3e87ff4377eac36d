// HAL: one CAN controller (classic CAN 2.0B, 8-byte payloads). Implemented by
// board/linux/ (SocketCAN raw socket) and board/sim/ (simulated bus). Every call is
// non-blocking: a full transmit queue returns TxQueueFull at once, an empty receive queue
// returns Empty at once.
#pragma once

#include <array>
#include <cstdint>

namespace tt::drivers::hal {

struct CanFrame {
  std::uint32_t id = 0U;       ///< 29-bit identifier when extended, else 11-bit
  bool extended = true;        ///< 29-bit identifier (J1939 / ISOBUS)
  bool remote = false;         ///< remote transmission request
  std::uint8_t dlc = 0U;       ///< 0..8
  std::array<std::uint8_t, 8> data{};
  std::uint64_t timestamp_us = 0U;  ///< receive time, board monotonic clock (0 on transmit)
};

enum class CanTxResult : std::uint8_t {
  Ok = 0U,           ///< frame queued for transmission
  QueueFull = 1U,    ///< controller / socket queue full: frame NOT sent, try again next cycle
  BusOff = 2U,       ///< controller is bus-off: frame NOT sent
  InvalidFrame = 3U, ///< bad DLC or identifier: frame NOT sent (programming error upstream)
  Error = 4U,        ///< any other failure (interface down, not open)
};

enum class CanRxResult : std::uint8_t {
  Frame = 0U,   ///< `out` holds a received data frame
  Empty = 1U,   ///< nothing pending
  Error = 2U,   ///< read failed (interface down, not open)
};

enum class CanBusState : std::uint8_t {
  ErrorActive = 0U,
  ErrorWarning = 1U,  ///< an error counter passed 96
  ErrorPassive = 2U,  ///< an error counter passed 127
  BusOff = 3U,        ///< TEC passed 255: controller off the bus until recovered
  Stopped = 4U,       ///< not open / interface down
};

struct CanStatus {
  CanBusState state = CanBusState::Stopped;
  std::uint16_t tx_error_count = 0U;   ///< TEC as last reported by the controller
  std::uint16_t rx_error_count = 0U;   ///< REC as last reported by the controller
  std::uint32_t bus_off_events = 0U;   ///< transitions into BusOff since open
  std::uint32_t rx_overruns = 0U;      ///< frames lost in the controller / socket
};

class CanBus {
 public:
  /// Queue one frame; never blocks.
  [[nodiscard]] virtual CanTxResult send(const CanFrame& frame) noexcept = 0;
  /// Take one received data frame if any; never blocks. Error frames are consumed by the
  /// board and reflected in status(), never returned here.
  [[nodiscard]] virtual CanRxResult receive(CanFrame& out) noexcept = 0;
  /// Bus state and error counters (updated by receive()).
  [[nodiscard]] virtual CanStatus status() const noexcept = 0;

 protected:
  CanBus() = default;
  ~CanBus() = default;  // non-virtual and protected: boards own their objects statically
  CanBus(const CanBus&) = default;
  CanBus& operator=(const CanBus&) = default;
};

}  // namespace tt::drivers::hal
