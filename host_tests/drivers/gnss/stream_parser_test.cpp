// Stream demultiplexer: mixed protocols, resynchronisation, and the negative cases (corrupt
// checksums, truncated and overlong sentences, wrong binary lengths, unknown messages, garbage,
// random noise). Every fault is counted, never yields a message, and the next good frame is
// decoded.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "drivers/gnss/stream_parser.hpp"
#include "gnss_encoder.hpp"
#include "gnss_test_util.hpp"

namespace tt::drivers::gnss {
namespace {

using board::sim::Bytes;
using test::count_kind;
using test::decode_stream;
using test::to_bytes;

const std::string kGga = "$GNGGA,133859.90,4134.50180209,N,09345.03586633,W,4,19,0.7,280.828,M,-31.442,M,5.9,0002*63\r\n";
const std::string kHdt = "$GPHDT,274.07,T*03\r\n";

GnssFix fix_rtk() { return test::full_fix(FixQuality::kRtkFixed, 47.1290927, 15.2120432, 869.218); }

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

TEST(StreamParser, MixedProtocolsInOneStream) {
  const GnssFix f = fix_rtk();
  const Bytes s = cat({to_bytes(kGga), board::sim::ubx_nav_pvt(f, f.time.gps_tow_ms), board::sim::sbf_pvt_geodetic(f),
                       to_bytes(kHdt), board::sim::ubx_nav_hpposllh(f, f.time.gps_tow_ms),
                       board::sim::sbf_pvt_cartesian(f)});
  const auto d = decode_stream(s);
  ASSERT_EQ(d.messages.size(), 6U);
  EXPECT_EQ(d.messages[0].kind, MessageKind::kGga);
  EXPECT_EQ(d.messages[1].kind, MessageKind::kNavPvt);
  EXPECT_EQ(d.messages[2].kind, MessageKind::kPvtGeodetic);
  EXPECT_EQ(d.messages[3].kind, MessageKind::kHdt);
  EXPECT_EQ(d.messages[4].kind, MessageKind::kNavHpposllh);
  EXPECT_EQ(d.messages[5].kind, MessageKind::kPvtCartesian);
  EXPECT_EQ(d.stats.faults(), 0U);
  EXPECT_EQ(d.stats.garbage_bytes, 0U);
  EXPECT_EQ(d.stats.nmea.decoded, 2U);
  EXPECT_EQ(d.stats.ubx.decoded, 2U);
  EXPECT_EQ(d.stats.sbf.decoded, 2U);
}

TEST(StreamParser, CorruptChecksumsAreCountedAndTheNextFrameDecodes) {
  const GnssFix f = fix_rtk();
  std::string bad_nmea = kGga;
  bad_nmea[20] = bad_nmea[20] == '5' ? '6' : '5';
  Bytes bad_ubx = board::sim::ubx_nav_pvt(f, 1000U);
  bad_ubx[30] ^= 0x01U;
  Bytes bad_sbf = board::sim::sbf_pvt_geodetic(f);
  bad_sbf[20] ^= 0x80U;
  const Bytes s = cat({to_bytes(bad_nmea), to_bytes(kHdt), bad_ubx, to_bytes(kHdt), bad_sbf, to_bytes(kHdt)});
  const auto d = decode_stream(s);
  EXPECT_EQ(d.stats.nmea.checksum_errors, 1U);
  EXPECT_EQ(d.stats.ubx.checksum_errors, 1U);
  EXPECT_EQ(d.stats.sbf.checksum_errors, 1U);
  ASSERT_EQ(d.messages.size(), 3U);
  for (const Message& m : d.messages) {
    EXPECT_EQ(m.kind, MessageKind::kHdt);  // never a fix from a corrupt frame
  }
}

TEST(StreamParser, TruncatedSentenceFollowedByAGoodOne) {
  const std::string cut = kGga.substr(0, 40);
  const auto d = decode_stream(to_bytes(cut + kGga));
  EXPECT_EQ(d.stats.nmea.truncated, 1U);
  ASSERT_EQ(d.messages.size(), 1U);
  EXPECT_EQ(d.messages[0].kind, MessageKind::kGga);
  // Cut short by binary data.
  const GnssFix f = fix_rtk();
  const auto d2 = decode_stream(cat({to_bytes(cut), board::sim::ubx_nav_pvt(f, 1000U)}));
  EXPECT_EQ(d2.stats.nmea.truncated, 1U);
  ASSERT_EQ(d2.messages.size(), 1U);
  EXPECT_EQ(d2.messages[0].kind, MessageKind::kNavPvt);
}

TEST(StreamParser, OverlongSentenceIsDroppedAndCounted) {
  std::string longer = "$GPGGA,";
  longer += std::string(200, '1');
  longer += "*00\r\n";
  const auto d = decode_stream(to_bytes(longer + kHdt));
  EXPECT_GE(d.stats.nmea.overlong, 1U);
  EXPECT_EQ(d.stats.nmea.checksum_errors + d.stats.nmea.field_errors, 0U);
  ASSERT_EQ(d.messages.size(), 1U);
  EXPECT_EQ(d.messages[0].kind, MessageKind::kHdt);
}

TEST(StreamParser, WrongLengthsInBinaryFrames) {
  const GnssFix f = fix_rtk();
  Bytes ubx = board::sim::ubx_nav_pvt(f, 1000U);
  ubx[4] = 91U;  // NAV-PVT must be 92
  Bytes ubx_huge = board::sim::ubx_nav_pvt(f, 1000U);
  ubx_huge[5] = 0xFFU;  // 65k payload: beyond any frame the ring holds
  Bytes sbf = board::sim::sbf_pvt_geodetic(f);
  sbf[6] = 94U;  // not a multiple of 4
  Bytes sbf_short = board::sim::sbf_pvt_geodetic(f);
  sbf_short[6] = 4U;  // shorter than the header
  const Bytes s = cat({ubx, to_bytes(kHdt), ubx_huge, to_bytes(kHdt), sbf, to_bytes(kHdt), sbf_short, to_bytes(kHdt)});
  const auto d = decode_stream(s);
  EXPECT_EQ(d.stats.ubx.bad_length, 2U);
  EXPECT_EQ(d.stats.sbf.bad_length, 2U);
  EXPECT_EQ(count_kind(d, MessageKind::kHdt), 4U);
  EXPECT_EQ(count_kind(d, MessageKind::kNavPvt) + count_kind(d, MessageKind::kPvtGeodetic), 0U);
}

TEST(StreamParser, UnknownMessagesAreCountedNotFaults) {
  const Bytes ubx_other = board::sim::ubx_frame(0x01U, 0x35U, Bytes(20, 0x11U));  // NAV-SAT
  const Bytes sbf_other = board::sim::sbf_block(4027U, 1U, Bytes(40, 0x22U));     // MeasEpoch
  const std::string zda = "$GPZDA,193913.00,07,09,2018,00,00*63\r\n";
  const auto d = decode_stream(cat({ubx_other, sbf_other, to_bytes(zda), to_bytes(kHdt)}));
  EXPECT_EQ(d.stats.ubx.unknown, 1U);
  EXPECT_EQ(d.stats.sbf.unknown, 1U);
  EXPECT_EQ(d.stats.nmea.unknown, 1U);
  EXPECT_EQ(d.stats.faults(), 0U);
  ASSERT_EQ(d.messages.size(), 1U);
}

TEST(StreamParser, GarbageBetweenMessages) {
  const GnssFix f = fix_rtk();
  const Bytes junk = {0x00U, 0xFFU, 0x24U, 0x01U, 0xB5U, 0x00U, 0x24U, 0x40U, 0x01U, 0x02U, 0x03U, 0x04U,
                      0x05U, 0x06U, 0x07U, 0x08U, 0x0DU, 0x0AU, 'x', 'y'};
  const Bytes s = cat({junk, to_bytes(kGga), junk, board::sim::ubx_nav_pvt(f, 1000U), junk,
                       board::sim::sbf_pvt_geodetic(f), junk});
  const auto d = decode_stream(s);
  ASSERT_EQ(d.messages.size(), 3U);
  EXPECT_GT(d.stats.garbage_bytes, 0U);
  // A frame hidden behind a false SBF header (length field claims more bytes) is still found.
  Bytes fake = {0x24U, 0x40U, 0x00U, 0x00U, 0xA7U, 0x0FU, 0x00U, 0x01U};  // "PVTGeodetic" len 256
  const auto d2 = decode_stream(cat({fake, board::sim::sbf_pvt_geodetic(f), Bytes(300, 0x00U)}));
  EXPECT_EQ(count_kind(d2, MessageKind::kPvtGeodetic), 1U);
}

TEST(StreamParser, RandomNoiseNeverYieldsAFixAndRecovers) {
  std::mt19937 rng(12345U);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes noise(200000U);
  for (auto& b : noise) {
    b = static_cast<std::uint8_t>(byte(rng));
  }
  const auto d = decode_stream(noise, 97U);
  // Random bytes pass an 8- or 16-bit check and a range check only rarely; those few (if any)
  // must still be well-formed frames. None may come from a corrupt one.
  for (const Message& m : d.messages) {
    if (m.fix.position_valid) {
      EXPECT_LE(std::abs(m.fix.lat_deg), 90.0);
      EXPECT_LE(std::abs(m.fix.lon_deg), 180.0);
    }
  }
  EXPECT_LT(d.messages.size(), 5U);
  EXPECT_GT(d.stats.garbage_bytes, 100000U);
  const GnssStats& s = d.stats;
  EXPECT_GT(s.ubx.checksum_errors + s.ubx.bad_length + s.sbf.bad_length + s.sbf.checksum_errors + s.nmea.truncated,
            100U);
  // After the noise, a clean frame decodes.
  const GnssFix f = fix_rtk();
  const Bytes tail = cat({noise, to_bytes("\r\n"), to_bytes(kGga), board::sim::sbf_pvt_geodetic(f)});
  const auto d2 = decode_stream(tail, 97U);
  ASSERT_GE(d2.messages.size(), 2U);
  EXPECT_EQ(d2.messages[d2.messages.size() - 2U].kind, MessageKind::kGga);
  EXPECT_EQ(d2.messages.back().kind, MessageKind::kPvtGeodetic);
}

TEST(StreamParser, NoHeapUse) {
  const GnssFix f = fix_rtk();
  const Bytes s = cat({to_bytes(kGga), board::sim::ubx_nav_pvt(f, 1000U), board::sim::sbf_pvt_geodetic(f),
                       Bytes(50, 0x55U), to_bytes(kHdt)});
  static GnssRing ring;
  StreamParser parser;
  std::size_t n = 0U;
  {
    tt::test::AllocGuard guard;
    const std::size_t pushed = ring.push(s.data(), s.size());
    Message m;
    while (parser.next(ring, m) == ParseStatus::kMessage) {
      ++n;
    }
    EXPECT_EQ(pushed, s.size());
    EXPECT_EQ(guard.allocations(), 0U);
  }
  EXPECT_EQ(n, 4U);
}

}  // namespace
}  // namespace tt::drivers::gnss
