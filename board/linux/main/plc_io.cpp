// The Linux PLC's I/O cycle (plc_io.hpp). No heap, bounded work per call.
#include "plc_io.hpp"

#include <cmath>

#include "base/counter.hpp"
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

constexpr std::uint32_t kMsPerDay = 86400000U;
constexpr std::uint32_t kMsPerWeek = 604800000U;

/// |a - b| on a circle of `period` (midnight / week rollover).
std::uint32_t circular_diff(std::uint32_t a, std::uint32_t b, std::uint32_t period) noexcept {
  const std::uint32_t d = a > b ? a - b : b - a;
  return d > period / 2U ? period - (d % period) : d;
}

}  // namespace

bool same_epoch(const drivers::gnss::GnssSample& a, const drivers::gnss::GnssSample& b) noexcept {
  if (!a.valid || !b.valid) {
    return false;
  }
  const drivers::gnss::FixTime& ta = a.fix.time;
  const drivers::gnss::FixTime& tb = b.fix.time;
  if (ta.utc_valid && tb.utc_valid) {
    return circular_diff(ta.utc_ms_of_day, tb.utc_ms_of_day, kMsPerDay) <= kMaxPairSkewMs;
  }
  if (ta.gps_tow_valid && tb.gps_tow_valid) {
    return circular_diff(ta.gps_tow_ms, tb.gps_tow_ms, kMsPerWeek) <= kMaxPairSkewMs;
  }
  const std::uint64_t d = a.sample_time_us > b.sample_time_us ? a.sample_time_us - b.sample_time_us
                                                              : b.sample_time_us - a.sample_time_us;
  return d <= std::uint64_t{kMaxPairSkewMs} * 1000U;
}

PedalSample pedal_position(const drivers::hal::AdcReading& r, const drivers::sensors::PedalCalibration& s,
                           PedalCounters& c) noexcept {
  PedalSample p{};
  base::count_sat(c.samples);
  if (r.status != drivers::hal::AdcStatus::Ok) {
    base::count_sat(c.read_errors);
    return p;
  }
  p.counts = r.counts;
  if (r.counts < s.open_below) {
    base::count_sat(c.open_circuit);
    return p;
  }
  if (r.counts > s.short_above) {
    base::count_sat(c.short_circuit);
    return p;
  }
  // (counts - zero) / (full - zero) in Q16.16; |numerator| < 2^16 * 2^16 fits int64, the span is
  // non-zero (validated with the calibration record), the result saturates.
  const std::int64_t num = (static_cast<std::int64_t>(r.counts) - s.zero_counts) * 65536LL;
  const std::int64_t den = static_cast<std::int64_t>(s.full_counts) - s.zero_counts;
  if (den == 0) {
    base::count_sat(c.read_errors);  // unreachable with a validated configuration
    return p;
  }
  p.position = fx::Q16_16::from_raw(fx::detail::saturate<std::int32_t>(fx::detail::round_div(num, den)));
  p.valid = true;
  return p;
}

PlcIo::PlcIo(const drivers::config::BoardConfig& bc, drivers::hal::Uart& gnss_uart,
             drivers::hal::Uart& trailer_uart) noexcept
    : bc_(bc), gnss_(gnss_uart, gnss_config(bc)), gnss2_(trailer_uart, gnss_config(bc)), node_(bc.can) {}

PlcIo::PlcIo(const drivers::config::BoardConfig& bc, drivers::hal::Uart& gnss_uart) noexcept
    : bc_(bc), gnss_(gnss_uart, gnss_config(bc)), gnss2_(no_uart_, gnss_config(bc)), node_(bc.can) {}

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
  // The trailer antenna (second receiver, same origin): paired with the tractor fix only when
  // both belong to one epoch (same_epoch); otherwise trailer_valid = false for this tick.
  const bool trailer_fitted = bc_.gnss2_device[0] != '\0';
  drivers::gnss::GnssSample trailer{};
  if (trailer_fitted) {
    gnss2_.poll(now_us);
    trailer = gnss2_.latest(now_us);
  }
  const bool paired = trailer_fitted && same_epoch(fix, trailer);
  if (fix.valid && !paired) {
    base::count_sat(unpaired_);
  }
  fw::SensorInputs& in = in_;
  in = fw::SensorInputs{};
  in.gnss = fw::to_fw_gnss(fix, paired ? trailer : drivers::gnss::GnssSample{});
  if (!paired) {
    in.gnss.trailer_valid = false;
    in.gnss.t_us = fix.sample_time_us;
  }
  const drivers::sensors::AngleSample dt = pot_.sample(adc, kPotChannel);
  const drivers::sensors::AngleSample di = drawbar_.sample(adc, kDrawbarChannel, out_.autonomous);
  // The hitch sensor: sampled like the field-run adapter does (stuck detection off: nothing
  // drives the hitch). Without one, beta is "no sensor" (invalid) and its channel is not read.
  const bool hitch_fitted = bc_.calibration.hitch_fitted == 1U;
  const drivers::sensors::AngleSample db =
      hitch_fitted ? hitch_.sample(adc, kHitchChannel, false) : drivers::sensors::AngleSample{};
  in.steer = fw::to_fw_steering(dt, di, db, now_us);
  // Speed over ground held between epochs (kSpeedHoldUs); the pedal is read this tick.
  const bool speed_held = fix.valid && fix.fix.velocity_valid && fix.age_us <= kSpeedHoldUs;
  in.speed.t_us = speed_held ? now_us : fix.sample_time_us;
  in.speed.speed_valid = speed_held;
  in.speed.v_mps = speed_held ? fix.fix.speed_mps : 0.0F;
  if (bc_.calibration.pedal_fitted == 1U) {
    const PedalSample ped = pedal_position(adc.read(kPedalChannel), bc_.calibration.pedal, pedal_c_);
    in.speed.pedal_valid = ped.valid;
    in.speed.pedal_pos = ped.position.to_float();
  } else {
    in.speed.pedal_valid = false;  // no pedal sensor configured
  }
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
