// Little-endian field readers for the binary GNSS protocols (private to drivers/src/gnss).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace tt::drivers::gnss::le {

inline std::uint16_t u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (static_cast<std::uint32_t>(p[1]) << 8U));
}
inline std::uint32_t u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8U) |
         (static_cast<std::uint32_t>(p[2]) << 16U) | (static_cast<std::uint32_t>(p[3]) << 24U);
}
inline std::uint64_t u64(const std::uint8_t* p) noexcept {
  return static_cast<std::uint64_t>(u32(p)) | (static_cast<std::uint64_t>(u32(p + 4)) << 32U);
}
inline std::int32_t i32(const std::uint8_t* p) noexcept {
  const std::uint32_t u = u32(p);
  std::int32_t v = 0;
  std::memcpy(&v, &u, sizeof v);  // two's complement reinterpretation without UB
  return v;
}
inline std::int8_t i8(const std::uint8_t* p) noexcept {
  std::int8_t v = 0;
  std::memcpy(&v, p, 1U);
  return v;
}
inline float f32(const std::uint8_t* p) noexcept {
  const std::uint32_t u = u32(p);
  float v = 0.0F;
  std::memcpy(&v, &u, sizeof v);
  return v;
}
inline double f64(const std::uint8_t* p) noexcept {
  const std::uint64_t u = u64(p);
  double v = 0.0;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

}  // namespace tt::drivers::gnss::le
