#include "sim_can.hpp"

namespace tt::board::sim {

using drivers::hal::CanBusState;
using drivers::hal::CanFrame;
using drivers::hal::CanRxResult;
using drivers::hal::CanTxResult;

CanTxResult SimCanBus::send(const CanFrame& frame) noexcept {
  if (frame.dlc > 8U || frame.id > (frame.extended ? 0x1FFFFFFFU : 0x7FFU)) {
    return CanTxResult::InvalidFrame;
  }
  if (status_.state == CanBusState::BusOff) {
    return CanTxResult::BusOff;
  }
  if (status_.state == CanBusState::Stopped) {
    return CanTxResult::Error;
  }
  if (tx_.size() >= tx_capacity_) {
    return CanTxResult::QueueFull;
  }
  static_cast<void>(tx_.push(frame));
  return CanTxResult::Ok;
}

CanRxResult SimCanBus::receive(CanFrame& out) noexcept {
  if (status_.state == CanBusState::Stopped) {
    return CanRxResult::Error;
  }
  return rx_.pop(out) ? CanRxResult::Frame : CanRxResult::Empty;
}

bool SimCanBus::attach(SimCanPeer& peer) noexcept {
  if (n_peers_ >= kMaxPeers) {
    return false;
  }
  peers_[n_peers_] = &peer;
  ++n_peers_;
  return true;
}

void SimCanBus::step(std::uint64_t now_us) noexcept {
  if (!stalled_ && status_.state != CanBusState::BusOff) {
    CanFrame f{};
    for (std::size_t guard = 0U; guard < kTxCapacity && tx_.pop(f); ++guard) {
      f.timestamp_us = now_us;
      capture_.push_overwrite(f);
      ++delivered_;
      for (std::size_t i = 0U; i < n_peers_; ++i) {
        peers_[i]->on_frame(f, now_us);
      }
    }
  }
  for (std::size_t i = 0U; i < n_peers_; ++i) {
    peers_[i]->step(*this, now_us);
  }
}

bool SimCanBus::inject(const CanFrame& f, std::uint64_t now_us) noexcept {
  if (status_.state == CanBusState::BusOff) {
    return false;  // a bus-off controller receives nothing
  }
  CanFrame g = f;
  g.timestamp_us = now_us;
  if (!rx_.push(g)) {
    if (status_.rx_overruns < 0xFFFFFFFFU) {
      ++status_.rx_overruns;
    }
    return false;
  }
  return true;
}

void SimCanBus::set_tx_capacity(std::size_t n) noexcept {
  tx_capacity_ = n == 0U ? 1U : (n > kTxCapacity ? kTxCapacity : n);
}

void SimCanBus::set_bus_state(CanBusState s, std::uint16_t tec, std::uint16_t rec) noexcept {
  if (s == CanBusState::BusOff && status_.state != CanBusState::BusOff) {
    ++status_.bus_off_events;
    tx_.clear();  // a bus-off controller discards its pending transmissions
  }
  status_.state = s;
  status_.tx_error_count = tec;
  status_.rx_error_count = rec;
}

}  // namespace tt::board::sim
