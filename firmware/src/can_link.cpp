#include "firmware/can_link.hpp"

#include <cmath>

#include "firmware/est_ctrl.hpp"

namespace tt::fw {

void CanLink::update(const drivers::can::CanNode& node, Mode app_mode, std::uint64_t now_us, CanHealth& can,
                     bool& handback) noexcept {
  const drivers::can::GuidanceLink& gl = node.guidance();
  const bool autonomous = app_mode == Mode::kEngaged || app_mode == Mode::kDegraded;
  handback = false;
  const std::uint32_t dis = gl.counters().valve_disengagements;
  const bool new_disengagement = dis != seen_disengagements_;
  seen_disengagements_ = dis;
  if (!autonomous) {
    engaged_seen_ = false;
    lost_ = false;
  } else if (gl.engaged()) {
    engaged_seen_ = true;
  } else if (engaged_seen_ && !lost_) {
    if (gl.last_cause() == drivers::can::DisengageCause::ValveReset) {
      if (new_disengagement) {
        handback = true;
        ++c_.handbacks;
      }
    } else {
      lost_ = true;
      // The link was good until its last Machine Info at the latest.
      lost_at_us_ = gl.last_info_us() < now_us ? gl.last_info_us() : now_us;
      ++c_.link_losses;
    }
  }
  can.last_rx_us = lost_ ? lost_at_us_ : gl.last_info_us();
  const drivers::can::BusCounters& bc = node.counters();
  can.rx_errors = bc.rx_errors + gl.counters().bad_dlc + gl.counters().unexpected_source;
  can.bus_off = node.fault();
}

void CanLink::command(drivers::can::CanNode& node, const ActuatorOutputs& out, const SteeringRefMsg& ref,
                      Real wheelbase_m) const noexcept {
  constexpr Real kPerKm = 1000.0F;
  Real curv = 0.0F;
  if (wheelbase_m > 0.0F && is_finite(ref.delta_t_ref_rad)) {
    curv = std::tan(ref.delta_t_ref_rad) / wheelbase_m * kPerKm;
  }
  if (!is_finite(curv)) {
    curv = 0.0F;
  }
  node.guidance().set_curvature(fx::Q16_16::from_float(curv));
  node.guidance().request_engage(out.autonomous);
  node.drawbar().set_command(out.steer_valve_i, out.autonomous);
  node.pedal().set_command(out.throttle_valve, out.autonomous || out.safe_stop);
}

}  // namespace tt::fw
