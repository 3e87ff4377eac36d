// The board's cycle counter, implemented once per target:
//   cortex_m7/cycle_clock_systick.cpp  SysTick extended to 32 bits (25 MHz on mps2)
//   linux/cycle_clock_linux.cpp        CLOCK_MONOTONIC_RAW in nanoseconds (1 GHz)
#pragma once

#include "base/perf_counter.hpp"

namespace tt::board {

/// Start the counter (idempotent). Call once at start-up before cycle_clock().
void cycle_clock_init();
/// The running counter as a CycleClock for the timing probes.
perf::CycleClock cycle_clock();

}  // namespace tt::board
