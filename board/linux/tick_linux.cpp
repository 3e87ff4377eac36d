#include "tick_linux.hpp"

#include <time.h>

#include <cerrno>

namespace tt::board::linux_time {
namespace {

std::uint64_t now_ns() noexcept {
  timespec ts{};
  static_cast<void>(clock_gettime(CLOCK_MONOTONIC, &ts));
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

timespec to_timespec(std::uint64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000ULL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000ULL);
  return ts;
}

}  // namespace

std::uint64_t MonotonicClock::now_us() const noexcept { return now_ns() / 1000ULL; }

Catchup catch_up(std::uint64_t deadline_ns, std::uint64_t now_ns_v, std::uint64_t period_ns) noexcept {
  Catchup c{};
  if (period_ns == 0U) {
    period_ns = 1U;
  }
  if (now_ns_v <= deadline_ns) {
    c.next_deadline = deadline_ns;
    return c;
  }
  const std::uint64_t behind = (now_ns_v - deadline_ns) / period_ns + 1U;
  c.missed = behind > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(behind);
  c.next_deadline = deadline_ns + behind * period_ns;
  return c;
}

void PeriodicTick::start(std::uint32_t period_us) noexcept {
  period_us_ = period_us == 0U ? 1U : period_us;
  next_ns_ = now_ns() + static_cast<std::uint64_t>(period_us_) * 1000ULL;
  total_missed_ = 0U;
  started_ = true;
}

drivers::hal::TickInfo PeriodicTick::wait_next() noexcept {
  drivers::hal::TickInfo info{};
  if (!started_) {
    start(period_us_);
  }
  const std::uint64_t period_ns = static_cast<std::uint64_t>(period_us_) * 1000ULL;
  // The caller overran if the deadline has already passed: skip to the next future one.
  const Catchup c = catch_up(next_ns_, now_ns(), period_ns);
  info.missed = c.missed;
  next_ns_ = c.next_deadline;
  total_missed_ = (0xFFFFFFFFU - total_missed_ < c.missed) ? 0xFFFFFFFFU : total_missed_ + c.missed;
  const timespec ts = to_timespec(next_ns_);
  int rc = EINTR;
  for (unsigned tries = 0U; tries < 8U && rc == EINTR; ++tries) {  // restart after signals
    rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
  info.ok = rc == 0;
  info.deadline_us = next_ns_ / 1000ULL;
  info.woke_us = now_ns() / 1000ULL;
  next_ns_ += period_ns;
  return info;
}

}  // namespace tt::board::linux_time
