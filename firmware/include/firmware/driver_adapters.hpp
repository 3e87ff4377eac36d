// Thin adapters from the drivers' outputs to the firmware's input messages (messages.hpp), so
// the firmware core stays testable without the drivers:
//   drivers::gnss::GnssSample (one receiver per antenna, local ENU) -> fw::GnssSample
//   drivers::sensors::AngleSample (potentiometer, inductive sensors)  -> fw::SteeringSample
#pragma once

#include <cstdint>

#include "drivers/gnss/fix_assembler.hpp"
#include "drivers/sensors/angle_sensors.hpp"
#include "firmware/messages.hpp"

namespace tt::fw {

/// Both antennas' latest samples as one firmware fix. seq changes whenever either receiver
/// publishes a new epoch; t_us is the older of the two sample times; quality the worse one.
[[nodiscard]] GnssSample to_fw_gnss(const drivers::gnss::GnssSample& tractor,
                                    const drivers::gnss::GnssSample& trailer) noexcept;

/// Steering sensors: front-wheel potentiometer (delta_t), trailer joint sensor (delta_i) and
/// hitch sensor (beta), all sampled at now_us.
[[nodiscard]] SteeringSample to_fw_steering(const drivers::sensors::AngleSample& delta_t,
                                            const drivers::sensors::AngleSample& delta_i,
                                            const drivers::sensors::AngleSample& beta, std::uint64_t now_us) noexcept;

}  // namespace tt::fw
