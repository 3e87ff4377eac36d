// Deterministic random numbers for the plant: xoshiro256** seeded through splitmix64, and a
// Box-Muller normal. Implemented here (not std::normal_distribution) so that a seed gives the
// same numbers with every standard library. Each noise source owns its own stream, derived from
// (seed, stream id), so adding a source does not change the others.
#pragma once

#include <cmath>
#include <cstdint>

namespace tt::plant {

class Rng {
 public:
  Rng() noexcept : Rng(0U, 0U) {}
  Rng(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t x = seed ^ (stream * 0xD1B54A32D192ED03ULL + 0x632BE59BD9B4E019ULL);
    for (auto& w : s_) {
      w = splitmix64(x);
    }
  }

  std::uint64_t next_u64() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next_u64() >> 11U) * 0x1.0p-53; }
  /// Uniform integer in [0, n) (n > 0), by rejection-free multiply-shift (bias < 2^-32 for small n).
  std::uint64_t below(std::uint64_t n) noexcept {
    return static_cast<std::uint64_t>(uniform() * static_cast<double>(n));
  }
  /// Standard normal (Box-Muller, second value cached).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) {
      u1 = uniform();
    }
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  static std::uint64_t splitmix64(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// First-order Gauss-Markov process (Ornstein-Uhlenbeck sampled exactly): stationary standard
/// deviation sigma, correlation length `corr` in the unit of the step (metres or seconds).
class GaussMarkov {
 public:
  GaussMarkov() noexcept = default;
  GaussMarkov(double sigma, double corr, Rng rng) noexcept : sigma_(sigma), corr_(corr), rng_(rng) {
    x_ = sigma_ * rng_.normal();  // start in the stationary distribution
  }
  /// Advance by `step` (>= 0) and return the new value.
  double advance(double step) noexcept {
    if (sigma_ <= 0.0 || step <= 0.0) {
      return x_;
    }
    if (corr_ <= 0.0) {
      x_ = sigma_ * rng_.normal();
      return x_;
    }
    const double a = std::exp(-step / corr_);
    x_ = a * x_ + sigma_ * std::sqrt(1.0 - a * a) * rng_.normal();
    return x_;
  }
  [[nodiscard]] double value() const noexcept { return x_; }

 private:
  double sigma_ = 0.0;
  double corr_ = 1.0;
  Rng rng_{};
  double x_ = 0.0;
};

}  // namespace tt::plant
