// Monotonic clock and the periodic tick for the Linux board: CLOCK_MONOTONIC, and
// clock_nanosleep(TIMER_ABSTIME) towards absolute deadlines so that the period does not
// drift with the loop's execution time. Overruns skip (and count) missed deadlines.
#pragma once

#include <cstdint>

#include "drivers/hal/clock.hpp"

namespace tt::board::linux_time {

class MonotonicClock final : public drivers::hal::MonotonicClock {
 public:
  MonotonicClock() = default;
  virtual ~MonotonicClock() = default;
  MonotonicClock(const MonotonicClock&) = default;
  MonotonicClock& operator=(const MonotonicClock&) = default;
  MonotonicClock(MonotonicClock&&) = default;
  MonotonicClock& operator=(MonotonicClock&&) = default;
  [[nodiscard]] std::uint64_t now_us() const noexcept override;
};

/// Next deadline after an overrun (pure; tested): the first deadline after `now`, counting
/// the ones skipped.
struct Catchup {
  std::uint64_t next_deadline = 0U;
  std::uint32_t missed = 0U;
};
[[nodiscard]] Catchup catch_up(std::uint64_t deadline_ns, std::uint64_t now_ns, std::uint64_t period_ns) noexcept;

class PeriodicTick final : public drivers::hal::PeriodicTick {
 public:
  PeriodicTick() = default;
  virtual ~PeriodicTick() = default;
  PeriodicTick(const PeriodicTick&) = default;
  PeriodicTick& operator=(const PeriodicTick&) = default;
  PeriodicTick(PeriodicTick&&) = default;
  PeriodicTick& operator=(PeriodicTick&&) = default;
  /// Arm the tick; the first deadline is one period from now.
  void start(std::uint32_t period_us) noexcept;
  [[nodiscard]] drivers::hal::TickInfo wait_next() noexcept override;
  [[nodiscard]] std::uint32_t period_us() const noexcept override { return period_us_; }
  [[nodiscard]] std::uint32_t total_missed() const noexcept { return total_missed_; }

 private:
  std::uint64_t next_ns_ = 0U;
  std::uint32_t period_us_ = 10000U;
  std::uint32_t total_missed_ = 0U;
  bool started_ = false;
};

}  // namespace tt::board::linux_time
