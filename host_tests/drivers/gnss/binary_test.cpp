// UBX and SBF decoders against frames written by the host-only encoder (board/sim), including
// the RTK-fixed SBF epochs that no shared capture holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "drivers/gnss/decode.hpp"
#include "drivers/gnss/geodesy.hpp"
#include "gnss_encoder.hpp"
#include "gnss_test_util.hpp"

namespace tt::drivers::gnss {
namespace {

using board::sim::Bytes;
using test::decode_stream;

GnssFix sample_fix(FixQuality q) { return test::full_fix(q, 50.8671234567, -4.1234567891, 123.4567); }

DecodeStatus decode_ubx_frame(const Bytes& b, Message& m) {
  return decode_ubx(b[2], b[3], b.data() + 6, b.size() - 8U, m);
}

TEST(Ubx, NavPvtQualitiesAndFields) {
  const FixQuality qs[] = {FixQuality::kSingle, FixQuality::kDgnss, FixQuality::kRtkFloat, FixQuality::kRtkFixed};
  for (const FixQuality q : qs) {
    const GnssFix f = sample_fix(q);
    Message m;
    ASSERT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(f, f.time.gps_tow_ms), m), DecodeStatus::kOk);
    EXPECT_EQ(m.kind, MessageKind::kNavPvt);
    EXPECT_EQ(m.fix.quality, q);
    EXPECT_EQ(m.ubx_itow_ms, f.time.gps_tow_ms);
    EXPECT_EQ(m.fix.time.utc_ms_of_day, f.time.utc_ms_of_day);
    EXPECT_EQ(m.fix.time.day, 30U);
    EXPECT_NEAR(m.fix.lat_deg, f.lat_deg, 0.5e-7 + 1e-12);  // NAV-PVT resolution 1e-7 deg
    EXPECT_NEAR(m.fix.lon_deg, f.lon_deg, 0.5e-7 + 1e-12);
    EXPECT_NEAR(m.fix.height_m, f.height_m, 0.5e-3 + 1e-9);
    EXPECT_EQ(m.fix.num_sv, 21U);
    EXPECT_NEAR(static_cast<double>(m.fix.speed_mps), 1.25, 1e-3);
  }
  GnssFix none = sample_fix(FixQuality::kNone);
  none.position_valid = false;
  Message m;
  ASSERT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(none, 1000U), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.quality, FixQuality::kNone);
  EXPECT_FALSE(m.fix.position_valid);
}

