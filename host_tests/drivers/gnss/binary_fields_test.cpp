// Field-by-field validity of the binary decoders: every range check of UBX NAV-PVT /
// NAV-HPPOSLLH and SBF PVTGeodetic / PVTCartesian, each validity flag and do-not-use value, and
// the ECEF / geodetic guards. Each case starts from a good frame written by the host-only encoder
// (board/sim) and patches one field in place: the decoders see a frame whose checksum the stream
// parser would have accepted, so only the field checks stand between it and a published fix.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "drivers/gnss/decode.hpp"
#include "drivers/gnss/geodesy.hpp"
#include "gnss_encoder.hpp"
#include "gnss_test_util.hpp"

namespace tt::drivers::gnss {
namespace {

using board::sim::Bytes;

GnssFix sample_fix() { return test::full_fix(FixQuality::kRtkFixed, 50.8671234567, -4.1234567891, 123.4567); }

/// Write the n low bytes of v little-endian at b[off..off+n) (bounds-checked: a bad offset is a
/// test failure, not a write past the frame).
void put_le(Bytes& b, std::size_t off, std::uint64_t v, std::size_t n) {
  if (off > b.size() || n > b.size() - off) {
    ADD_FAILURE() << "patch at " << off << " of " << n << " bytes outside a " << b.size() << "-byte frame";
    return;
  }
  for (std::size_t i = 0U; i < n; ++i) {
    b.at(off + i) = static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU);
  }
}
void put_u16(Bytes& b, std::size_t off, std::uint16_t v) { put_le(b, off, v, 2U); }
void put_u32(Bytes& b, std::size_t off, std::uint32_t v) { put_le(b, off, v, 4U); }
void put_i32(Bytes& b, std::size_t off, std::int32_t v) { put_u32(b, off, static_cast<std::uint32_t>(v)); }
void put_f32(Bytes& b, std::size_t off, float v) {
  std::uint32_t u = 0U;
  std::memcpy(&u, &v, sizeof u);
  put_u32(b, off, u);
}
void put_f64(Bytes& b, std::size_t off, double v) {
  std::uint64_t u = 0U;
  std::memcpy(&u, &v, sizeof u);
  put_le(b, off, u, 8U);
}

// ---- UBX: the payload starts 6 bytes into the frame ----

constexpr std::size_t kUbxHeader = 6U;

Bytes nav_pvt_payload() {
  const GnssFix f = sample_fix();
  const Bytes frame = board::sim::ubx_nav_pvt(f, f.time.gps_tow_ms);
  return Bytes(frame.begin() + kUbxHeader, frame.end() - 2);
}
Bytes hpposllh_payload() {
  const GnssFix f = sample_fix();
  const Bytes frame = board::sim::ubx_nav_hpposllh(f, 5000U);
  return Bytes(frame.begin() + kUbxHeader, frame.end() - 2);
}
DecodeStatus pvt(const Bytes& p, Message& m) { return decode_ubx(kUbxClassNav, kUbxIdNavPvt, p.data(), p.size(), m); }
DecodeStatus hp(const Bytes& p, Message& m) {
  return decode_ubx(kUbxClassNav, kUbxIdNavHpposllh, p.data(), p.size(), m);
}

struct PvtPatch {
  const char* what;
  void (*apply)(Bytes&);
};

TEST(UbxFields, EveryOutOfRangeNavPvtFieldIsAFieldErrorAndLeavesTheOutputAlone) {
  const PvtPatch cases[] = {
      {"iTOW one week", [](Bytes& p) { put_u32(p, 0U, 604800000U); }},
      {"year 1998", [](Bytes& p) { put_u16(p, 4U, 1998U); }},
      {"year 2100", [](Bytes& p) { put_u16(p, 4U, 2100U); }},
      {"month 0", [](Bytes& p) { p[6] = 0U; }},
      {"day 0", [](Bytes& p) { p[7] = 0U; }},
      {"day 32", [](Bytes& p) { p[7] = 32U; }},
      {"hour 24", [](Bytes& p) { p[8] = 24U; }},
      {"minute 60", [](Bytes& p) { p[9] = 60U; }},
      {"second 61", [](Bytes& p) { p[10] = 61U; }},
      {"nano -1e9-1", [](Bytes& p) { put_i32(p, 16U, -1000000001); }},
      {"nano 1e9+1", [](Bytes& p) { put_i32(p, 16U, 1000000001); }},
      {"fixType 6", [](Bytes& p) { p[20] = 6U; }},
      {"lon -180.0000001", [](Bytes& p) { put_i32(p, 24U, -1800000001); }},
      {"lon 180.0000001", [](Bytes& p) { put_i32(p, 24U, 1800000001); }},
      {"lat -90.0000001", [](Bytes& p) { put_i32(p, 28U, -900000001); }},
  };
  for (const PvtPatch& c : cases) {
    Bytes p = nav_pvt_payload();
    Message m;
    ASSERT_EQ(pvt(p, m), DecodeStatus::kOk) << "the unpatched frame decodes";
    c.apply(p);
    Message out;
    out.fix.lat_deg = 12.5;  // a sentinel: a rejected frame must not overwrite the caller's message
    EXPECT_EQ(pvt(p, out), DecodeStatus::kFieldError) << c.what;
    EXPECT_EQ(out.fix.lat_deg, 12.5) << c.what;
  }
}

TEST(UbxFields, DateAndTimeAreOnlyTakenWhenTheirValidBitsAreSet) {
  Bytes p = nav_pvt_payload();
  p[11] = 0x00U;  // neither validDate nor validTime
  p[4] = 0U;      // and garbage in both: not range-checked when not claimed valid
  p[8] = 99U;
  Message m;
  ASSERT_EQ(pvt(p, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.time.date_valid);
  EXPECT_FALSE(m.fix.time.utc_valid);
  EXPECT_TRUE(m.fix.time.gps_tow_valid) << "iTOW is always present";
  EXPECT_TRUE(m.fix.position_valid);
  p = nav_pvt_payload();
  p[11] = 0x02U;  // time only
  ASSERT_EQ(pvt(p, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.time.date_valid);
  EXPECT_TRUE(m.fix.time.utc_valid);
}

TEST(UbxFields, NegativeNanosecondsRoundToTheNearestMillisecondAndWrapTheDay) {
  Bytes p = nav_pvt_payload();
  p[8] = 0U;  // 00:00:00 - 0.6 ms rounds to -1 ms, which is 23:59:59.999 of the same UTC day
  p[9] = 0U;
  p[10] = 0U;
  put_i32(p, 16U, -600000);
  Message m;
  ASSERT_EQ(pvt(p, m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.time.utc_ms_of_day, 86399999U);
  put_i32(p, 16U, -400000);  // -0.4 ms rounds to 0
  ASSERT_EQ(pvt(p, m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.time.utc_ms_of_day, 0U);
}

TEST(UbxFields, FixTypeAndGnssFixOkDecideWhetherThereIsAPosition) {
  struct Case {
    std::uint8_t fix_type;
    std::uint8_t flags;
    bool position;
    bool height;
  };
  const Case cases[] = {
      {0U, 0x81U, false, false},  // no fix, even with gnssFixOK and carrier bits
      {1U, 0x81U, false, false},  // dead reckoning only
      {2U, 0x81U, true, false},   // 2-D: position without a usable height
      {3U, 0x81U, true, true},    // 3-D
      {4U, 0x81U, true, true},    // GNSS + dead reckoning
      {5U, 0x81U, false, false},  // time only
      {3U, 0x80U, false, false},  // 3-D but gnssFixOK clear: not a fix to steer on
  };
  for (const Case& c : cases) {
    Bytes p = nav_pvt_payload();
    p[20] = c.fix_type;
    p[21] = c.flags;
    Message m;
    ASSERT_EQ(pvt(p, m), DecodeStatus::kOk) << int(c.fix_type);
    EXPECT_EQ(m.fix.position_valid, c.position) << int(c.fix_type) << " flags " << int(c.flags);
    EXPECT_EQ(m.fix.height_valid, c.height) << int(c.fix_type);
    EXPECT_EQ(m.fix.quality, c.position ? FixQuality::kRtkFixed : FixQuality::kNone) << int(c.fix_type);
  }
}

TEST(UbxFields, EveryOutOfRangeHpposllhFieldIsAFieldError) {
  const PvtPatch cases[] = {
      {"iTOW one week", [](Bytes& p) { put_u32(p, 4U, 604800000U); }},
      {"lon low", [](Bytes& p) { put_i32(p, 8U, -1800000001); }},
      {"lon high", [](Bytes& p) { put_i32(p, 8U, 1800000001); }},
      {"lat low", [](Bytes& p) { put_i32(p, 12U, -900000001); }},
      {"lat high", [](Bytes& p) { put_i32(p, 12U, 900000001); }},
      {"lonHp -100", [](Bytes& p) { p[24] = static_cast<std::uint8_t>(-100); }},
      {"lonHp 100", [](Bytes& p) { p[24] = 100U; }},
      {"latHp -100", [](Bytes& p) { p[25] = static_cast<std::uint8_t>(-100); }},
      {"latHp 100", [](Bytes& p) { p[25] = 100U; }},
      {"heightHp -10", [](Bytes& p) { p[26] = static_cast<std::uint8_t>(-10); }},
      {"heightHp 10", [](Bytes& p) { p[26] = 10U; }},
      {"hMSLHp -10", [](Bytes& p) { p[27] = static_cast<std::uint8_t>(-10); }},
      {"hMSLHp 10", [](Bytes& p) { p[27] = 10U; }},
  };
  for (const PvtPatch& c : cases) {
    Bytes p = hpposllh_payload();
    Message m;
    ASSERT_EQ(hp(p, m), DecodeStatus::kOk);
    c.apply(p);
    EXPECT_EQ(hp(p, m), DecodeStatus::kFieldError) << c.what;
  }
  Bytes p = hpposllh_payload();
  p[24] = static_cast<std::uint8_t>(-99);  // the extremes are valid
  p[27] = 9U;
  Message m;
  EXPECT_EQ(hp(p, m), DecodeStatus::kOk);
}

// ---- SBF: offsets from the block start (sync) ----

Bytes geodetic_block(std::uint8_t rev = 2U) { return board::sim::sbf_pvt_geodetic(sample_fix(), rev); }
Bytes cartesian_block() { return board::sim::sbf_pvt_cartesian(sample_fix(), 2U); }
DecodeStatus sbf(const Bytes& b, Message& m) { return decode_sbf(b.data(), b.size(), m); }
constexpr float kDnuF = -2.0e10F;
constexpr double kDnu = -2.0e10;

TEST(SbfFields, HeaderLengthAndBlockNumberAreCheckedBeforeAnyField) {
  const Bytes b = geodetic_block();
  Message m;
  EXPECT_EQ(decode_sbf(b.data(), 13U, m), DecodeStatus::kBadLength) << "shorter than the header";
  Bytes other = b;
  put_u16(other, 4U, 4027U);  // MeasEpoch: not decoded here
  EXPECT_EQ(sbf(other, m), DecodeStatus::kUnknown);
  Bytes len = b;
  put_u16(len, 6U, static_cast<std::uint16_t>(b.size() + 8U));  // Length field disagrees with the frame
  EXPECT_EQ(sbf(len, m), DecodeStatus::kBadLength);
}

TEST(SbfFields, TimeOfWeekAndWeekNumber) {
  Message m;
  Bytes b = geodetic_block();
  put_u32(b, 8U, 604800000U);
  EXPECT_EQ(sbf(b, m), DecodeStatus::kFieldError) << "TOW beyond one week";
  b = geodetic_block();
  put_u32(b, 8U, 4294967295U);  // do-not-use TOW and WNc: a position without a time tag
  put_u16(b, 12U, 65535U);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.time.gps_tow_valid);
  EXPECT_FALSE(m.fix.time.gps_week_valid);
  EXPECT_TRUE(m.fix.position_valid);
}

TEST(SbfFields, DoNotUseOrNonFiniteCoordinatesInAPvtModeAreAFieldError) {
  for (const std::size_t off : {16U, 24U, 32U}) {
    for (const double v : {kDnu, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      Bytes b = geodetic_block();
      put_f64(b, off, v);
      Message m;
      EXPECT_EQ(sbf(b, m), DecodeStatus::kFieldError) << "offset " << off << " value " << v;
    }
  }
}

TEST(SbfFields, CartesianPositionInsideTheEarthIsAFieldError) {
  Bytes b = cartesian_block();
  put_f64(b, 16U, 1000.0);  // 1 km from the centre: ecef_to_geodetic refuses it
  put_f64(b, 24U, 2000.0);
  put_f64(b, 32U, 3000.0);
  Message m;
  EXPECT_EQ(sbf(b, m), DecodeStatus::kFieldError);
}

TEST(SbfFields, VelocityNeedsBothComponentsAndACheckedCourse) {
  Message m;
  // Geodetic: Vn do-not-use -> no velocity, position still published.
  Bytes b = geodetic_block();
  put_f32(b, 44U, kDnuF);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.velocity_valid);
  EXPECT_TRUE(m.fix.position_valid);
  // Ve do-not-use likewise.
  b = geodetic_block();
  put_f32(b, 48U, kDnuF);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.velocity_valid);
  // Ve beyond the receivers' dynamic limit: the frame is rejected.
  b = geodetic_block();
  put_f32(b, 48U, -501.0F);
  EXPECT_EQ(sbf(b, m), DecodeStatus::kFieldError);
  // Negative course.
  b = geodetic_block();
  put_f32(b, 56U, -0.5F);
  EXPECT_EQ(sbf(b, m), DecodeStatus::kFieldError);
  // Geodetic with a do-not-use course: the speed is still usable, the course reads 0.
  b = geodetic_block();
  put_f32(b, 56U, kDnuF);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.velocity_valid);
  EXPECT_EQ(m.fix.course_deg, 0.0F);
  // Cartesian: without the course no horizontal velocity is derived.
  b = cartesian_block();
  put_f32(b, 56U, kDnuF);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.velocity_valid);
  // Cartesian with Vz do-not-use: the rotation lacks a component, so the velocity is not valid.
  b = cartesian_block();
  put_f32(b, 52U, kDnuF);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.velocity_valid);
  EXPECT_TRUE(m.fix.position_valid);
}

