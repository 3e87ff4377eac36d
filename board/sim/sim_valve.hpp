// Simulated ISOBUS steering valve (ISO 11783-7 steering controller side) and simulated
// proportional actuators, as peers on a SimCanBus.
//
// The valve consumes Guidance System Command frames from the configured guidance address,
// steers while it is ready and the command says "intended to steer", and broadcasts
// Guidance Machine Info every info_period_us. It drops out of steering, requests a reset
// (Request Reset Command Status = On) and reports an exit reason on: command timeout (5),
// operator override (3), lockout (4), loss of readiness (9). The reset request clears
// when a "not intended to steer" command arrives.
#pragma once

#include <cstdint>

#include "drivers/can/actuator_command.hpp"
#include "drivers/can/isobus_guidance.hpp"
#include "sim_can.hpp"

namespace tt::board::sim {

struct SimValveParams {
  std::uint8_t address = 0x13U;           ///< the valve's source address
  std::uint8_t guidance_address = 0x2CU;  ///< whom it accepts commands from
  std::uint32_t info_period_us = 100000U;
  std::uint32_t command_timeout_us = 250000U;
};

struct SimValveCounters {
  std::uint32_t commands = 0U;         ///< accepted Guidance System Commands
  std::uint32_t intended = 0U;         ///< of which "intended to steer"
  std::uint32_t foreign = 0U;          ///< commands from another source (ignored)
  std::uint32_t bad_dlc = 0U;
  std::uint32_t info_sent = 0U;
  std::uint32_t timeouts = 0U;
  std::uint32_t max_gap_us = 0U;       ///< longest interval between accepted commands
};

class SimSteeringValve final : public SimCanPeer {
 public:
  explicit SimSteeringValve(const SimValveParams& p) noexcept : p_(p) {}

  void on_frame(const drivers::hal::CanFrame& f, std::uint64_t now_us) noexcept override;
  void step(SimCanBus& bus, std::uint64_t now_us) noexcept override;

  // Operator / machine events.
  void set_ready(bool ready) noexcept;
  void set_lockout(bool active) noexcept;
  /// Power loss / unplugged: neither consumes commands nor sends Machine Info.
  void set_silent(bool silent) noexcept { silent_ = silent; }
  void operator_override() noexcept { drop(drivers::isobus::ExitReason::OperatorOverride); }
  /// The machine's measured curvature (reported as estimated curvature); default: the command.
  void set_measured_curvature(drivers::isobus::Curvature c) noexcept {
    measured_ = c;
    have_measured_ = true;
  }

  [[nodiscard]] bool steering() const noexcept { return steering_; }
  [[nodiscard]] bool reset_required() const noexcept { return reset_required_; }
  [[nodiscard]] drivers::isobus::Curvature commanded() const noexcept { return commanded_; }
  [[nodiscard]] std::uint8_t exit_reason() const noexcept { return exit_reason_; }
  [[nodiscard]] const SimValveCounters& counters() const noexcept { return c_; }

 private:
  void drop(drivers::isobus::ExitReason why) noexcept;

  SimValveParams p_;
  SimValveCounters c_{};
  drivers::isobus::Curvature commanded_{};
  drivers::isobus::Curvature measured_{};
  std::uint64_t last_cmd_us_ = 0U;
  std::uint64_t last_info_us_ = 0U;
  std::uint8_t exit_reason_ = static_cast<std::uint8_t>(drivers::isobus::ExitReason::AllClear);
  bool have_cmd_ = false;
  bool info_started_ = false;
  bool ready_ = true;
  bool lockout_ = false;
  bool steering_ = false;
  bool reset_required_ = false;
  bool have_measured_ = false;
  bool silent_ = false;
};

struct SimActuatorCounters {
  std::uint32_t frames = 0U;
  std::uint32_t bad_dlc = 0U;
  std::uint32_t counter_gaps = 0U;  ///< alive counter did not advance by exactly one
};

/// Simulated proportional actuator: decodes its command frames (configured identifier).
class SimActuator final : public SimCanPeer {
 public:
  explicit SimActuator(const drivers::can::ActuatorConfig& cfg) noexcept : cfg_(cfg) {}
  void on_frame(const drivers::hal::CanFrame& f, std::uint64_t now_us) noexcept override;
  void step(SimCanBus& /*bus*/, std::uint64_t /*now_us*/) noexcept override {}

  [[nodiscard]] fx::Q16_16 command() const noexcept { return command_; }
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  [[nodiscard]] std::uint64_t last_frame_us() const noexcept { return last_us_; }
  [[nodiscard]] const SimActuatorCounters& counters() const noexcept { return c_; }

 private:
  drivers::can::ActuatorConfig cfg_;
  SimActuatorCounters c_{};
  fx::Q16_16 command_{};
  std::uint64_t last_us_ = 0U;
  std::uint8_t last_counter_ = 0U;
  bool enabled_ = false;
  bool seen_ = false;
};

}  // namespace tt::board::sim