TEST(Ubx, HpposllhIsExactToOneNanodegree) {
  GnssFix f = sample_fix(FixQuality::kRtkFixed);
  Message m;
  ASSERT_EQ(decode_ubx_frame(board::sim::ubx_nav_hpposllh(f, 5000U), m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kNavHpposllh);
  EXPECT_NEAR(m.fix.lat_deg, f.lat_deg, 0.5e-9 + 1e-13);
  EXPECT_NEAR(m.fix.lon_deg, f.lon_deg, 0.5e-9 + 1e-13);
  EXPECT_NEAR(m.fix.height_m, f.height_m, 0.5e-4 + 1e-10);
  f.position_valid = false;  // invalidLlh
  ASSERT_EQ(decode_ubx_frame(board::sim::ubx_nav_hpposllh(f, 5000U), m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.position_valid);
}

TEST(Ubx, WrongLengthOutOfRangeAndUnknown) {
  Message m;
  const GnssFix f = sample_fix(FixQuality::kRtkFixed);
  Bytes b = board::sim::ubx_nav_pvt(f, 1000U);
  EXPECT_EQ(decode_ubx(b[2], b[3], b.data() + 6, 91U, m), DecodeStatus::kBadLength);
  ASSERT_EQ(b.size(), 100U);
  std::uint8_t bad[100];
  std::copy(b.begin(), b.end(), bad);
  bad[6 + 31] = 0x7FU;  // lat far beyond 90 deg
  EXPECT_EQ(decode_ubx(bad[2], bad[3], bad + 6, 92U, m), DecodeStatus::kFieldError);
  std::copy(b.begin(), b.end(), bad);
  bad[6 + 6] = 13U;  // month 13
  EXPECT_EQ(decode_ubx(bad[2], bad[3], bad + 6, 92U, m), DecodeStatus::kFieldError);
  EXPECT_EQ(decode_ubx(0x01U, 0x35U, b.data() + 6, 92U, m), DecodeStatus::kUnknown);
}

TEST(Sbf, RtkFixedAndFloatPvtGeodeticAllRevisions) {
  for (std::uint8_t rev = 0U; rev <= 3U; ++rev) {
    for (const FixQuality q : {FixQuality::kRtkFixed, FixQuality::kRtkFloat}) {
      const GnssFix f = sample_fix(q);
      Bytes b = board::sim::sbf_pvt_geodetic(f, rev);
      if (rev == 3U) {
        // A future revision that appends 8 bytes: still decoded with the revision-2 fields.
        const Bytes r2 = board::sim::sbf_pvt_geodetic(f, 2U);
        Bytes body(r2.begin() + 8, r2.end());
        body.insert(body.end(), 8U, 0xEEU);
        b = board::sim::sbf_block(kSbfIdPvtGeodetic, 3U, body);
      }
      EXPECT_EQ(b.size(), rev == 0U || rev == 1U ? 88U : (rev == 2U ? 96U : 104U));
      Message m;
      ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk) << int(rev);
      EXPECT_EQ(m.kind, MessageKind::kPvtGeodetic);
      EXPECT_EQ(m.sbf_revision, rev);
      EXPECT_EQ(m.fix.quality, q);
      EXPECT_DOUBLE_EQ(m.fix.lat_deg, f.lat_deg);  // float64 radians round trip
      EXPECT_DOUBLE_EQ(m.fix.lon_deg, f.lon_deg);
      EXPECT_DOUBLE_EQ(m.fix.height_m, f.height_m);
      EXPECT_NEAR(m.fix.height_msl_m, f.height_msl_m, 1e-4);  // float32 undulation
      EXPECT_EQ(m.fix.time.gps_week, 2373U);
      EXPECT_EQ(m.fix.time.gps_tow_ms, f.time.gps_tow_ms);
      EXPECT_EQ(m.fix.accuracy_valid, rev >= 2U) << "HAccuracy/VAccuracy exist from revision 2";
      EXPECT_NEAR(static_cast<double>(m.fix.speed_mps), 1.25, 1e-5);
    }
  }
}

TEST(Sbf, RtkFixedPvtCartesian) {
  const GnssFix f = sample_fix(FixQuality::kRtkFixed);
  const Bytes b = board::sim::sbf_pvt_cartesian(f, 2U);
  Message m;
  ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kPvtCartesian);
  EXPECT_EQ(m.fix.quality, FixQuality::kRtkFixed);
  EXPECT_NEAR(m.fix.lat_deg, f.lat_deg, 1e-11);  // closed-form ECEF inverse: < 1 mm
  EXPECT_NEAR(m.fix.lon_deg, f.lon_deg, 1e-12);
  EXPECT_NEAR(m.fix.height_m, f.height_m, 1e-6);
  EXPECT_NEAR(static_cast<double>(m.fix.speed_mps), 1.25, 1e-4);
}

TEST(Sbf, ModesErrorsAndDoNotUseValues) {
  const GnssFix f = sample_fix(FixQuality::kRtkFixed);
  Message m;
  const int modes[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 10};
  const FixQuality want[] = {FixQuality::kNone,     FixQuality::kSingle,   FixQuality::kDgnss,    FixQuality::kSingle,
                             FixQuality::kRtkFixed, FixQuality::kRtkFloat, FixQuality::kDgnss,    FixQuality::kRtkFixed,
                             FixQuality::kRtkFloat, FixQuality::kDgnss};
  for (std::size_t i = 0; i < 10U; ++i) {
    const Bytes b = board::sim::sbf_pvt_geodetic(f, 2U, modes[i]);
    ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk);
    EXPECT_EQ(m.fix.quality, want[i]) << modes[i];
    EXPECT_EQ(m.fix.position_valid, want[i] != FixQuality::kNone);
  }
  // Error code set: no PVT, whatever the mode says.
  Bytes b = board::sim::sbf_pvt_geodetic(f, 2U, 4, 1U);
  ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.quality, FixQuality::kNone);
  EXPECT_FALSE(m.fix.position_valid);
  // Mode 0 writes do-not-use coordinates; forcing a PVT mode on them is a field error.
  GnssFix absent = f;
  absent.position_valid = false;
  b = board::sim::sbf_pvt_geodetic(absent, 2U, 0);
  ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.position_valid);
  b[14] = 4U;
  EXPECT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kFieldError);
  // Do-not-use accuracy (65535) and undulation: those fields are invalid, the fix is not.
  GnssFix no_acc = f;
  no_acc.accuracy_valid = false;
  no_acc.msl_valid = false;
  b = board::sim::sbf_pvt_geodetic(no_acc, 2U);
  ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.position_valid);
  EXPECT_FALSE(m.fix.accuracy_valid);
  EXPECT_FALSE(m.fix.msl_valid);
  // 2-D mode bit: no height.
  b = board::sim::sbf_pvt_geodetic(f, 2U, 0x41);
  ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.position_valid);
  EXPECT_FALSE(m.fix.height_valid);
}

