// Saturating event counters: a statistics counter incremented at a high rate (every sample,
// every frame) stops at its maximum instead of wrapping to 0 (a uint32 at 100 Hz wraps after
// 1.36 years of continuous operation; the soak in docs/rel.md measured the rates).
#pragma once

#include <cstdint>
#include <limits>

namespace tt::base {

inline constexpr void count_sat(std::uint32_t& c) noexcept {
  if (c != std::numeric_limits<std::uint32_t>::max()) {
    ++c;
  }
}

}  // namespace tt::base
