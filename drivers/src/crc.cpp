#include "drivers/crc.hpp"

#include <array>

namespace tt::drivers {
namespace {

constexpr std::array<std::uint16_t, 256> make_crc16_table() {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0U; i < 256U; ++i) {
    std::uint32_t c = i << 8U;
    for (unsigned b = 0U; b < 8U; ++b) {
      c = ((c & 0x8000U) != 0U) ? ((c << 1U) ^ 0x1021U) : (c << 1U);
    }
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFU);
  }
  return t;
}

constexpr std::array<std::uint32_t, 256> make_crc32_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0U; i < 256U; ++i) {
    std::uint32_t c = i;
    for (unsigned b = 0U; b < 8U; ++b) {
      c = ((c & 1U) != 0U) ? (0xEDB88320U ^ (c >> 1U)) : (c >> 1U);
    }
    t[i] = c;
  }
  return t;
}

constexpr std::array<std::uint16_t, 256> kCrc16 = make_crc16_table();
constexpr std::array<std::uint32_t, 256> kCrc32 = make_crc32_table();

}  // namespace

std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t len, std::uint16_t crc) noexcept {
  for (std::size_t i = 0U; i < len; ++i) {
    const auto idx = static_cast<std::uint8_t>((crc >> 8U) ^ data[i]);
    crc = static_cast<std::uint16_t>((crc << 8U) ^ kCrc16[idx]);
  }
  return crc;
}

std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t len, std::uint32_t crc) noexcept {
  crc = ~crc;
  for (std::size_t i = 0U; i < len; ++i) {
    crc = kCrc32[(crc ^ data[i]) & 0xFFU] ^ (crc >> 8U);
  }
  return ~crc;
}

}  // namespace tt::drivers
