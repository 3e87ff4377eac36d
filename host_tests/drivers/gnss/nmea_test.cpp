#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "drivers/gnss/decode.hpp"
#include "gnss_encoder.hpp"

namespace tt::drivers::gnss {
namespace {

/// Decode "$...*hh" (CR/LF stripped).
DecodeStatus dec(const std::string& s, Message& m) {
  std::string t = s;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) {
    t.pop_back();
  }
  return decode_nmea(t.data(), t.size(), m);
}

std::string with_cs(const std::string& body) { return board::sim::nmea_sentence(body); }

TEST(Nmea, GgaRtkFixedTrimbleEightDecimals) {
  Message m;
  ASSERT_EQ(dec("$GNGGA,133859.90,4134.50180209,N,09345.03586633,W,4,19,0.7,280.828,M,-31.442,M,5.9,0002*63", m),
            DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kGga);
  EXPECT_EQ(m.talker[0], 'G');
  EXPECT_EQ(m.talker[1], 'N');
  EXPECT_EQ(m.fix.quality, FixQuality::kRtkFixed);
  EXPECT_EQ(m.fix.time.utc_ms_of_day, ((13U * 60U + 38U) * 60U + 59U) * 1000U + 900U);
  EXPECT_EQ(m.fix.num_sv, 19U);
  // Exact to the printed resolution (1e-8 arc-minute = 1.7e-10 deg): re-encoding with 8
  // decimals gives back the receiver's digits.
  EXPECT_EQ(board::sim::nmea_angle(m.fix.lat_deg, 2, 8), "4134.50180209");
  EXPECT_EQ(board::sim::nmea_angle(-m.fix.lon_deg, 3, 8), "09345.03586633");
  EXPECT_NEAR(m.fix.lat_deg, 41.0 + 34.50180209 / 60.0, 1e-13);
  EXPECT_LT(m.fix.lon_deg, 0.0);
  EXPECT_TRUE(m.fix.msl_valid);
  EXPECT_DOUBLE_EQ(m.fix.height_msl_m, 280.828);
  EXPECT_TRUE(m.fix.height_valid);
  EXPECT_NEAR(m.fix.height_m, 280.828 - 31.442, 1e-9);
}

TEST(Nmea, Float32WouldNotBeExact) {
  // Documents why latitude is float64: float32 cannot hold the receiver's resolution.
  Message m;
  ASSERT_EQ(dec("$GNGGA,133859.90,4134.50180209,N,09345.03586633,W,4,19,0.7,280.828,M,-31.442,M,5.9,0002*63", m),
            DecodeStatus::kOk);
  const auto f = static_cast<float>(m.fix.lat_deg);
  EXPECT_GT(std::fabs(static_cast<double>(f) - m.fix.lat_deg), 1.7e-10);
}

TEST(Nmea, AnyTalkerIdAndGgaQualities) {
  const char* talkers[] = {"GP", "GN", "GL", "GA", "GB", "BD", "QZ"};
  const int codes[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const FixQuality want[] = {FixQuality::kNone,     FixQuality::kSingle,   FixQuality::kDgnss, FixQuality::kSingle,
                             FixQuality::kRtkFixed, FixQuality::kRtkFloat, FixQuality::kNone,  FixQuality::kNone,
                             FixQuality::kNone,     FixQuality::kDgnss};
  for (const char* t : talkers) {
    for (std::size_t i = 0; i < 10U; ++i) {
      Message m;
      const std::string body =
          std::string(t) + "GGA,120000.00,4807.038,N,01131.000,E," + std::to_string(codes[i]) + ",08,0.9,545.4,M,46.9,M,,";
      ASSERT_EQ(dec(with_cs(body), m), DecodeStatus::kOk) << body;
      EXPECT_EQ(m.talker[0], t[0]);
      EXPECT_EQ(m.fix.quality, want[i]) << codes[i];
      EXPECT_EQ(m.fix.position_valid, want[i] != FixQuality::kNone);
    }
  }
}

TEST(Nmea, EmptyFields) {
  Message m;
  ASSERT_EQ(dec("$GPGGA,,,,,,0,,,,M,,M,,*66", m), DecodeStatus::kOk);  // Hemisphere, no fix
  EXPECT_EQ(m.fix.quality, FixQuality::kNone);
  EXPECT_FALSE(m.fix.position_valid);
  EXPECT_FALSE(m.fix.time.utc_valid);
  ASSERT_EQ(dec("$GPGGA,112257.00,3844.24011,N,00908.43828,W,1,03,10.5,,,,,,*72", m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.position_valid);
  EXPECT_FALSE(m.fix.height_valid);
  ASSERT_EQ(dec("$GPVTG,,T,,M,,N,,K,N*2C", m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.velocity_valid);
  ASSERT_EQ(dec("$GPHDT,,T*1B", m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.heading_valid);
  // A fix quality with an empty latitude is inconsistent: field error, no fix.
  EXPECT_EQ(dec(with_cs("GPGGA,120000.00,,,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), m), DecodeStatus::kFieldError);
}

TEST(Nmea, RmcVtgGstHdt) {
  Message m;
  ASSERT_EQ(dec("$GPRMC,112257.00,A,3844.24011,N,00908.43828,W,0.1,339.1,220312,5.6,E,A*26", m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kRmc);
  EXPECT_EQ(m.fix.quality, FixQuality::kSingle);
  EXPECT_TRUE(m.fix.time.date_valid);
  EXPECT_EQ(m.fix.time.year, 2012U);
  EXPECT_EQ(m.fix.time.month, 3U);
  EXPECT_EQ(m.fix.time.day, 22U);
  EXPECT_NEAR(static_cast<double>(m.fix.speed_mps), 0.1 * 1852.0 / 3600.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(m.fix.course_deg), 339.1, 1e-4);
  ASSERT_EQ(dec(with_cs("GNRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010125,,,R"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.quality, FixQuality::kRtkFixed);
  ASSERT_EQ(dec(with_cs("GNRMC,120000.00,V,,,,,,,010125,,,N"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.quality, FixQuality::kNone);
  EXPECT_FALSE(m.fix.position_valid);
  ASSERT_EQ(dec("$GPVTG,339.1,T,333.5,M,0.1,N,0.1,K,A*2D", m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kVtg);
  EXPECT_TRUE(m.fix.velocity_valid);
  EXPECT_NEAR(static_cast<double>(m.fix.speed_mps), 0.1 / 3.6, 1e-6);
  ASSERT_EQ(dec("$GPGST,112257.00,0.387,317.719,3.872,1.791,317.563,10.659,180.746*61", m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kGst);
  EXPECT_TRUE(m.fix.accuracy_valid);
  EXPECT_NEAR(static_cast<double>(m.fix.sigma_north_m), 317.563, 1e-3);
  EXPECT_NEAR(static_cast<double>(m.fix.sigma_up_m), 180.746, 1e-3);
  ASSERT_EQ(dec("$GPHDT,274.07,T*03", m), DecodeStatus::kOk);
  EXPECT_EQ(m.kind, MessageKind::kHdt);
  EXPECT_NEAR(static_cast<double>(m.fix.heading_deg), 274.07, 1e-4);
}

TEST(Nmea, ChecksumIsVerifiedAndMandatory) {
  Message m;
  EXPECT_EQ(dec("$GPHDT,274.07,T*04", m), DecodeStatus::kChecksum);
  EXPECT_EQ(dec("$GPHDT,274.07,T*0G", m), DecodeStatus::kChecksum);
  EXPECT_EQ(dec("$GPHDT,274.07,T", m), DecodeStatus::kChecksum);
  EXPECT_EQ(dec("$GPHDT,274.07,T*03", m), DecodeStatus::kOk);
  EXPECT_EQ(dec("$gphdt,274.07,T*03", m), DecodeStatus::kChecksum);  // case changes the XOR
}

TEST(Nmea, OutOfRangeFieldsAreFieldErrors) {
  Message m;
  const char* bad[] = {
      "GPGGA,250000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",  // hour 25
      "GPGGA,120000.00,9107.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",  // lat 91 deg
      "GPGGA,120000.00,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",  // 60 minutes
      "GPGGA,120000.00,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",  // hemisphere
      "GPGGA,120000.00,4807.038,N,18131.000,E,1,08,0.9,545.4,M,46.9,M,,",  // lon 181 deg
      "GPGGA,120000.00,4807.038,N,01131.000,E,A,08,0.9,545.4,M,46.9,M,,",  // quality letter
      "GPGGA,120000.00,4807.0.38,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", // two points
      "GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,F,46.9,M,,",  // altitude unit
      "GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,320125,,,A",          // day 32
      "GPRMC,120000.00,X,4807.038,N,01131.000,E,0.0,,010125,,,A",          // status
      "GPHDT,361.5,T",                                                      // heading
  };
  for (const char* b : bad) {
    EXPECT_EQ(dec(with_cs(b), m), DecodeStatus::kFieldError) << b;
  }
}

TEST(Nmea, UnknownAndProprietarySentences) {
  Message m;
  EXPECT_EQ(dec("$GPZDA,193913.00,07,09,2018,00,00*63", m), DecodeStatus::kUnknown);
  EXPECT_EQ(dec(with_cs("PUBX,00,120000.00"), m), DecodeStatus::kUnknown);
  EXPECT_EQ(dec(with_cs("GPGGAX,1"), m), DecodeStatus::kUnknown);
}

TEST(Nmea, LeapSecondAndMillisecondRounding) {
  Message m;
  ASSERT_EQ(dec(with_cs("GPGGA,235960.996,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.time.utc_ms_of_day, 86400996U);
  ASSERT_EQ(dec(with_cs("GPGGA,000000.0005,4807.038,S,01131.000,W,1,08,0.9,545.4,M,46.9,M,,"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.time.utc_ms_of_day, 1U);
  EXPECT_LT(m.fix.lat_deg, 0.0);
  EXPECT_LT(m.fix.lon_deg, 0.0);
}

}  // namespace
}  // namespace tt::drivers::gnss

namespace tt::drivers::gnss {
namespace {

TEST(Nmea, MalformedFieldsOfEverySentenceType) {
  // One malformed field at a time (checksums correct): each is a counted field error.
  Message m;
  const char* bad[] = {
      "GPGGA,126000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",   // minute 60
      "GPGGA,120075.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",   // second 75
      "GPGGA,12000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // 5-digit time (was 01:20:00)
      "GPGGA,1200a0.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",   // letter in time
      "GPGGA,120000.00,-4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",  // signed latitude
      "GPGGA,120000.00,48x7.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",   // letter in latitude
      "GPGGA,120000.00,4807.038,N,01131.000,Q,1,08,0.9,545.4,M,46.9,M,,",   // lon hemisphere
      "GPGGA,120000.00,4807.038,N,01160.000,E,1,08,0.9,545.4,M,46.9,M,,",   // lon minutes 60
      "GPGGA,12000000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", // 8-digit time
      "GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,5x5.4,M,46.9,M,,",   // letter in altitude
      "GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,Q,,",   // geoid unit
      "GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,011325,,,A",           // month 13
      "GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,01012,,,A",            // short date
      "GPRMC,120000.00,A,4807.038,N,01131.000,E,x.0,,010125,,,A",           // speed
      "GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,400.0,010125,,,A",      // course 400
      "GPRMC,120000.00,A,4807.038,S,01131.000,W,0.0,,000125,,,A",           // day 0
      "GPHDT,12.5,M",                                                        // heading unit
      "GPHDT,x,T",                                                           // heading number
  };
  std::size_t field_errors = 0U;
  for (const char* b : bad) {
    const DecodeStatus st = dec(with_cs(b), m);
    EXPECT_NE(st, DecodeStatus::kOk) << b;
    field_errors += st == DecodeStatus::kFieldError ? 1U : 0U;
  }
  EXPECT_EQ(field_errors, sizeof bad / sizeof bad[0]);
}

// The remaining range checks and optional fields, one sentence each, with what must come out.
TEST(Nmea, RangeEdgesOptionalFieldsAndModeLetters) {
  Message m;
  // The pole itself is a position; a minute past it is not.
  ASSERT_EQ(dec(with_cs("GPGGA,120000.00,9000.000,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.lat_deg, 90.0);
  EXPECT_EQ(dec(with_cs("GPGGA,120000.00,9000.001,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,"), m),
            DecodeStatus::kFieldError);
  EXPECT_EQ(dec(with_cs("GPGGA,120000.00,4807.038,N,18000.500,E,4,08,0.9,545.4,M,46.9,M,,"), m),
            DecodeStatus::kFieldError);
  // Signed heights: an explicit '+' is a sign, below -1000 m or a geoid separation beyond 200 m is not a height.
  ASSERT_EQ(dec(with_cs("GPGGA,120000.00,4807.038,N,01131.000,E,4,08,0.9,+545.4,M,-46.9,M,,"), m), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(m.fix.height_msl_m, 545.4);
  EXPECT_NEAR(m.fix.height_m, 498.5, 1e-9);
  EXPECT_EQ(dec(with_cs("GPGGA,120000.00,4807.038,N,01131.000,E,4,08,0.9,-1000.5,M,46.9,M,,"), m),
            DecodeStatus::kFieldError);
  EXPECT_EQ(dec(with_cs("GPGGA,120000.00,4807.038,N,01131.000,E,4,08,0.9,545.4,M,-200.5,M,,"), m),
            DecodeStatus::kFieldError);
  EXPECT_EQ(dec(with_cs("GPGGA,120000.00,4807.038,N,01131.000,E,4,08,0.9,545.4,F,46.9,M,,"), m),
            DecodeStatus::kFieldError)
      << "altitude in feet";
  // A fix without its time is no fix.
  EXPECT_EQ(dec(with_cs("GPGGA,,4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,"), m), DecodeStatus::kFieldError);
  EXPECT_EQ(dec(with_cs("GPRMC,,A,4807.038,N,01131.000,E,0.0,,010125,,,A"), m), DecodeStatus::kFieldError);
  // ... but a void RMC without time is a valid "no fix" report.
  ASSERT_EQ(dec(with_cs("GPRMC,,V,,,,,,,,,,N"), m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.position_valid);
  EXPECT_FALSE(m.fix.time.utc_valid);
  // Dates: two-digit years 80..99 are 1980..1999; month 0 is not a date.
  ASSERT_EQ(dec(with_cs("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010185,,,A"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.time.year, 1985U);
  ASSERT_EQ(dec(with_cs("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010179,,,A"), m), DecodeStatus::kOk);
  EXPECT_EQ(m.fix.time.year, 2079U);
  EXPECT_EQ(dec(with_cs("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010025,,,A"), m), DecodeStatus::kFieldError);
  // Every RMC mode letter, and two that are not.
  const struct {
    const char* mode;
    FixQuality q;
  } modes[] = {{"A", FixQuality::kSingle},   {"P", FixQuality::kSingle}, {"D", FixQuality::kDgnss},
               {"R", FixQuality::kRtkFixed}, {"F", FixQuality::kRtkFloat}, {"E", FixQuality::kNone},
               {"M", FixQuality::kNone},     {"S", FixQuality::kNone},     {"N", FixQuality::kNone}};
  for (const auto& c : modes) {
    const std::string s = std::string("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010125,,,") + c.mode;
    ASSERT_EQ(dec(with_cs(s), m), DecodeStatus::kOk) << c.mode;
    EXPECT_EQ(m.fix.quality, c.q) << c.mode;
    EXPECT_EQ(m.fix.position_valid, c.q != FixQuality::kNone) << c.mode;
  }
  EXPECT_EQ(dec(with_cs("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010125,,,X"), m), DecodeStatus::kFieldError);
  EXPECT_EQ(dec(with_cs("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010125,,,AD"), m), DecodeStatus::kFieldError);
  // VTG: knots need their unit; a speed in mode N is no velocity.
  EXPECT_EQ(dec(with_cs("GPVTG,54.7,T,,M,5.5,X,,,A"), m), DecodeStatus::kFieldError);
  ASSERT_EQ(dec(with_cs("GPVTG,54.7,T,,M,5.5,N,,,A"), m), DecodeStatus::kOk);
  EXPECT_TRUE(m.fix.velocity_valid);
  EXPECT_NEAR(static_cast<double>(m.fix.speed_mps), 5.5 * 1852.0 / 3600.0, 1e-5);
  ASSERT_EQ(dec(with_cs("GPVTG,54.7,T,,M,5.5,N,10.2,K,N"), m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.velocity_valid);
  // GST without a time: the estimate is kept but carries no epoch.
  ASSERT_EQ(dec(with_cs("GPGST,,0.006,0.023,0.020,273.6,0.023,0.020,0.031"), m), DecodeStatus::kOk);
  EXPECT_FALSE(m.fix.time.utc_valid);
}

TEST(Nmea, FramingRejectsOverlongSentencesMissingDollarAndControlCharacters) {
  Message m;
  std::string longer = "GPGGA,120000.00,4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,";
  while (longer.size() < 130U) {
    longer += '0';
  }
  EXPECT_EQ(dec(with_cs(longer), m), DecodeStatus::kChecksum) << "longer than kNmeaMaxSentence";
  std::string no_dollar = with_cs("GPHDT,12.5,T");
  no_dollar[0] = '!';
  EXPECT_EQ(dec(no_dollar, m), DecodeStatus::kChecksum);
  for (const char c : {'\x1f', '\x7f', '$'}) {
    std::string body = "GPHDT,12.5,T";
    body[6] = c;
    EXPECT_EQ(dec(with_cs(body), m), DecodeStatus::kFieldError) << int(c);
  }
}

}  // namespace
}  // namespace tt::drivers::gnss
