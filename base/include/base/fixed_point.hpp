// Saturating fixed-point arithmetic (Q formats) for the low-level loops and sensor scaling.
//
// Every operation is defined for every input: results saturate at the representable range,
// rounding is round-to-nearest with ties away from zero, division by zero saturates towards
// the sign of the dividend (0/0 gives 0). No operation shifts a negative value or overflows a
// signed type, so results are bit-exact on every target and free of undefined or
// implementation-defined behaviour (see MISRA-notes.md, "Fixed-point policy").
//
//   using Q16_16 = Fixed<std::int32_t, 16>;   range [-32768, 32768), step 2^-16
//   using Q1_15  = Fixed<std::int16_t, 15>;   range [-1, 1), step 2^-15
//   using Q1_31  = Fixed<std::int32_t, 31>;   range [-1, 1), step 2^-31
#pragma once

#include <cstdint>
#include <limits>

namespace tt::fx {

namespace detail {

template <typename Rep>
struct Wide;
template <>
struct Wide<std::int16_t> {
  using type = std::int32_t;
};
template <>
struct Wide<std::int32_t> {
  using type = std::int64_t;
};

/// Clamp a 64-bit value into the range of Rep.
template <typename Rep>
constexpr Rep saturate(std::int64_t v) noexcept {
  constexpr std::int64_t lo = std::numeric_limits<Rep>::min();
  constexpr std::int64_t hi = std::numeric_limits<Rep>::max();
  return static_cast<Rep>(v < lo ? lo : (v > hi ? hi : v));
}

/// Magnitude of a 64-bit value as unsigned (defined for INT64_MIN too).
constexpr std::uint64_t magnitude(std::int64_t v) noexcept {
  return v < 0 ? (~static_cast<std::uint64_t>(v) + 1U) : static_cast<std::uint64_t>(v);
}

/// Signed value from sign and magnitude, saturated to int64 (magnitude <= 2^63 expected).
constexpr std::int64_t from_magnitude(bool negative, std::uint64_t mag) noexcept {
  constexpr std::uint64_t kMaxPos = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (!negative) {
    return mag > kMaxPos ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(mag);
  }
  if (mag > kMaxPos) {
    return std::numeric_limits<std::int64_t>::min();
  }
  return -static_cast<std::int64_t>(mag);
}

/// v / 2^shift rounded to nearest, ties away from zero; shift in [0, 62].
constexpr std::int64_t round_shift_right(std::int64_t v, unsigned shift) noexcept {
  if (shift == 0U) {
    return v;
  }
  const std::uint64_t mag = magnitude(v);
  const std::uint64_t half = std::uint64_t{1} << (shift - 1U);
  const std::uint64_t q = (mag >> shift) + (((mag & ((std::uint64_t{1} << shift) - 1U)) >= half) ? 1U : 0U);
  return from_magnitude(v < 0, q);
}

/// num / den rounded to nearest, ties away from zero. den != 0, |num| < 2^63.
constexpr std::int64_t round_div(std::int64_t num, std::int64_t den) noexcept {
  const std::uint64_t n = magnitude(num);
  const std::uint64_t d = magnitude(den);
  std::uint64_t q = n / d;
  const std::uint64_t r = n % d;
  if (r >= d - r) {  // 2r >= d without overflow
    ++q;
  }
  return from_magnitude((num < 0) != (den < 0), q);
}

}  // namespace detail

/// A Q-format number: value = raw / 2^Frac, stored in Rep (int16_t or int32_t).
template <typename Rep, int Frac>
struct Fixed {
  static_assert(std::numeric_limits<Rep>::is_signed, "signed storage only");
  static_assert(Frac >= 0 && Frac < std::numeric_limits<Rep>::digits + 1, "bad fraction width");
  using rep = Rep;
  using wide = typename detail::Wide<Rep>::type;
  static constexpr int kFrac = Frac;
  static constexpr std::int64_t kOne = std::int64_t{1} << Frac;

  Rep raw{0};

  static constexpr Fixed from_raw(Rep r) noexcept { return Fixed{r}; }
  static constexpr Fixed max() noexcept { return Fixed{std::numeric_limits<Rep>::max()}; }
  static constexpr Fixed min() noexcept { return Fixed{std::numeric_limits<Rep>::min()}; }
  static constexpr Fixed zero() noexcept { return Fixed{0}; }

  /// Round to nearest (ties away from zero), saturate; NaN maps to 0.
  static constexpr Fixed from_double(double v) noexcept {
    if (!(v == v)) {  // NaN
      return Fixed{0};
    }
    const double scaled = v * static_cast<double>(kOne);
    constexpr double lo = static_cast<double>(std::numeric_limits<Rep>::min());
    constexpr double hi = static_cast<double>(std::numeric_limits<Rep>::max());
    if (scaled <= lo) {
      return min();
    }
    if (scaled >= hi) {
      return max();
    }
    // |scaled| < 2^31 here, so the int64 conversion is exact and defined.
    const double a = scaled < 0.0 ? -scaled : scaled;
    auto t = static_cast<std::int64_t>(a);          // truncation
    if (a - static_cast<double>(t) >= 0.5) {
      ++t;
    }
    return Fixed{detail::saturate<Rep>(scaled < 0.0 ? -t : t)};
  }
  /// Same result as from_double(double(v)), computed in single precision only (no soft double
  /// on a single-precision FPU): the scaling by 2^Frac is exact in float, and every float of
  /// magnitude below 2^31 converts to int32 exactly after truncation.
  static constexpr Fixed from_float(float v) noexcept {
    if (!(v == v)) {  // NaN
      return Fixed{0};
    }
    const float scaled = v * static_cast<float>(kOne);
    constexpr float lo = static_cast<float>(std::numeric_limits<Rep>::min());  // exact: -2^k
    if (scaled <= lo) {
      return min();
    }
    if (scaled >= -lo) {  // >= 2^k, above max()
      return max();
    }
    const float a = scaled < 0.0F ? -scaled : scaled;  // < 2^31
    auto t = static_cast<std::int32_t>(a);               // truncation, exact integer part
    if (a - static_cast<float>(t) >= 0.5F) {             // exact: a < 2^24 or a is an integer
      ++t;
    }
    const std::int64_t r = scaled < 0.0F ? -static_cast<std::int64_t>(t) : static_cast<std::int64_t>(t);
    return Fixed{detail::saturate<Rep>(r)};
  }
  /// Integer value (saturated).
  static constexpr Fixed from_int(std::int32_t v) noexcept {
    return Fixed{detail::saturate<Rep>(static_cast<std::int64_t>(v) * kOne)};
  }

