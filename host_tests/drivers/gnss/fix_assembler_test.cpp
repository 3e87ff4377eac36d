// The fix assembler's merge rules, message by message: which part of an epoch completes which,
// what is held for later, and what is ignored. Messages are built directly (no parser), so each
// test states exactly the sequence a receiver could send.
#include <gtest/gtest.h>

#include "drivers/gnss/fix_assembler.hpp"

namespace tt::drivers::gnss {
namespace {

constexpr std::uint32_t kUtc = 45296200U;  // 12:34:56.200
constexpr std::uint32_t kTow = 300000000U;

Message nmea(MessageKind k, Source s, std::uint32_t utc_ms) {
  Message m;
  m.kind = k;
  m.fix.source = s;
  m.fix.time.utc_valid = true;
  m.fix.time.utc_ms_of_day = utc_ms;
  return m;
}

/// An RTK-fixed 3-D position at (lat, 4 deg, 100 m).
void set_rtk_position(GnssFix& f, double lat) {
  f.quality = FixQuality::kRtkFixed;
  f.position_valid = true;
  f.lat_deg = lat;
  f.lon_deg = 4.0;
  f.height_m = 100.0;
  f.height_valid = true;
}

Message gga(std::uint32_t utc_ms, double lat = 50.0) {
  Message m = nmea(MessageKind::kGga, Source::kNmeaGga, utc_ms);
  set_rtk_position(m.fix, lat);
  return m;
}

Message binary(MessageKind k, Source s, std::uint32_t tow_ms, double lat) {
  Message m;
  m.kind = k;
  m.fix.source = s;
  m.fix.time.gps_tow_valid = true;
  m.fix.time.gps_tow_ms = tow_ms;
  m.ubx_itow_ms = tow_ms;
  set_rtk_position(m.fix, lat);
  return m;
}

TEST(FixAssembler, AnOutOfRangeConfiguredOriginFallsBackToTheFirstFix) {
  GnssConfig cfg;
  cfg.origin_valid = true;
  cfg.origin.lat_deg = 91.0;  // not on the globe
  FixAssembler a(cfg);
  EXPECT_FALSE(a.frame().valid());
  EXPECT_EQ(a.apply(gga(kUtc, 50.0), 0U), ApplyResult::kNewEpoch);
  ASSERT_TRUE(a.frame().valid()) << "the first 3-D fix became the origin";
  EXPECT_DOUBLE_EQ(a.frame().origin().lat_deg, 50.0);
  const GnssSample s = a.latest(10U);
  EXPECT_TRUE(s.enu_valid);
  EXPECT_NEAR(s.enu.north_m, 0.0F, 1e-3F);
}

TEST(FixAssembler, WithoutAnOriginRuleThereIsNoEnuButTheFixIsPublished) {
  GnssConfig cfg;
  cfg.origin_from_first_fix = false;
  FixAssembler a(cfg);
  EXPECT_EQ(a.apply(gga(kUtc), 0U), ApplyResult::kNewEpoch);
  const GnssSample s = a.latest(0U);
  EXPECT_TRUE(s.valid);
  EXPECT_FALSE(s.enu_valid);
}

TEST(FixAssembler, UnknownKindsAndOrphanPartsAreIgnored) {
  FixAssembler a(GnssConfig{});
  Message none;
  EXPECT_EQ(a.apply(none, 0U), ApplyResult::kIgnored);
  Message vtg = nmea(MessageKind::kVtg, Source::kNmeaVtg, kUtc);
  vtg.fix.velocity_valid = true;
  EXPECT_EQ(a.apply(vtg, 0U), ApplyResult::kIgnored) << "VTG before any fix";
  Message hdt = nmea(MessageKind::kHdt, Source::kNmeaHdt, kUtc);
  hdt.fix.heading_valid = true;
  EXPECT_EQ(a.apply(hdt, 0U), ApplyResult::kIgnored) << "HDT before any fix";
  Message gst = nmea(MessageKind::kGst, Source::kNmeaGst, kUtc);
  EXPECT_EQ(a.apply(gst, 0U), ApplyResult::kIgnored) << "GST without accuracy";
  Message hp = binary(MessageKind::kNavHpposllh, Source::kUbxNavHpposllh, kTow, 50.0);
  hp.fix.position_valid = false;  // invalidLlh
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kIgnored);
  EXPECT_EQ(a.fixes(), 0U);
  EXPECT_FALSE(a.latest(0U).valid);
}

TEST(FixAssembler, AGstOfAnotherEpochDoesNotLendItsAccuracy) {
  FixAssembler a(GnssConfig{});
  Message gst = nmea(MessageKind::kGst, Source::kNmeaGst, kUtc - 200U);  // the previous epoch's
  gst.fix.accuracy_valid = true;
  gst.fix.sigma_north_m = 0.02F;
  EXPECT_EQ(a.apply(gst, 0U), ApplyResult::kIgnored);
  EXPECT_EQ(a.apply(gga(kUtc), 0U), ApplyResult::kNewEpoch);
  EXPECT_FALSE(a.latest(0U).fix.accuracy_valid);
  // A GST of the current epoch after its GGA completes it.
  gst.fix.time.utc_ms_of_day = kUtc;
  gst.fix.sigma_north_m = 0.03F;
  EXPECT_EQ(a.apply(gst, 0U), ApplyResult::kUpdated);
  EXPECT_TRUE(a.latest(0U).fix.accuracy_valid);
  EXPECT_EQ(a.latest(0U).fix.sigma_north_m, 0.03F);
}

TEST(FixAssembler, AnRmcWithoutVelocityCompletesOnlyTheDateOfItsGgaEpoch) {
  FixAssembler a(GnssConfig{});
  ASSERT_EQ(a.apply(gga(kUtc), 0U), ApplyResult::kNewEpoch);
  Message rmc = nmea(MessageKind::kRmc, Source::kNmeaRmc, kUtc);
  rmc.fix.time.date_valid = true;
  rmc.fix.time.year = 2026U;
  rmc.fix.velocity_valid = false;
  rmc.fix.speed_mps = 9.0F;
  EXPECT_EQ(a.apply(rmc, 0U), ApplyResult::kUpdated);
  const GnssSample s = a.latest(0U);
  EXPECT_TRUE(s.fix.time.date_valid);
  EXPECT_EQ(s.fix.time.year, 2026U);
  EXPECT_FALSE(s.fix.velocity_valid);
  EXPECT_EQ(s.fix.speed_mps, 0.0F) << "an invalid speed is not copied";
  EXPECT_EQ(s.sequence, 1U);
}

TEST(FixAssembler, AHighPrecisionPositionMergesOnlyIntoTheSameUbxEpoch) {
  FixAssembler a(GnssConfig{});
  // HPPOSLLH (with accuracy) first, then NAV-PVT of another iTOW: not merged.
  Message hp = binary(MessageKind::kNavHpposllh, Source::kUbxNavHpposllh, kTow, 50.000000012);
  hp.fix.accuracy_valid = true;
  hp.fix.sigma_north_m = 0.011F;
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kIgnored);
  EXPECT_EQ(a.apply(binary(MessageKind::kNavPvt, Source::kUbxNavPvt, kTow + 100U, 50.1), 0U), ApplyResult::kNewEpoch);
  EXPECT_DOUBLE_EQ(a.latest(0U).fix.lat_deg, 50.1);
  EXPECT_FALSE(a.latest(0U).fix.accuracy_valid);
  // HPPOSLLH without accuracy then NAV-PVT of the same iTOW: the position is taken, the PVT's
  // own accuracy kept.
  hp.fix.accuracy_valid = false;
  hp.fix.time.gps_tow_ms = kTow + 200U;
  hp.ubx_itow_ms = kTow + 200U;
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kIgnored);
  Message pvt = binary(MessageKind::kNavPvt, Source::kUbxNavPvt, kTow + 200U, 50.0);
  pvt.fix.accuracy_valid = true;
  pvt.fix.sigma_north_m = 0.5F;
  EXPECT_EQ(a.apply(pvt, 0U), ApplyResult::kNewEpoch);
  EXPECT_DOUBLE_EQ(a.latest(0U).fix.lat_deg, 50.000000012);
  EXPECT_EQ(a.latest(0U).fix.sigma_north_m, 0.5F);
  // The same epoch's HPPOSLLH again refines the published fix in place.
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kUpdated);
  EXPECT_EQ(a.latest(0U).sequence, 2U);
  // A NAV-PVT without a position does not take a pending high-precision one.
  hp.fix.time.gps_tow_ms = kTow + 300U;
  hp.ubx_itow_ms = kTow + 300U;
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kIgnored) << "a later iTOW than the current PVT: held";
  Message nofix = binary(MessageKind::kNavPvt, Source::kUbxNavPvt, kTow + 300U, 0.0);
  nofix.fix.position_valid = false;
  nofix.fix.quality = FixQuality::kNone;
  EXPECT_EQ(a.apply(nofix, 0U), ApplyResult::kNewEpoch);
  EXPECT_FALSE(a.latest(0U).fix.position_valid);
  EXPECT_FALSE(a.latest(0U).enu_valid);
  // HPPOSLLH after a PVT without position: nothing to refine, held.
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kIgnored);
  EXPECT_FALSE(a.latest(0U).fix.position_valid);
}

