// Fixed-point library: every operation against an exact reference (__int128 / exact
// rational rounding), exhaustively over one operand at the boundaries.
#include "base/fixed_point.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace fx = tt::fx;
__extension__ using i128 = __int128;  // exact reference arithmetic (GCC extension, test code only)

namespace {

template <typename F>
i128 sat_ref(i128 v) {
  const i128 lo = std::numeric_limits<typename F::rep>::min();
  const i128 hi = std::numeric_limits<typename F::rep>::max();
  return v < lo ? lo : (v > hi ? hi : v);
}

/// num / den rounded to nearest, ties away from zero, exact.
i128 round_div_ref(i128 num, i128 den) {
  const bool neg = (num < 0) != (den < 0);
  const i128 n = num < 0 ? -num : num;
  const i128 d = den < 0 ? -den : den;
  i128 q = n / d;
  if (2 * (n % d) >= d) {
    ++q;
  }
  return neg ? -q : q;
}

/// Boundary operand set: extremes, zero, +-1 ulp, powers of two and their neighbours.
template <typename F>
std::vector<typename F::rep> boundary_values() {
  using R = typename F::rep;
  std::vector<i128> v = {0, 1, -1, 2, -2, std::numeric_limits<R>::max(), std::numeric_limits<R>::min(),
                         static_cast<i128>(std::numeric_limits<R>::max()) - 1,
                         static_cast<i128>(std::numeric_limits<R>::min()) + 1};
  for (int k = 0; k < std::numeric_limits<R>::digits; ++k) {
    const i128 p = static_cast<i128>(1) << k;
    for (i128 d : {p - 1, p, p + 1}) {
      v.push_back(d);
      v.push_back(-d);
    }
  }
  std::vector<R> out;
  for (i128 x : v) {
    if (x >= std::numeric_limits<R>::min() && x <= std::numeric_limits<R>::max()) {
      out.push_back(static_cast<R>(x));
    }
  }
  return out;
}

/// All raw values of a 16-bit format, or boundary values plus random samples of a 32-bit one.
template <typename F>
std::vector<typename F::rep> sweep_values() {
  using R = typename F::rep;
  std::vector<R> out = boundary_values<F>();
  if constexpr (sizeof(R) == 2) {
    for (std::int32_t r = std::numeric_limits<R>::min(); r <= std::numeric_limits<R>::max(); ++r) {
      out.push_back(static_cast<R>(r));
    }
  } else {
    std::mt19937 rng(12345U);
    std::uniform_int_distribution<R> dist(std::numeric_limits<R>::min(), std::numeric_limits<R>::max());
    for (int i = 0; i < 20000; ++i) {
      out.push_back(dist(rng));
    }
  }
  return out;
}

template <typename F>
void check_binary_ops() {
  const auto a_vals = sweep_values<F>();
  const auto b_vals = boundary_values<F>();
  std::size_t checked = 0;
  for (auto ar : a_vals) {
    for (auto br : b_vals) {
      const F a = F::from_raw(ar);
      const F b = F::from_raw(br);
      const i128 A = ar;
      const i128 B = br;
      ASSERT_EQ(fx::add_sat(a, b).raw, sat_ref<F>(A + B)) << static_cast<long long>(A) << " + " << static_cast<long long>(B);
      ASSERT_EQ(fx::sub_sat(a, b).raw, sat_ref<F>(A - B));
      ASSERT_EQ(fx::mul_sat(a, b).raw, sat_ref<F>(round_div_ref(A * B, static_cast<i128>(1) << F::kFrac)));
      if (br != 0) {
        ASSERT_EQ(fx::div_sat(a, b).raw, sat_ref<F>(round_div_ref(A * (static_cast<i128>(1) << F::kFrac), B)));
      }
      // Commutativity of the saturating ops is part of the contract.
      ASSERT_EQ(fx::mul_sat(a, b), fx::mul_sat(b, a));
      ASSERT_EQ(fx::add_sat(a, b), fx::add_sat(b, a));
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000U);
}

}  // namespace

TEST(FixedPoint, Q1_15BinaryOpsExactExhaustiveOverOneOperand) { check_binary_ops<fx::Q1_15>(); }
TEST(FixedPoint, Q16_16BinaryOpsExact) { check_binary_ops<fx::Q16_16>(); }
TEST(FixedPoint, Q1_31BinaryOpsExact) { check_binary_ops<fx::Q1_31>(); }

TEST(FixedPoint, DivisionByZeroSaturatesTowardsSignOfDividend) {
  using Q = fx::Q16_16;
  EXPECT_EQ(fx::div_sat(Q::from_int(3), Q::zero()), Q::max());
  EXPECT_EQ(fx::div_sat(Q::from_int(-3), Q::zero()), Q::min());
  EXPECT_EQ(fx::div_sat(Q::zero(), Q::zero()), Q::zero());
}

TEST(FixedPoint, NegAndAbsSaturateAtMin) {
  EXPECT_EQ(fx::neg_sat(fx::Q1_15::min()), fx::Q1_15::max());
  EXPECT_EQ(fx::abs_sat(fx::Q1_31::min()), fx::Q1_31::max());
  EXPECT_EQ(fx::abs_sat(fx::Q16_16::from_raw(-5)).raw, 5);
}

TEST(FixedPoint, ShiftsRoundAndSaturate) {
  for (auto r : sweep_values<fx::Q1_15>()) {
    const auto a = fx::Q1_15::from_raw(r);
    for (unsigned n = 0; n < 20; ++n) {
      const i128 A = r;
      ASSERT_EQ(fx::shr_round(a, n).raw, round_div_ref(A, static_cast<i128>(1) << n));
      ASSERT_EQ(fx::shl_sat(a, n).raw, sat_ref<fx::Q1_15>(A * (static_cast<i128>(1) << n)));
    }
  }
  EXPECT_EQ(fx::shr_round(fx::Q16_16::from_raw(3), 1).raw, 2);    // 1.5 -> 2
  EXPECT_EQ(fx::shr_round(fx::Q16_16::from_raw(-3), 1).raw, -2);  // -1.5 -> -2 (ties away)
  EXPECT_EQ(fx::shr_round(fx::Q16_16::from_raw(-1), 62).raw, 0);
}

TEST(FixedPoint, FromDoubleRoundsToNearestTiesAwayAndSaturates) {
  using Q = fx::Q16_16;
  EXPECT_EQ(Q::from_double(1.0).raw, 65536);
  EXPECT_EQ(Q::from_double(0.5 / 65536.0).raw, 1);    // tie -> away
  EXPECT_EQ(Q::from_double(-0.5 / 65536.0).raw, -1);  // tie -> away
  EXPECT_EQ(Q::from_double(0.49 / 65536.0).raw, 0);
  EXPECT_EQ(Q::from_double(1e12), Q::max());
  EXPECT_EQ(Q::from_double(-1e12), Q::min());
  EXPECT_EQ(Q::from_double(std::numeric_limits<double>::infinity()), Q::max());
  EXPECT_EQ(Q::from_double(-std::numeric_limits<double>::infinity()), Q::min());
  EXPECT_EQ(Q::from_double(std::nan("")), Q::zero());
  EXPECT_EQ(fx::Q1_15::from_double(1.0), fx::Q1_15::max());
  EXPECT_EQ(fx::Q1_15::from_double(-1.0), fx::Q1_15::min());
}

TEST(FixedPoint, DoubleRoundTripIsExactForEveryQ1_15Value) {
  for (std::int32_t r = -32768; r <= 32767; ++r) {
    const auto q = fx::Q1_15::from_raw(static_cast<std::int16_t>(r));
    ASSERT_EQ(fx::Q1_15::from_double(q.to_double()), q);
    ASSERT_EQ(q.to_double(), static_cast<double>(r) / 32768.0);
  }
}

TEST(FixedPoint, FromDoubleMatchesExactRoundingOnRandomValues) {
  std::mt19937_64 rng(7U);
  std::uniform_real_distribution<double> dist(-40000.0, 40000.0);
  for (int i = 0; i < 100000; ++i) {
    const double v = dist(rng);
    const double s = v * 65536.0;  // exact: power-of-two scaling
    const double rounded = std::round(s);  // std::round is ties-away
    const double clamped = std::fmin(std::fmax(rounded, -2147483648.0), 2147483647.0);
    ASSERT_EQ(fx::Q16_16::from_double(v).raw, static_cast<std::int32_t>(clamped)) << v;
  }
}

TEST(FixedPoint, ConvertBetweenFormatsRoundsAndSaturates) {
  const auto one_q16 = fx::Q16_16::from_int(1);
  EXPECT_EQ(fx::convert<fx::Q1_15>(one_q16), fx::Q1_15::max());
  EXPECT_EQ(fx::convert<fx::Q1_31>(fx::Q16_16::from_double(0.25)).raw, 1 << 29);
  EXPECT_EQ(fx::convert<fx::Q16_16>(fx::Q1_31::from_raw(1 << 13)).raw, 0);  // 0.25 ulp -> 0
  EXPECT_EQ(fx::convert<fx::Q16_16>(fx::Q1_31::from_raw(1 << 14)).raw, 1);  // 0.5 ulp: tie, away from zero
  EXPECT_EQ(fx::convert<fx::Q16_16>(fx::Q1_31::from_raw(-(1 << 14))).raw, -1);
  EXPECT_EQ(fx::convert<fx::Q16_16>(fx::Q1_31::from_raw(1 << 15)).raw, 1);
  for (auto r : sweep_values<fx::Q1_15>()) {
    const auto q = fx::Q1_15::from_raw(r);
    ASSERT_EQ(fx::convert<fx::Q1_15>(fx::convert<fx::Q1_31>(q)), q);  // widening is lossless
  }
}

TEST(FixedPoint, ClampMinMax) {
  using Q = fx::Q16_16;
  EXPECT_EQ(fx::clamp(Q::from_int(5), Q::from_int(-1), Q::from_int(2)), Q::from_int(2));
  EXPECT_EQ(fx::clamp(Q::from_int(-5), Q::from_int(-1), Q::from_int(2)), Q::from_int(-1));
  EXPECT_EQ(fx::min_of(Q::from_int(1), Q::from_int(2)), Q::from_int(1));
  EXPECT_EQ(fx::max_of(Q::from_int(1), Q::from_int(2)), Q::from_int(2));
}

TEST(FixedPoint, OperationsAreConstexpr) {
  constexpr auto a = fx::mul_sat(fx::Q16_16::from_int(3), fx::Q16_16::from_double(0.5));
  static_assert(a.raw == 98304, "3 * 0.5 = 1.5");
  SUCCEED();
}

TEST(FixedPoint, FromFloatEqualsFromDoubleOfTheSameValue) {
  std::mt19937 rng(99U);
  std::uniform_int_distribution<std::uint32_t> bits;
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::uint32_t b = bits(rng);
    float f = 0.0F;
    static_assert(sizeof(f) == sizeof(b), "float is 32-bit");
    std::memcpy(&f, &b, sizeof(f));  // every bit pattern: tiny, huge, inf, NaN
    ASSERT_EQ(fx::Q16_16::from_float(f), fx::Q16_16::from_double(static_cast<double>(f))) << f;
    ASSERT_EQ(fx::Q1_15::from_float(f), fx::Q1_15::from_double(static_cast<double>(f))) << f;
    ASSERT_EQ(fx::Q1_31::from_float(f), fx::Q1_31::from_double(static_cast<double>(f))) << f;
    ++checked;
  }
  for (float f : {0.5F / 65536.0F, -0.5F / 65536.0F, 32767.99998F, -32768.0F, 32768.0F, 1.5F / 65536.0F}) {
    ASSERT_EQ(fx::Q16_16::from_float(f), fx::Q16_16::from_double(static_cast<double>(f))) << f;
  }
  EXPECT_EQ(checked, 200000);
}