  /// Exact for every representable value.
  constexpr double to_double() const noexcept { return static_cast<double>(raw) / static_cast<double>(kOne); }
  /// Nearest float (round-to-nearest-even of the exact value).
  constexpr float to_float() const noexcept { return static_cast<float>(to_double()); }

  friend constexpr bool operator==(Fixed a, Fixed b) noexcept { return a.raw == b.raw; }
  friend constexpr bool operator!=(Fixed a, Fixed b) noexcept { return a.raw != b.raw; }
  friend constexpr bool operator<(Fixed a, Fixed b) noexcept { return a.raw < b.raw; }
  friend constexpr bool operator<=(Fixed a, Fixed b) noexcept { return a.raw <= b.raw; }
  friend constexpr bool operator>(Fixed a, Fixed b) noexcept { return a.raw > b.raw; }
  friend constexpr bool operator>=(Fixed a, Fixed b) noexcept { return a.raw >= b.raw; }
};

using Q16_16 = Fixed<std::int32_t, 16>;
using Q1_15 = Fixed<std::int16_t, 15>;
using Q1_31 = Fixed<std::int32_t, 31>;

template <typename F>
constexpr F add_sat(F a, F b) noexcept {
  return F::from_raw(detail::saturate<typename F::rep>(static_cast<std::int64_t>(a.raw) + b.raw));
}

template <typename F>
constexpr F sub_sat(F a, F b) noexcept {
  return F::from_raw(detail::saturate<typename F::rep>(static_cast<std::int64_t>(a.raw) - b.raw));
}

template <typename F>
constexpr F neg_sat(F a) noexcept {
  return F::from_raw(detail::saturate<typename F::rep>(-static_cast<std::int64_t>(a.raw)));
}

template <typename F>
constexpr F abs_sat(F a) noexcept {
  return a.raw < 0 ? neg_sat(a) : a;
}

/// a * b, rounded to nearest (ties away from zero), saturated.
template <typename F>
constexpr F mul_sat(F a, F b) noexcept {
  const std::int64_t p = static_cast<std::int64_t>(a.raw) * static_cast<std::int64_t>(b.raw);  // |p| <= 2^62
  return F::from_raw(detail::saturate<typename F::rep>(detail::round_shift_right(p, static_cast<unsigned>(F::kFrac))));
}

/// a / b, rounded to nearest (ties away from zero), saturated. b == 0 saturates towards the
/// sign of a; 0 / 0 is 0.
template <typename F>
constexpr F div_sat(F a, F b) noexcept {
  if (b.raw == 0) {
    return a.raw > 0 ? F::max() : (a.raw < 0 ? F::min() : F::zero());
  }
  // |a.raw| * 2^Frac <= 2^31 * 2^31 = 2^62: fits.
  const std::int64_t num = static_cast<std::int64_t>(a.raw) * F::kOne;
  return F::from_raw(detail::saturate<typename F::rep>(detail::round_div(num, b.raw)));
}

/// a * 2^n, saturated (n in [0, 31]).
template <typename F>
constexpr F shl_sat(F a, unsigned n) noexcept {
  if (n > 31U) {
    n = 31U;
  }
  const std::uint64_t mag = detail::magnitude(a.raw);  // <= 2^31
  const std::int64_t v = detail::from_magnitude(a.raw < 0, mag << n);
  return F::from_raw(detail::saturate<typename F::rep>(v));
}

/// a / 2^n, rounded to nearest (ties away from zero), n in [0, 62].
template <typename F>
constexpr F shr_round(F a, unsigned n) noexcept {
  if (n > 62U) {
    n = 62U;
  }
  return F::from_raw(detail::saturate<typename F::rep>(detail::round_shift_right(a.raw, n)));
}

/// Convert between Q formats with rounding and saturation.
template <typename To, typename From>
constexpr To convert(From a) noexcept {
  if constexpr (To::kFrac >= From::kFrac) {
    constexpr unsigned up = static_cast<unsigned>(To::kFrac - From::kFrac);
    const std::int64_t v = detail::from_magnitude(a.raw < 0, detail::magnitude(a.raw) << up);  // <= 2^62
    return To::from_raw(detail::saturate<typename To::rep>(v));
  } else {
    constexpr unsigned down = static_cast<unsigned>(From::kFrac - To::kFrac);
    return To::from_raw(detail::saturate<typename To::rep>(detail::round_shift_right(a.raw, down)));
  }
}

template <typename F>
constexpr F clamp(F v, F lo, F hi) noexcept {
  return v < lo ? lo : (v > hi ? hi : v);
}

template <typename F>
constexpr F min_of(F a, F b) noexcept {
  return a < b ? a : b;
}

template <typename F>
constexpr F max_of(F a, F b) noexcept {
  return a > b ? a : b;
}

}  // namespace tt::fx