TEST(FixAssembler, TheSecondSbfPvtBlockOfAnEpochIsTheSameSolution) {
  FixAssembler a(GnssConfig{});
  EXPECT_EQ(a.apply(binary(MessageKind::kPvtGeodetic, Source::kSbfPvtGeodetic, kTow, 50.0), 0U),
            ApplyResult::kNewEpoch);
  EXPECT_EQ(a.apply(binary(MessageKind::kPvtCartesian, Source::kSbfPvtCartesian, kTow, 50.0), 0U),
            ApplyResult::kIgnored);
  EXPECT_EQ(a.apply(binary(MessageKind::kPvtCartesian, Source::kSbfPvtCartesian, kTow + 100U, 50.0), 0U),
            ApplyResult::kNewEpoch);
  // Without a time tag the blocks cannot be paired: each is its own fix.
  Message geo = binary(MessageKind::kPvtGeodetic, Source::kSbfPvtGeodetic, kTow + 100U, 50.0);
  geo.fix.time.gps_tow_valid = false;
  EXPECT_EQ(a.apply(geo, 0U), ApplyResult::kNewEpoch);
  Message cart = binary(MessageKind::kPvtCartesian, Source::kSbfPvtCartesian, kTow + 100U, 50.0);
  EXPECT_EQ(a.apply(cart, 0U), ApplyResult::kNewEpoch);
  EXPECT_EQ(a.fixes(), 4U);
}

