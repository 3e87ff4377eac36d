// tt_steering: the deployable steering controller of the Linux PLC.
//
//   tt_steering --config FILE [--ticks N]
//
// Start-up: load and validate the configuration, open every device (LinuxBoard: SocketCAN,
// GNSS UART, IIO ADC channels), enter real time (SCHED_FIFO, mlockall), load the path file,
// initialise tt::fw::App. Any failure is reported on stderr (systemd's journal) and ends the
// process before an actuator is commanded. Then the 100 Hz loop on the board's absolute-deadline
// tick (clock_nanosleep, TIMER_ABSTIME): read CAN, GNSS and the ADC sensors, App::tick(), send
// the commands. --ticks N stops after N ticks (commissioning); without it the loop runs until
// SIGTERM / SIGINT, after which the valves are released (neutral, disengaged) before exit.
//
// I/O mapping of this board (docs/pil.md "Linux PLC"):
//   GNSS UART            -> tractor antenna fix (one receiver: the trailer antenna is not
//                           available, GnssSample::trailer_valid = false) and speed over ground
//   ADC pot (channel 0)  -> delta_t; ADC drawbar (channel 1) -> delta_i; beta: no sensor (invalid)
//   pedal position       -> no sensor on this board (invalid: the speed loop stays released)
//   ISOBUS steering valve-> engage handshake and the operator's consent: the firmware requests
//                           engagement while ready(); the operator's engage is the valve's
//                           Engaged state, a disengagement at the valve is the operator's
//                           disengage; tractor steering is the curvature tan(delta_t_ref)/L_t
//   drawbar / pedal actuators <- steer_valve_i / throttle_valve scaled to their max_command,
//                           enabled only while the firmware is autonomous and not in safe stop
// Exit codes: 0 stopped on request or after --ticks, 1 usage, 2 invalid configuration or path
// file, 3 a device could not be opened, 4 firmware initialisation failed.
#include <unistd.h>

#include <csignal>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "board/cycle_clock.hpp"
#include "drivers/can/can_node.hpp"
#include "drivers/gnss/gnss_driver.hpp"
#include "drivers/sensors/angle_sensors.hpp"
#include "firmware/app.hpp"
#include "firmware/driver_adapters.hpp"
#include "linux_board.hpp"
#include "path_file.hpp"

