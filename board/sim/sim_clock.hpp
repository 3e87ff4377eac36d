// Simulated time for host tests: a manually advanced monotonic clock and a tick that
// advances it by one period per wait (no sleeping, fully deterministic).
#pragma once

#include <cstdint>

#include "drivers/hal/clock.hpp"

namespace tt::board::sim {

class SimClock final : public drivers::hal::MonotonicClock {
 public:
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return now_us_; }
  void advance_us(std::uint64_t dt) noexcept { now_us_ += dt; }
  void set_us(std::uint64_t t) noexcept {
    if (t > now_us_) {
      now_us_ = t;
    }
  }

 private:
  std::uint64_t now_us_ = 0U;
};

class SimTick final : public drivers::hal::PeriodicTick {
 public:
  SimTick(SimClock& clock, std::uint32_t period_us) noexcept
      : clock_(clock), period_us_(period_us == 0U ? 1U : period_us), next_(clock.now_us() + period_us_) {}

  /// Model an overrun: the next wait starts this much later than the deadline.
  void inject_overrun_us(std::uint64_t late) noexcept { clock_.advance_us(late); }

  [[nodiscard]] drivers::hal::TickInfo wait_next() noexcept override;
  [[nodiscard]] std::uint32_t period_us() const noexcept override { return period_us_; }

 private:
  SimClock& clock_;
  std::uint32_t period_us_;
  std::uint64_t next_;
};

}  // namespace tt::board::sim