TEST(FixAssembler, ATwoDimensionalFixSitsAtTheOriginHeightAndTheAgeNeverUnderflows) {
  FixAssembler a(GnssConfig{});
  ASSERT_EQ(a.apply(gga(kUtc), 1000U), ApplyResult::kNewEpoch);  // origin from this 3-D fix
  Message rmc = nmea(MessageKind::kRmc, Source::kNmeaRmc, kUtc + 200U);  // RMC only: 2-D
  rmc.fix.position_valid = true;
  rmc.fix.lat_deg = 50.0001;
  rmc.fix.lon_deg = 4.0;
  rmc.fix.height_valid = false;
  rmc.fix.height_m = 5000.0;  // not valid, must not be used
  ASSERT_EQ(a.apply(rmc, 2000U), ApplyResult::kNewEpoch);
  const GnssSample s = a.latest(1500U);  // a query time before the sample (clock skew)
  EXPECT_EQ(s.age_us, 0U);
  ASSERT_TRUE(s.enu_valid);
  EXPECT_NEAR(s.enu.north_m, 11.1F, 0.1F);
  EXPECT_NEAR(s.enu.up_m, 0.0F, 0.01F) << "the origin's height, not the invalid one";
}

TEST(FixAssembler, AHighPrecisionPositionNeverRefinesAnNmeaOrUntaggedFix) {
  FixAssembler a(GnssConfig{});
  ASSERT_EQ(a.apply(gga(kUtc, 50.0), 0U), ApplyResult::kNewEpoch);
  const Message hp = binary(MessageKind::kNavHpposllh, Source::kUbxNavHpposllh, kTow, 51.0);
  EXPECT_EQ(a.apply(hp, 0U), ApplyResult::kIgnored) << "the current fix is NMEA";
  EXPECT_DOUBLE_EQ(a.latest(0U).fix.lat_deg, 50.0);
  Message pvt = binary(MessageKind::kNavPvt, Source::kUbxNavPvt, kTow + 100U, 50.0);
  pvt.fix.time.gps_tow_valid = false;
  ASSERT_EQ(a.apply(pvt, 0U), ApplyResult::kNewEpoch);
  Message hp2 = hp;
  hp2.ubx_itow_ms = kTow + 100U;
  EXPECT_EQ(a.apply(hp2, 0U), ApplyResult::kIgnored) << "the PVT carries no valid time of week";
  EXPECT_DOUBLE_EQ(a.latest(0U).fix.lat_deg, 50.0);
}

}  // namespace
}  // namespace tt::drivers::gnss