TEST(SbfFields, AccuracyNeedsBothHorizontalAndVertical) {
  for (const std::size_t off : {90U, 92U}) {
    Bytes b = geodetic_block(2U);
    put_u16(b, off, 65535U);
    Message m;
    ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
    EXPECT_FALSE(m.fix.accuracy_valid) << off;
  }
}

TEST(SbfFields, TwoDimensionalModeAndDoNotUseUndulationLeaveHeightsInvalid) {
  Message m;
  Bytes b = geodetic_block();
  b[14] = static_cast<std::uint8_t>(b[14] | 0x40U);  // Mode bit 6: 2-D
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.position_valid);
  EXPECT_FALSE(m.fix.height_valid);
  EXPECT_FALSE(m.fix.msl_valid);
  b = geodetic_block();
  put_f32(b, 40U, kDnuF);
  ASSERT_EQ(sbf(b, m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.height_valid);
  EXPECT_FALSE(m.fix.msl_valid);
}

// ---- geodesy guards ----

TEST(GeodesyGuards, NonFiniteOrAbsurdEcefIsRefusedAndTheOutputKept) {
  Geodetic g;
  g.lat_deg = 1.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ecef_to_geodetic(Ecef{nan, 0.0, 0.0}, g));
  EXPECT_FALSE(ecef_to_geodetic(Ecef{4.0e6, 0.0, inf}, g));
  EXPECT_FALSE(ecef_to_geodetic(Ecef{4.0e6, 0.0, nan}, g));
  EXPECT_FALSE(ecef_to_geodetic(Ecef{1.0e4, 1.0e4, 1.0e4}, g)) << "inside 50 km of the centre";
  EXPECT_FALSE(ecef_to_geodetic(Ecef{1.0, 1.0, 1.0e300}, g)) << "overflows inside the closed form";
  EXPECT_EQ(g.lat_deg, 1.0);
}

