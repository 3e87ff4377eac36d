// Deterministic pseudo-random numbers for the simulated peripherals (xorshift64*, Box-Muller).
// Same seed -> same sequence on every host, independent of the standard library.
#pragma once

#include <cmath>
#include <cstdint>

namespace tt::board::sim {

class SimRng {
 public:
  explicit constexpr SimRng(std::uint64_t seed = 0x9E3779B97F4A7C15ULL) noexcept : s_(seed == 0U ? 1U : seed) {}
  std::uint64_t next() noexcept {
    s_ ^= s_ >> 12U;
    s_ ^= s_ << 25U;
    s_ ^= s_ >> 27U;
    return s_ * 0x2545F4914F6CDD1DULL;
  }
  /// Uniform in (0, 1).
  double uniform() noexcept { return (static_cast<double>(next() >> 11U) + 0.5) / 9007199254740992.0; }
  /// Standard normal.
  double gauss() noexcept {
    const double u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t s_;
};

}  // namespace tt::board::sim
