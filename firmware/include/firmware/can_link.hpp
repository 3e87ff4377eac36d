// The firmware's side of the steering CAN node (drivers/can/can_node.hpp): turns the node's
// state into the App's CanHealth input and the App's outputs into the node's commands. A board
// main (or the simulator) calls, every 10 ms tick:
//
//   node.poll(bus, now);                      // receive (Machine Info, bus state)
//   link.update(node, app.telemetry().mode, now, in.can, handback);
//   if (handback) in.op.disengage = true;     // the valve handed steering back to the operator
//   app.tick(now, in, out);
//   link.command(node, out, app.telemetry().applied_ref, wheelbase);
//   node.service(bus, now);                   // transmit
//
// CanHealth::last_rx_us is the receive time of the last accepted Guidance Machine Info from
// the configured valve address (frames from other sources are counted by the node and ignored).
// While the App is autonomous the valve link counts as alive only while the guidance link is
// engaged: if it drops out for any reason other than the valve's own reset request (receive
// timeout, lost readiness, lockout, our transmit path failing), last_rx_us freezes at the last
// Machine Info before the loss, so the supervisor's CAN-lost timeouts degrade and stop the
// vehicle. A reset request from the valve (operator override at the valve) is a hand-back: `handback` is set once and
// the App goes to STANDBY. CanHealth::bus_off is set while the controller is bus-off or a
// transmit channel has a fault (repeated refusals, e.g. a full transmit queue).
#pragma once

#include <cstdint>

#include "drivers/can/can_node.hpp"
#include "firmware/messages.hpp"
#include "firmware/supervisor.hpp"

namespace tt::fw {

struct CanLinkCounters {
  std::uint32_t handbacks = 0U;    ///< valve-side reset requests while autonomous (-> STANDBY)
  std::uint32_t link_losses = 0U;  ///< guidance link lost while autonomous (-> CAN-lost fault)
};

class CanLink {
 public:
  /// After CanNode::poll(): the App's CAN input and the hand-back request.
  void update(const drivers::can::CanNode& node, Mode app_mode, std::uint64_t now_us, CanHealth& can,
              bool& handback) noexcept;
  /// After App::tick(): steering curvature (tan(delta_t_ref) / L_t), drawbar and pedal commands.
  void command(drivers::can::CanNode& node, const ActuatorOutputs& out, const SteeringRefMsg& ref,
               Real wheelbase_m) const noexcept;
  void reset() noexcept { *this = CanLink{}; }
  [[nodiscard]] const CanLinkCounters& counters() const noexcept { return c_; }

 private:
  CanLinkCounters c_{};
  std::uint32_t seen_disengagements_ = 0U;
  std::uint64_t lost_at_us_ = 0U;
  bool engaged_seen_ = false;
  bool lost_ = false;
};

}  // namespace tt::fw
