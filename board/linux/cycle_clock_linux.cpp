// Cycle counter for the Linux boards (host and aarch64 PLC): CLOCK_MONOTONIC_RAW, which is
// not slewed by NTP, in nanoseconds truncated to 32 bits (wraps every 4.29 s; the probes use
// unsigned differences, so any section shorter than that is exact).
#include <time.h>

#include <cstdint>

#include "board/cycle_clock.hpp"

namespace {
std::uint32_t monotonic_raw_ns() {
  timespec ts{};
  static_cast<void>(clock_gettime(CLOCK_MONOTONIC_RAW, &ts));
  const std::uint64_t ns = static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
  return static_cast<std::uint32_t>(ns & 0xFFFFFFFFULL);
}
}  // namespace

namespace tt::board {

void cycle_clock_init() {}

perf::CycleClock cycle_clock() { return perf::CycleClock{&monotonic_raw_ns, 1000000000U}; }

}  // namespace tt::board