namespace {

using tt::board::LinuxBoard;
namespace fw = tt::fw;
namespace can = tt::drivers::can;
namespace fx = tt::fx;

volatile std::sig_atomic_t g_stop = 0;  // MISRA-DEV DEV-21.10.3-01 SIGTERM/SIGINT end the loop
extern "C" void on_signal(int) { g_stop = 1; }

LinuxBoard g_board;
fw::App g_app;

void say(const char* a, const char* b = "", const char* c = "") {
  static_cast<void>(std::fprintf(stderr, "tt_steering: %s%s%s\n", a, b, c));  // MISRA-DEV DEV-30.0.1-01 start-up report
}

int usage() {
  static_cast<void>(std::fprintf(stderr, "usage: tt_steering --config FILE [--ticks N]\n"));  // MISRA-DEV DEV-30.0.1-01
  return 1;
}

fx::Q16_16 scaled(fx::Q16_16 u, const can::ActuatorConfig& c) {
  return fx::Q16_16::from_float(u.to_float() * c.max_command.to_float());
}

int run(std::uint64_t max_ticks) {
  const tt::drivers::config::BoardConfig& bc = g_board.config();
  tt::drivers::gnss::GnssConfig gc{};
  gc.origin_valid = true;
  gc.origin = {bc.origin.lat_deg, bc.origin.lon_deg, bc.origin.height_m};
  gc.origin_from_first_fix = false;
  static tt::drivers::gnss::GnssDriver gnss(g_board.gnss_uart(), gc);
  static can::CanNode node(bc.can);
  static tt::drivers::sensors::SteeringPotentiometer pot;
  static tt::drivers::sensors::DrawbarAngleSensor drawbar;
  if (!pot.configure(bc.calibration.pot) || !drawbar.configure(bc.calibration.drawbar)) {
    say("sensor calibration rejected");
    return 2;
  }
  const fw::VehicleGeometry& geo = g_app.config().vehicle;
  fw::ActuatorOutputs out{};
  const tt::drivers::gnss::GnssSample no_trailer{};
  std::uint64_t ticks = 0U;
  for (; g_stop == 0 && (max_ticks == 0U || ticks < max_ticks); ++ticks) {
    const tt::drivers::hal::TickInfo ti = g_board.tick().wait_next();
    if (!ti.ok) {
      say("tick wait failed");
      break;
    }
    const std::uint64_t now = g_board.clock().now_us();
    node.poll(g_board.can(), now);
    gnss.poll(now);
    const tt::drivers::gnss::GnssSample fix = gnss.latest(now);
    fw::SensorInputs in{};
    in.gnss = fw::to_fw_gnss(fix, no_trailer);
    in.gnss.trailer_valid = false;
    const auto dt = pot.sample(g_board.adc(), LinuxBoard::kPotChannel);
    const auto di = drawbar.sample(g_board.adc(), LinuxBoard::kDrawbarChannel, out.autonomous);
    in.steer = fw::to_fw_steering(dt, di, tt::drivers::sensors::AngleSample{}, now);
    in.speed.t_us = fix.sample_time_us;
    in.speed.speed_valid = fix.valid && fix.fix.velocity_valid;
    in.speed.v_mps = fix.fix.speed_mps;
    in.speed.pedal_valid = false;
    const can::GuidanceLink& gl = node.guidance();
    in.can.last_rx_us = gl.info_fresh() ? now : 0U;
    in.can.rx_errors = node.counters().rx_errors;
    in.can.bus_off = node.bus_off();
    in.op.engage = gl.engaged();
    in.op.disengage = !gl.engaged() && out.autonomous;
    in.op.stop = node.bus_off();
    in.raw.steer_pot_counts = static_cast<std::uint16_t>(dt.counts);
    in.raw.joint_counts = static_cast<std::uint16_t>(di.counts);
    g_app.tick(now, in, out);

    const bool drive = out.autonomous && !out.safe_stop;
    node.guidance().request_engage(g_app.telemetry().ready || drive);
    const float d_ref = g_app.telemetry().applied_ref.delta_t_ref_rad;
    node.guidance().set_curvature(fx::Q16_16::from_float(drive ? 1000.0F * std::tan(d_ref) / geo.L_t_m : 0.0F));
    node.drawbar().set_command(drive ? scaled(out.steer_valve_i, bc.can.drawbar) : fx::Q16_16::zero(), drive);
    const fx::Q16_16 thr = out.throttle_valve.raw > 0 ? out.throttle_valve : fx::Q16_16::zero();
    node.pedal().set_command(drive ? scaled(thr, bc.can.pedal) : fx::Q16_16::zero(), drive);
    node.service(g_board.can(), now);
  }
  // Release: valves neutral and disengaged, one service round so the frames go out.
  node.guidance().request_engage(false);
  node.guidance().set_curvature(fx::Q16_16::zero());
  node.drawbar().set_command(fx::Q16_16::zero(), false);
  node.pedal().set_command(fx::Q16_16::zero(), false);
  node.service(g_board.can(), g_board.clock().now_us());
  static_cast<void>(std::fprintf(stderr, "tt_steering: stopped after %llu ticks, mode %s, slips %u\n",  // MISRA-DEV DEV-30.0.1-01
                                 static_cast<unsigned long long>(ticks), fw::to_string(g_app.mode()),
                                 static_cast<unsigned>(g_app.telemetry().slips_total)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* config = nullptr;
  std::uint64_t max_ticks = 0U;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--config") == 0 && i + 1 < argc) {
      config = argv[++i];
    } else if (std::strcmp(argv[i], "--ticks") == 0 && i + 1 < argc) {
      char* end = nullptr;
      max_ticks = std::strtoull(argv[++i], &end, 10);
      if (end == nullptr || *end != '\0' || max_ticks == 0U) {
        return usage();
      }
    } else {
      return usage();
    }
  }
  if (config == nullptr) {
    return usage();
  }
  const LinuxBoard::InitReport rep = g_board.init(config);
  LinuxBoard::print(rep, config, STDERR_FILENO);
  if (!rep.config.ok()) {
    say("configuration rejected: ", config, " (nothing opened, no actuator commanded)");
    return 2;
  }
  if (!rep.ok()) {
    say("cannot start: a device could not be opened (see the board lines above); no actuator commanded");
    return 3;
  }
  fw::AppConfig cfg = fw::default_config();
  const auto pr = tt::board::path_file::load_path_file(&g_board.config().path_file[0], cfg.path);
  if (pr.status != tt::board::path_file::PathFileStatus::kOk) {
    static_cast<void>(std::fprintf(stderr, "tt_steering: path file %s: %s (line %zu, %s)\n",  // MISRA-DEV DEV-30.0.1-01
                                   &g_board.config().path_file[0], tt::board::path_file::to_string(pr.status),
                                   pr.line, pr.io_errno != 0 ? std::strerror(pr.io_errno) : "-"));
    return 2;
  }
  tt::board::cycle_clock_init();
  const fw::InitStatus st = g_app.init(cfg, tt::board::cycle_clock());
  if (st != fw::InitStatus::kOk) {
    say("firmware initialisation failed: ", fw::to_string(st));
    return 4;
  }
  static_cast<void>(std::signal(SIGTERM, &on_signal));  // MISRA-DEV DEV-21.10.3-01
  static_cast<void>(std::signal(SIGINT, &on_signal));   // MISRA-DEV DEV-21.10.3-01
  say("running (100 Hz)");
  return run(max_ticks);
}