TEST(GeodesyGuards, GeodeticRangeChecksEveryCoordinate) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Geodetic good{50.0, 4.0, 100.0};
  EXPECT_TRUE(geodetic_in_range(good));
  const Geodetic bad[] = {
      {nan, 4.0, 100.0},    {50.0, nan, 100.0},    {50.0, 4.0, nan},     {-90.5, 4.0, 100.0},
      {90.5, 4.0, 100.0},   {50.0, -180.5, 100.0}, {50.0, 180.5, 100.0}, {50.0, 4.0, -1000.0},
      {50.0, 4.0, 1.0e5},
  };
  for (const Geodetic& g : bad) {
    EXPECT_FALSE(geodetic_in_range(g)) << g.lat_deg << " " << g.lon_deg << " " << g.height_m;
  }
}

TEST(GeodesyGuards, AFrameWithoutOriginGivesZerosAndAnImpossibleEnuGivesTheOrigin) {
  LocalFrame none;
  const Enu z = none.to_enu(Geodetic{50.0, 4.0, 100.0});
  EXPECT_EQ(z.east_m, 0.0F);
  EXPECT_EQ(z.north_m, 0.0F);
  EXPECT_EQ(z.up_m, 0.0F);
  LocalFrame f;
  ASSERT_TRUE(f.set_origin(Geodetic{50.0, 4.0, 100.0}));
  const Geodetic centre = f.from_enu(0.0, 0.0, -6.365e6);  // about the Earth's centre
  EXPECT_EQ(centre.lat_deg, 50.0);
  EXPECT_EQ(centre.lon_deg, 4.0);
  EXPECT_EQ(centre.height_m, 100.0);
}

}  // namespace
}  // namespace tt::drivers::gnss
