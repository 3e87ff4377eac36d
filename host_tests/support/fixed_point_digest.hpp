// A digest of the fixed-point library's results over a fixed pseudo-random operand sequence.
// The same function runs in the host tests, in the aarch64 tests under qemu-aarch64 and in
// the Cortex-M7 image under qemu-system-arm: equal digests show bit-exact results on every
// target. kGoldenDigest was produced on the host and is cross-checked there against an
// exact __int128 reference (fixed_point_digest_test.cpp), so it is not taken on trust.
#pragma once

#include <cstdint>

#include "base/fixed_point.hpp"

namespace tt::test {

inline constexpr std::uint32_t kDigestOperations = 200000U;
inline constexpr std::uint32_t kGoldenDigest = 0x1D0A381DU;

/// Feed-forward digest (FNV-1a over the raw results of every op).
inline std::uint32_t fixed_point_digest(std::uint32_t n = kDigestOperations) {
  std::uint32_t h = 2166136261U;
  std::uint32_t s = 0x12345678U;
  auto next = [&s]() {
    s = s * 1664525U + 1013904223U;  // LCG, defined unsigned wrap
    return s;
  };
  auto mix = [&h](std::uint32_t v) {
    for (unsigned i = 0U; i < 4U; ++i) {
      h ^= (v >> (8U * i)) & 0xFFU;
      h *= 16777619U;
    }
  };
  for (std::uint32_t i = 0U; i < n; ++i) {
    // Spread magnitudes: shift the random word right by 0..31 bits to hit small and large values.
    const std::uint32_t ra = next();
    const std::uint32_t rb = next();
    const std::uint32_t sh = next() & 31U;
    const auto a32 = fx::Q16_16::from_raw(static_cast<std::int32_t>(ra) >> (sh & 15U));
    const auto b32 = fx::Q16_16::from_raw(static_cast<std::int32_t>(rb) >> sh);
    const auto a15 = fx::Q1_15::from_raw(static_cast<std::int16_t>(ra & 0xFFFFU));
    const auto b15 = fx::Q1_15::from_raw(static_cast<std::int16_t>(rb >> 16U));
    const auto a31 = fx::Q1_31::from_raw(static_cast<std::int32_t>(rb));
    const auto b31 = fx::Q1_31::from_raw(static_cast<std::int32_t>(ra) >> sh);
    mix(static_cast<std::uint32_t>(fx::add_sat(a32, b32).raw));
    mix(static_cast<std::uint32_t>(fx::sub_sat(a32, b32).raw));
    mix(static_cast<std::uint32_t>(fx::mul_sat(a32, b32).raw));
    mix(static_cast<std::uint32_t>(fx::div_sat(a32, b32).raw));
    mix(static_cast<std::uint32_t>(fx::mul_sat(a15, b15).raw));
    mix(static_cast<std::uint32_t>(fx::div_sat(a15, b15).raw));
    mix(static_cast<std::uint32_t>(fx::mul_sat(a31, b31).raw));
    mix(static_cast<std::uint32_t>(fx::div_sat(a31, b31).raw));
    mix(static_cast<std::uint32_t>(fx::shr_round(a32, sh).raw));
    mix(static_cast<std::uint32_t>(fx::shl_sat(a15, sh & 15U).raw));
    mix(static_cast<std::uint32_t>(fx::convert<fx::Q1_15>(a32).raw));
    mix(static_cast<std::uint32_t>(fx::Q16_16::from_float(static_cast<float>(ra) * 1.0e-5F).raw));
  }
  return h;
}

}  // namespace tt::test
