// The Linux PLC's 100 Hz I/O cycle around tt::fw::App (used by tt_steering.cpp; host-tested on
// the simulated board): read CAN, GNSS and the ADC sensors, App::tick(), send the commands.
// The I/O mapping of this board is described in tt_steering.cpp and docs/pil.md.
#pragma once

#include <cstdint>

#include "drivers/can/can_node.hpp"
#include "drivers/config/board_config.hpp"
#include "drivers/gnss/gnss_driver.hpp"
#include "drivers/hal/adc.hpp"
#include "drivers/hal/can.hpp"
#include "drivers/hal/uart.hpp"
#include "drivers/sensors/angle_sensors.hpp"
#include "firmware/app.hpp"

namespace tt::board::plc {

inline constexpr std::uint8_t kPotChannel = 0U;      ///< as LinuxBoard::kPotChannel
inline constexpr std::uint8_t kDrawbarChannel = 1U;  ///< as LinuxBoard::kDrawbarChannel
inline constexpr std::uint8_t kHitchChannel = 2U;    ///< as LinuxBoard::kHitchChannel (only if fitted)

class PlcIo {
 public:
  /// `bc` and `gnss_uart` must outlive the object.
  PlcIo(const drivers::config::BoardConfig& bc, drivers::hal::Uart& gnss_uart) noexcept;
  /// Load the sensor calibrations (the hitch sensor's only when `calibration.hitch_fitted`);
  /// false if one is rejected.
  [[nodiscard]] bool configure() noexcept;
  /// One 100 Hz tick.
  void cycle(std::uint64_t now_us, drivers::hal::CanBus& bus, drivers::hal::Adc& adc, fw::App& app) noexcept;
  /// Valves neutral and disengaged, one service round so the frames go out.
  void release(std::uint64_t now_us, drivers::hal::CanBus& bus) noexcept;

  [[nodiscard]] const drivers::can::CanNode& node() const noexcept { return node_; }
  [[nodiscard]] const fw::ActuatorOutputs& outputs() const noexcept { return out_; }
  /// The inputs handed to App::tick() in the last cycle (diagnostics and tests).
  [[nodiscard]] const fw::SensorInputs& inputs() const noexcept { return in_; }
  /// The hitch-angle sensor (NotCalibrated, never sampled, when none is fitted).
  [[nodiscard]] const drivers::sensors::DrawbarAngleSensor& hitch() const noexcept { return hitch_; }

 private:
  const drivers::config::BoardConfig& bc_;
  drivers::gnss::GnssDriver gnss_;
  drivers::can::CanNode node_;
  drivers::sensors::SteeringPotentiometer pot_{};
  drivers::sensors::DrawbarAngleSensor drawbar_{};
  drivers::sensors::DrawbarAngleSensor hitch_{};  ///< beta (tractor-to-drawbar at RJ1)
  fw::SensorInputs in_{};
  fw::ActuatorOutputs out_{};
};

}  // namespace tt::board::plc
