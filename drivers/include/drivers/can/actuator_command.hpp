// Proportional command frame for the trailer drawbar actuator and the pedal actuator.
// Identifier (full 29-bit) and scaling are configuration, not code.
//
//   bytes 0-1  command, signed 16-bit little-endian: raw = round(cmd * raw_per_unit) + raw_offset,
//              cmd clamped to [min_command, max_command] first, raw clamped to int16
//   byte 2     bit 0: enable (1 = actuator may move), bits 1-7 = 1
//   byte 3     bits 0-3: alive counter (0..15, +1 per frame), bits 4-7 = 1
//   bytes 4-7  0xFF
#pragma once

#include <cstdint>

#include "base/fixed_point.hpp"
#include "drivers/can/tx_mailbox.hpp"
#include "drivers/hal/can.hpp"

namespace tt::drivers::can {

struct ActuatorConfig {
  std::uint32_t can_id = 0x0CFF0A2CU;     ///< 29-bit identifier of the command frame
  fx::Q16_16 min_command = fx::Q16_16::from_int(-100);  ///< physical units (deg, %)
  fx::Q16_16 max_command = fx::Q16_16::from_int(100);
  fx::Q16_16 raw_per_unit = fx::Q16_16::from_int(100);  ///< message counts per physical unit
  std::int32_t raw_offset = 0;                          ///< message counts at command 0
  std::uint32_t period_us = 10000U;                     ///< transmit period (0 < p <= 1 s)
  std::uint16_t tx_fault_after = 5U;
};

[[nodiscard]] bool validate(const ActuatorConfig& c, const char** field) noexcept;

/// Encode one command frame. `clamped` (optional) reports saturation of cmd or raw.
[[nodiscard]] hal::CanFrame encode_actuator_command(const ActuatorConfig& c, fx::Q16_16 cmd, bool enable,
                                                    std::uint8_t counter, bool* clamped = nullptr) noexcept;

/// Inverse of the scaling (for the simulated actuator and tests): raw -> physical.
[[nodiscard]] fx::Q16_16 actuator_raw_to_command(const ActuatorConfig& c, std::int16_t raw) noexcept;

struct ActuatorCounters {
  std::uint32_t commands_clamped = 0U;
};

/// One periodically transmitted actuator command (latest value wins).
class ActuatorChannel {
 public:
  explicit ActuatorChannel(const ActuatorConfig& cfg) noexcept : cfg_(cfg), tx_(cfg.tx_fault_after) {}

  void set_command(fx::Q16_16 cmd, bool enable) noexcept {
    cmd_ = cmd;
    enable_ = enable;
  }
  /// Run once per control cycle; sends when due, retries a refused frame with the newest value.
  void service(hal::CanBus& bus, std::uint64_t now_us) noexcept;

  [[nodiscard]] const TxMailbox& tx() const noexcept { return tx_; }
  [[nodiscard]] bool fault() const noexcept { return tx_.fault(); }
  [[nodiscard]] const ActuatorCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const ActuatorConfig& config() const noexcept { return cfg_; }

 private:
  ActuatorConfig cfg_;
  TxMailbox tx_;
  ActuatorCounters counters_{};
  fx::Q16_16 cmd_{};
  std::uint64_t last_tx_us_ = 0U;
  std::uint8_t counter_ = 0U;
  bool enable_ = false;
  bool started_ = false;
};

}  // namespace tt::drivers::can
