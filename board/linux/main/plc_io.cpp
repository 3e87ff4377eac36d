// The Linux PLC's I/O cycle (plc_io.hpp). No heap, bounded work per call.
#include "plc_io.hpp"

#include <cmath>

#include "firmware/driver_adapters.hpp"

namespace tt::board::plc {
namespace {

namespace can = drivers::can;

drivers::gnss::GnssConfig gnss_config(const drivers::config::BoardConfig& bc) noexcept {
  drivers::gnss::GnssConfig gc{};
  gc.origin_valid = true;
  gc.origin = {bc.origin.lat_deg, bc.origin.lon_deg, bc.origin.height_m};
  gc.origin_from_first_fix = false;
  return gc;
}

/// A normalised valve command [-1, 1] as the actuator's physical command (full scale = max).
fx::Q16_16 scaled(fx::Q16_16 u, const can::ActuatorConfig& c) noexcept {
  return fx::Q16_16::from_float(u.to_float() * c.max_command.to_float());
}

}  // namespace

PlcIo::PlcIo(const drivers::config::BoardConfig& bc, drivers::hal::Uart& gnss_uart) noexcept
    : bc_(bc), gnss_(gnss_uart, gnss_config(bc)), node_(bc.can) {}

bool PlcIo::configure() noexcept {
  hitch_.unconfigure();
  if (!pot_.configure(bc_.calibration.pot) || !drawbar_.configure(bc_.calibration.drawbar)) {
    return false;
  }
  return bc_.calibration.hitch_fitted == 0U || hitch_.configure(bc_.calibration.hitch);
}

void PlcIo::cycle(std::uint64_t now_us, drivers::hal::CanBus& bus, drivers::hal::Adc& adc, fw::App& app) noexcept {
  node_.poll(bus, now_us);
  gnss_.poll(now_us);
  const drivers::gnss::GnssSample fix = gnss_.latest(now_us);
  const drivers::gnss::GnssSample no_trailer{};  // one receiver on this board
  fw::SensorInputs& in = in_;
  in = fw::SensorInputs{};
  in.gnss = fw::to_fw_gnss(fix, no_trailer);
  in.gnss.trailer_valid = false;
  const drivers::sensors::AngleSample dt = pot_.sample(adc, kPotChannel);
  const drivers::sensors::AngleSample di = drawbar_.sample(adc, kDrawbarChannel, out_.autonomous);
  // The hitch sensor: sampled like the field-run adapter does (stuck detection off: nothing
  // drives the hitch). Without one, beta is "no sensor" (invalid) and its channel is not read.
  const bool hitch_fitted = bc_.calibration.hitch_fitted == 1U;
  const drivers::sensors::AngleSample db =
      hitch_fitted ? hitch_.sample(adc, kHitchChannel, false) : drivers::sensors::AngleSample{};
  in.steer = fw::to_fw_steering(dt, di, db, now_us);
  in.speed.t_us = fix.sample_time_us;
  in.speed.speed_valid = fix.valid && fix.fix.velocity_valid;
  in.speed.v_mps = fix.fix.speed_mps;
  in.speed.pedal_valid = false;  // no pedal sensor on this board
  const can::GuidanceLink& gl = node_.guidance();
  in.can.last_rx_us = gl.info_fresh() ? now_us : 0U;
  in.can.rx_errors = node_.counters().rx_errors;
  in.can.bus_off = node_.bus_off();
  in.op.engage = gl.engaged();                       // the operator's consent is at the valve
  in.op.disengage = !gl.engaged() && out_.autonomous;
  in.op.stop = node_.bus_off();
  in.raw.steer_pot_counts = static_cast<std::uint16_t>(dt.counts);
  in.raw.joint_counts = static_cast<std::uint16_t>(di.counts);
  in.raw.hitch_counts = static_cast<std::uint16_t>(db.counts);
  app.tick(now_us, in, out_);

  const bool drive = out_.autonomous && !out_.safe_stop;
  node_.guidance().request_engage(app.telemetry().ready || drive);
  const float d_ref = app.telemetry().applied_ref.delta_t_ref_rad;
  const float l_t = app.config().vehicle.L_t_m;
  node_.guidance().set_curvature(fx::Q16_16::from_float(drive ? 1000.0F * std::tan(d_ref) / l_t : 0.0F));  // km^-1
  node_.drawbar().set_command(drive ? scaled(out_.steer_valve_i, bc_.can.drawbar) : fx::Q16_16::zero(), drive);
  const fx::Q16_16 thr = out_.throttle_valve.raw > 0 ? out_.throttle_valve : fx::Q16_16::zero();
  node_.pedal().set_command(drive ? scaled(thr, bc_.can.pedal) : fx::Q16_16::zero(), drive);
  node_.service(bus, now_us);
}

void PlcIo::release(std::uint64_t now_us, drivers::hal::CanBus& bus) noexcept {
  node_.guidance().request_engage(false);
  node_.guidance().set_curvature(fx::Q16_16::zero());
  node_.drawbar().set_command(fx::Q16_16::zero(), false);
  node_.pedal().set_command(fx::Q16_16::zero(), false);
  node_.service(bus, now_us);
}

}  // namespace tt::board::plc
