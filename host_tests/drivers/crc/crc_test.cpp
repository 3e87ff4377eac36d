#include "drivers/crc.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace {
const char kCheck[] = "123456789";
const auto* kBytes = reinterpret_cast<const std::uint8_t*>(kCheck);
}  // namespace

TEST(Crc16Ccitt, StandardCheckValue) {
  // CRC-16/XMODEM (poly 0x1021, init 0): the SBF block CRC.
  EXPECT_EQ(tt::drivers::crc16_ccitt(kBytes, 9U), 0x31C3U);
}

TEST(Crc16Ccitt, IncrementalEqualsOneShot) {
  const std::uint16_t part = tt::drivers::crc16_ccitt(kBytes, 4U);
  EXPECT_EQ(tt::drivers::crc16_ccitt(kBytes + 4, 5U, part), tt::drivers::crc16_ccitt(kBytes, 9U));
}

TEST(Crc16Ccitt, DetectsSingleBitFlip) {
  std::uint8_t buf[9];
  std::memcpy(buf, kBytes, 9U);
  buf[3] ^= 0x10U;
  EXPECT_NE(tt::drivers::crc16_ccitt(buf, 9U), 0x31C3U);
}

TEST(Crc32Ieee, StandardCheckValue) { EXPECT_EQ(tt::drivers::crc32_ieee(kBytes, 9U), 0xCBF43926U); }

TEST(Crc32Ieee, IncrementalEqualsOneShot) {
  const std::uint32_t part = tt::drivers::crc32_ieee(kBytes, 5U);
  EXPECT_EQ(tt::drivers::crc32_ieee(kBytes + 5, 4U, part), 0xCBF43926U);
}

TEST(Crc32Ieee, EmptyInputIsZero) { EXPECT_EQ(tt::drivers::crc32_ieee(kBytes, 0U), 0U); }
