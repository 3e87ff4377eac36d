// HAL: monotonic time and the periodic tick that paces the 100 Hz loop.
// Implemented by board/linux/ (CLOCK_MONOTONIC, clock_nanosleep with absolute deadlines) and
// board/sim/ (a manually advanced simulated clock). Drivers never read a clock themselves:
// they take `now_us` from the caller, which reads it from here once per cycle.
#pragma once

#include <cstdint>

namespace tt::drivers::hal {

class MonotonicClock {
 public:
  /// Microseconds since an arbitrary epoch (board start-up); never goes backwards.
  [[nodiscard]] virtual std::uint64_t now_us() const noexcept = 0;

 protected:
  MonotonicClock() = default;
  ~MonotonicClock() = default;
  MonotonicClock(const MonotonicClock&) = default;
  MonotonicClock& operator=(const MonotonicClock&) = default;
};

struct TickInfo {
  std::uint64_t deadline_us = 0U;  ///< the deadline this tick was released for
  std::uint64_t woke_us = 0U;      ///< when the caller actually resumed
  std::uint32_t missed = 0U;       ///< whole periods skipped because the caller overran
  bool ok = false;                 ///< false: the wait itself failed (then no sleep happened)
};

class PeriodicTick {
 public:
  /// Block until the next absolute deadline (period fixed at start-up). After an overrun the
  /// missed deadlines are skipped, not replayed, and counted in `missed`.
  [[nodiscard]] virtual TickInfo wait_next() noexcept = 0;
  [[nodiscard]] virtual std::uint32_t period_us() const noexcept = 0;

 protected:
  PeriodicTick() = default;
  ~PeriodicTick() = default;
  PeriodicTick(const PeriodicTick&) = default;
  PeriodicTick& operator=(const PeriodicTick&) = default;
};

}  // namespace tt::drivers::hal
