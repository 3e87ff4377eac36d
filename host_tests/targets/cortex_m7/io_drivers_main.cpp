// Cortex-M7 image for the I/O drivers: steering sensors, calibration CRC, configuration
// parser and the ISO 11783-7 guidance link run on the target (linking proves no heap use:
// the image link fails on any allocation symbol).
#include <cstdint>
#include <cstring>

#include "drivers/can/can_node.hpp"
#include "drivers/can/j1939.hpp"
#include "drivers/config/board_config.hpp"
#include "drivers/sensors/angle_sensors.hpp"
#include "semihosting.hpp"

namespace sh = tt::board::semihost;
namespace hal = tt::drivers::hal;
namespace iso = tt::drivers::isobus;

namespace {

/// A one-slot loopback bus with a valve that answers every command with "ready".
class LoopbackBus final : public hal::CanBus {
 public:
  hal::CanTxResult send(const hal::CanFrame& f) noexcept override {
    ++sent;
    if (tt::drivers::j1939::unpack(f.id).pgn == iso::kPgnGuidanceSystemCommand) {
      intended = f.data[2] == iso::kStatusIntended;
      iso::MachineInfo m{};
      m.curvature_valid = true;
      m.lockout = iso::TwoBit::Off;
      m.readiness = iso::TwoBit::On;
      m.reset_request = iso::TwoBit::Off;
      reply = iso::encode_machine_info(m, 0x13U, 0xFFU);
      have_reply = true;
    }
    return hal::CanTxResult::Ok;
  }
  hal::CanRxResult receive(hal::CanFrame& out) noexcept override {
    if (!have_reply) {
      return hal::CanRxResult::Empty;
    }
    out = reply;
    have_reply = false;
    return hal::CanRxResult::Frame;
  }
  hal::CanStatus status() const noexcept override {
    hal::CanStatus s{};
    s.state = hal::CanBusState::ErrorActive;
    return s;
  }
  hal::CanFrame reply{};
  std::uint32_t sent = 0U;
  bool have_reply = false;
  bool intended = false;
};

int check(bool ok, const char* what) {
  sh::write(what);
  sh::write_line(ok ? " ok" : " FAIL");
  return ok ? 0 : 1;
}

const char kConfig[] =
    "calibration.crc32 = 0\n"
    "pot.offset_counts = 2048\npot.gain_deg_per_count = 0.0244140625\n"
    "drawbar.zero_counts = 2048\ndrawbar.gain_deg_per_count = 0.03\n"
    "can.interface = can0\ncan.own_address = 0x2C\ncan.valve_address = 0x13\n"
    "drawbar_actuator.can_id = 0x0CFF102C\npedal_actuator.can_id = 0x0CFF112C\n"
    "gnss.device = /dev/ttyS1\ngnss.baud = 115200\n"
    "origin.lat_deg = 50.8632812\norigin.lon_deg = 4.6836211\npath.file = /p.csv\n";

tt::drivers::config::BoardConfig g_cfg;
LoopbackBus g_bus;

}  // namespace

extern "C" int tt_image_main() {
  int failures = 0;
  namespace s = tt::drivers::sensors;

  s::CalibrationRecord rec{};
  s::seal(rec);
  s::SteeringPotentiometer pot;
  s::DrawbarAngleSensor bar;
  failures += check(s::configure_sensors(rec, pot, bar).ok(), "calibration record");
  s::AngleSample a{};
  for (int i = 0; i < 4; ++i) {
    a = pot.update(hal::AdcReading{2448U, hal::AdcStatus::Ok});
  }
  sh::write("pot 2448 counts -> mdeg ");
  sh::write_int(static_cast<std::int64_t>(a.angle_deg.raw) * 1000 / 65536);
  sh::write_line("");
  // 400 counts * 0.025 deg (gain rounded to Q16.16: 1638/65536) = 655200 raw
  failures += check(a.valid && a.angle_deg.raw == 400 * 1638, "pot valid, bit-exact");
  failures += check(pot.update(hal::AdcReading{5U, hal::AdcStatus::Ok}).fault == s::SensorFault::OpenCircuit,
                    "pot open circuit");
  // Record v2: the hitch-angle sensor, configured only when fitted.
  s::DrawbarAngleSensor hitch;
  failures += check(s::configure_sensors(rec, pot, bar, hitch).ok() && !hitch.calibrated(), "hitch not fitted");
  rec.hitch_fitted = 1U;
  failures += check(s::validate(rec).status == s::CalStatus::BadCrc, "hitch_fitted is under the CRC");
  s::seal(rec);
  failures += check(s::configure_sensors(rec, pot, bar, hitch).ok() && hitch.calibrated(), "hitch fitted");
  s::AngleSample b{};
  for (int i = 0; i < 4; ++i) {
    b = hitch.update(hal::AdcReading{2148U, hal::AdcStatus::Ok}, false);
  }
  // 100 counts * 0.03 deg (gain rounded to Q16.16: 1966/65536) = 196600 raw
  failures += check(b.valid && b.angle_deg.raw == 100 * 1966, "hitch valid, bit-exact");
  // Record v3: the pedal calibration, under the CRC and range-checked.
  rec.pedal_fitted = 1U;
  rec.pedal = s::PedalCalibration{410U, 3686U, 205U, 3890U};
  failures += check(s::validate(rec).status == s::CalStatus::BadCrc, "pedal calibration is under the CRC");
  s::seal(rec);
  failures += check(s::validate(rec).ok(), "pedal fitted, record valid");
  rec.pedal.open_below = 500U;  // open rail inside zero..full
  s::seal(rec);
  const s::CalCheck pc = s::validate(rec);
  failures += check(pc.status == s::CalStatus::BadField && pc.field != nullptr &&
                        std::strcmp(pc.field, "pedal.open_below") == 0,
                    "pedal.open_below rejected");
  rec.pedal.open_below = 205U;
  for (const std::uint16_t old_version : {std::uint16_t{1U}, std::uint16_t{2U}}) {
    rec.version = old_version;
    s::seal(rec);
    failures += check(s::configure_sensors(rec, pot, bar, hitch).status == s::CalStatus::BadVersion && !hitch.calibrated(),
                      old_version == 1U ? "v1 record rejected" : "v2 record rejected");
  }
  rec.version = s::CalibrationRecord::kVersion;
  rec.pot.offset_counts = 2000;
  failures += check(s::configure_sensors(rec, pot, bar).status == s::CalStatus::BadCrc, "calibration CRC-bad rejected");

  const tt::drivers::config::ConfigResult r = tt::drivers::config::parse_board_config(kConfig, sizeof kConfig - 1U, g_cfg);
  failures += check(r.error_count == 1U && r.errors[0].kind == tt::drivers::config::ConfigErrorKind::CrcMismatch,
                    "config parsed, stale CRC reported");
  sh::write("calibration crc ");
  sh::write_hex(tt::drivers::config::calibration_crc(g_cfg));
  sh::write_line("");

  tt::drivers::can::CanNode node{g_cfg.can};
  node.guidance().request_engage(true);
  node.guidance().set_curvature(tt::fx::Q16_16::from_int(100));
  std::uint64_t t = 0U;
  for (int i = 0; i < 20; ++i, t += 10000U) {
    node.poll(g_bus, t);
    node.service(g_bus, t);
  }
  failures += check(node.guidance().engaged() && g_bus.intended, "guidance link engaged");
  failures += check(!node.fault() && node.guidance().counters().info_frames > 0U, "no CAN faults");

  sh::write_line(failures == 0 ? "m7 io drivers: PASS" : "m7 io drivers: FAILED");
  return failures == 0 ? 0 : 1;
}
