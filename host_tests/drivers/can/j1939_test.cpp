#include "drivers/can/j1939.hpp"

#include <gtest/gtest.h>

namespace j = tt::drivers::j1939;

TEST(J1939, PacksPdu1WithDestination) {
  j::Id id{};
  id.priority = 3U;
  id.pgn = 0xAD00U;
  id.destination = 0x13U;
  id.source = 0x2CU;
  EXPECT_EQ(j::pack(id), 0x0CAD132CU);
}

TEST(J1939, PacksPdu2WithGroupExtension) {
  j::Id id{};
  id.priority = 6U;
  id.pgn = 0xFEF1U;  // CCVS: PDU2, PS is part of the PGN
  id.destination = 0x42U;  // ignored for PDU2
  id.source = 0x00U;
  EXPECT_EQ(j::pack(id), 0x18FEF100U);
}

TEST(J1939, UnpacksBothFormats) {
  const j::Id a = j::unpack(0x0CAC2C13U);
  EXPECT_EQ(a.priority, 3U);
  EXPECT_EQ(a.pgn, 0xAC00U);
  EXPECT_EQ(a.destination, 0x2CU);
  EXPECT_EQ(a.source, 0x13U);
  const j::Id b = j::unpack(0x18FEF1FEU);
  EXPECT_EQ(b.pgn, 0xFEF1U);
  EXPECT_EQ(b.destination, j::kGlobalAddress);
  EXPECT_EQ(b.source, 0xFEU);
}

TEST(J1939, DataPageBitsAndRoundTrip) {
  // EDP/DP bits survive, bits above 28 are ignored on unpack, fields are masked on pack.
  const j::Id d = j::unpack(0xE1ABCDEFU);  // top 3 bits are not part of a 29-bit id
  EXPECT_EQ(d.priority, 0U);
  EXPECT_EQ(d.pgn, 0x1AB00U);
  EXPECT_EQ(d.destination, 0xCDU);
  EXPECT_EQ(d.source, 0xEFU);
  for (std::uint32_t raw : {0x0CAD132CU, 0x18FEF100U, 0x1DFF00AAU, 0x00EA0001U, 0x03FFFFFFU}) {
    EXPECT_EQ(j::pack(j::unpack(raw)), raw) << std::hex << raw;
  }
  j::Id big{};
  big.priority = 9U;  // masked to 3 bits
  big.pgn = 0xFFFFFFU;
  big.source = 0x01U;
  EXPECT_EQ(j::pack(big) & ~j::kIdMask, 0U);
}
