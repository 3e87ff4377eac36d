#include "sim_clock.hpp"

namespace tt::board::sim {

drivers::hal::TickInfo SimTick::wait_next() noexcept {
  drivers::hal::TickInfo info{};
  const std::uint64_t now = clock_.now_us();
  if (now > next_) {
    // Overran: skip the deadlines already passed (never replay them).
    const std::uint64_t behind = (now - next_) / period_us_ + 1U;
    info.missed = behind > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(behind);
    next_ += behind * period_us_;
  }
  clock_.set_us(next_);
  info.deadline_us = next_;
  info.woke_us = next_;
  info.ok = true;
  next_ += period_us_;
  return info;
}

}  // namespace tt::board::sim
