// Scenario files (TOML) for the closed-loop field run. Format: scenarios/README.md.
// Every error names the file, the table and the key, and the line where toml++ knows it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "course/course.hpp"
#include "plant/plant.hpp"

namespace tt::scenario {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One scheduled fault. The first four act on the plant; the others act at the firmware's
/// boundaries in the firmware adapter (UART bytes, ADC counts, CAN HAL, solver interfaces,
/// sensor inputs) so the firmware's own code handles them (docs/rel.md).
struct Fault {
  enum class Type {
    GpsBurst,
    GpsOutage,
    SteerSensorStuck,
    SteerSensorOffset,
    GpsQuality,        ///< GGA quality downgraded (`quality` = "float" | "single")
    GpsJump,           ///< reported positions shifted by `offset_m` (north)
    GpsFrozen,         ///< the last sentence repeated unchanged (stale stream)
    UartGarbage,       ///< `bytes` random bytes before every sentence
    UartTruncated,     ///< every sentence cut after half its length
    SensorOpen,        ///< ADC channel of `sensor` at the low rail (open circuit)
    SensorShort,       ///< ADC channel of `sensor` at the high rail (short to supply)
    CanTxFull,         ///< the CAN transmit queue stops draining (queue full)
    CanBusOff,         ///< the CAN controller reports bus-off
    CanInfoStop,       ///< the steering valve stops sending Guidance Machine Info
    CanForeignSource,  ///< Machine Info frames from an unexpected source address
    ValveDisengage,    ///< the valve disengages (operator override at the valve)
    MeasNonFinite,     ///< `signal` ("steer", "speed", "gnss") reads `value` ("nan" | "inf")
    SolverNoConverge,  ///< `solver` ("nmpc" | "mhe") reports its iteration cap reached
    TaskOverrun,       ///< the 5 Hz feedback task takes `overrun_ms` longer
  };
  Type type = Type::GpsBurst;
  std::uint32_t epoch = 0U;   ///< gps_burst: first dropped epoch
  std::uint32_t length = 0U;  ///< gps_burst: epochs dropped
  double start = 0.0;         ///< [s]
  double duration = 0.0;      ///< [s]
  bool tractor = true;        ///< steer faults: which actuator's sensor
  double offset = 0.0;        ///< steer_sensor_offset [rad], gps_jump [m]
  std::string what;           ///< gps_quality: quality; sensor_*: sensor; meas_non_finite: signal;
                              ///< solver_no_converge: solver
  bool inf = false;           ///< meas_non_finite: Inf instead of NaN
  std::uint32_t bytes = 0U;   ///< uart_garbage: bytes per sentence
  double overrun = 0.0;       ///< task_overrun [s]
};
/// The scenario file's name of a fault type.
[[nodiscard]] const char* to_string(Fault::Type t);

struct ControllerChoice {
  std::string type = "baseline";   ///< "baseline" (tools' pure pursuit) or "firmware" (the App)
  std::string reference = "time";  ///< "time" (time-consistent, ours) or "paper" (space-based)
  double look_ahead = 1.6;         ///< paper rule: metres ahead of the front-axle projection
  std::string trailer_sign = "printed";  ///< controller model of eq. (1): "printed" or "derived"
  /// Firmware commissioning for the field run (docs/ctl.md): "fw" = the firmware's defaults,
  /// "ctl" = valve deadband compensation, delay compensation, tractor position weights x2, the
  /// trailer joint limited to +-0.1 rad and the steering trim.
  std::string tuning = "fw";
  /// Firmware only: route the trailer-joint and pedal commands and the steering valve's
  /// Guidance System Command / Machine Info through the drivers' CAN node, board/sim's CAN bus
  /// and its valve and actuator nodes (false: the valve commands go straight to the plant).
  bool can_bus = false;
  /// Simulated operator: "once" engages once when ready; "auto" also resets a SAFE_STOP after
  /// `operator_reset_s` and re-engages `operator_reengage_s` after reaching STANDBY when ready.
  std::string operator_model = "once";
  double operator_reset_s = 3.0;
  double operator_reengage_s = 2.0;
};

struct Scenario {
  std::string file;         ///< where it was loaded from ("" for a string)
  std::string name;
  std::string description;
  double duration = 174.2;  ///< run length [s]
  std::uint64_t seed = 1U;
  double acquisition_distance = 10.0;  ///< metric exclusion rule [m travelled]
  double speed = 1.0;       ///< set speed [m/s]
  std::string course_type = "figure8";
  course::Course course{};
  double start_along = 0.0;      ///< start position along the course [m]
  double start_lateral = 0.0;    ///< start offset left of the path [m]
  double start_heading = 0.0;    ///< start heading error [rad]
  std::string hitch_reading = "A";
  ControllerChoice controller{};
  plant::PlantParams plant{};    ///< dropouts are filled by plant_params()
  std::uint32_t random_dropouts = 0U;
  std::uint32_t dropout_first_epoch = 0U;
  std::vector<Fault> faults;

  /// Plant parameters for a seed: copies `plant`, sets the seed, draws the dropout schedule.
  [[nodiscard]] plant::PlantParams plant_params(std::uint64_t run_seed) const;
  /// Number of GPS epochs in the run.
  [[nodiscard]] std::uint32_t epochs() const;
};

/// Load and validate a scenario file. Throws ScenarioError with a message naming the field.
[[nodiscard]] Scenario load_file(const std::string& path);
/// Parse from text (`origin` names it in messages).
[[nodiscard]] Scenario parse(const std::string& text, const std::string& origin);

}  // namespace tt::scenario