TEST(Sbf, LengthShorterThanItsRevisionIsABadLength) {
  const GnssFix f = sample_fix(FixQuality::kRtkFixed);
  const Bytes rev2 = board::sim::sbf_pvt_geodetic(f, 2U);
  // Revision 2 ID on a revision-1-sized (88 byte) block.
  Bytes body(rev2.begin() + 8, rev2.begin() + 88);
  const Bytes b = board::sim::sbf_block(kSbfIdPvtGeodetic, 2U, body);
  ASSERT_EQ(b.size(), 88U);
  Message m;
  EXPECT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kBadLength);
  const auto d = decode_stream(b);
  EXPECT_TRUE(d.messages.empty());
  EXPECT_EQ(d.stats.sbf.bad_length, 1U);
}

TEST(Sbf, LatitudeOutOfRangeIsAFieldError) {
  GnssFix f = sample_fix(FixQuality::kRtkFixed);
  f.lat_deg = 95.0;
  const Bytes b = board::sim::sbf_pvt_geodetic(f, 2U);
  Message m;
  EXPECT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kFieldError);
}

// A frame that passes its checksum but carries an impossible velocity or course is rejected as a
// field error (counted by the driver), never published as a fix: a corrupt receiver must not steer.
TEST(Ubx, ImpossibleSpeedOrCourseIsAFieldError) {
  Message m;
  GnssFix f = sample_fix(FixQuality::kRtkFixed);
  f.course_deg = 359.5F;
  ASSERT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(f, 1000U), m), DecodeStatus::kOk);
  EXPECT_NEAR(static_cast<double>(m.fix.course_deg), 359.5, 1e-4);
  f.course_deg = 400.0F;
  EXPECT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(f, 1000U), m), DecodeStatus::kFieldError);
  f.course_deg = -10.0F;
  EXPECT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(f, 1000U), m), DecodeStatus::kFieldError);
  f = sample_fix(FixQuality::kRtkFixed);
  f.speed_mps = 600.0F;
  EXPECT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(f, 1000U), m), DecodeStatus::kFieldError);
  f.speed_mps = 499.0F;
  EXPECT_EQ(decode_ubx_frame(board::sim::ubx_nav_pvt(f, 1000U), m), DecodeStatus::kOk);
}

TEST(Sbf, ImpossibleSpeedOrCourseIsAFieldError) {
  Message m;
  for (const bool geodetic : {true, false}) {
    GnssFix f = sample_fix(FixQuality::kRtkFixed);
    const auto block = [&](const GnssFix& x) {
      return geodetic ? board::sim::sbf_pvt_geodetic(x, 2U) : board::sim::sbf_pvt_cartesian(x, 2U);
    };
    Bytes b = block(f);
    ASSERT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kOk) << geodetic;
    f.course_deg = 361.0F;
    b = block(f);
    EXPECT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kFieldError) << geodetic;
    f = sample_fix(FixQuality::kRtkFixed);
    f.speed_mps = 1.0e20F;  // squares overflow a float without the check
    b = block(f);
    EXPECT_EQ(decode_sbf(b.data(), b.size(), m), DecodeStatus::kFieldError) << geodetic;
  }
}

}  // namespace
}  // namespace tt::drivers::gnss
