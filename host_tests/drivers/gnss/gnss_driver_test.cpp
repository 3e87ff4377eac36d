// GNSS driver: UART polling through the HAL, fix assembly per epoch, sample time and age,
// local ENU, fault statistics and the no-heap guarantee.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "drivers/gnss/gnss_driver.hpp"
#include "gnss_encoder.hpp"

namespace tt::drivers::gnss {
namespace {

/// Minimal fixed-buffer UART for the driver tests (no heap in read()).
class ScriptUart final : public hal::Uart {
 public:
  void load(const std::string& s) { load(std::vector<std::uint8_t>(s.begin(), s.end())); }
  void load(const std::vector<std::uint8_t>& b) {
    data_.insert(data_.end(), b.begin(), b.end());
  }
  std::size_t chunk = 64U;
  std::size_t read(std::uint8_t* buf, std::size_t max) noexcept override {
    std::size_t n = data_.size() - pos_;
    n = n < max ? n : max;
    n = n < chunk ? n : chunk;
    if (n > 0U) {
      std::memcpy(buf, data_.data() + pos_, n);
    }
    pos_ += n;
    ++reads;
    return n;
  }
  hal::UartErrors errors() const noexcept override { return errs; }
  hal::UartErrors errs{};
  std::size_t reads = 0U;

 private:
  std::vector<std::uint8_t> data_;
  std::size_t pos_ = 0U;
};

const std::string kGga1 = "$GNGGA,133859.80,4134.50180205,N,09345.03586649,W,4,19,0.7,280.827,M,-31.442,M,5.8,0002*6D\r\n";
const std::string kRmc1 = "$GNRMC,133859.80,A,4134.50180205,N,09345.03586649,W,0.008,0.000,180320,11.5982,E,D*36\r\n";
const std::string kGga2 = "$GNGGA,133859.90,4134.50180209,N,09345.03586633,W,4,19,0.7,280.828,M,-31.442,M,5.9,0002*63\r\n";

TEST(GnssDriver, PublishesOneFixPerEpochWithTimeAndAge) {
  ScriptUart uart;
  GnssConfig cfg;
  GnssDriver drv(uart, cfg);
  EXPECT_FALSE(drv.latest(0U).valid);
  uart.load(kGga1 + kRmc1);
  drv.poll(1000000U);
  GnssSample s = drv.latest(1050000U);
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.sequence, 1U);  // GGA + RMC of one epoch: one fix
  EXPECT_EQ(s.fix.quality, FixQuality::kRtkFixed) << "quality from GGA, not RMC's 'D'";
  EXPECT_TRUE(s.fix.time.date_valid);  // date merged from RMC
  EXPECT_EQ(s.fix.time.year, 2020U);
  EXPECT_EQ(s.sample_time_us, 1000000U);
  EXPECT_EQ(s.age_us, 50000U);
  EXPECT_TRUE(s.enu_valid);  // origin from the first fix
  EXPECT_NEAR(static_cast<double>(s.enu.east_m), 0.0, 1e-6);  // float64 round trip, not bit-exact 0
  uart.load(kGga2);
  drv.poll(1100000U);
  s = drv.latest(1100000U);
  EXPECT_EQ(s.sequence, 2U);
  EXPECT_EQ(s.age_us, 0U);
  EXPECT_NEAR(static_cast<double>(s.enu.north_m), 0.00000004 / 60.0 * 111100.0, 1e-3);
  EXPECT_EQ(drv.stats().fixes, 2U);
}

TEST(GnssDriver, ARepeatedSentenceIsNotANewEpoch) {
  ScriptUart uart;
  GnssDriver drv(uart, GnssConfig{});
  uart.load(kGga1 + kRmc1);
  drv.poll(1000000U);
  // A frozen receiver repeats its last GGA (and RMC) unchanged: counted, no new fix.
  for (int i = 0; i < 3; ++i) {
    uart.load(kGga1 + kRmc1);
    drv.poll(1200000U + 200000U * static_cast<std::uint64_t>(i));
  }
  GnssSample s = drv.latest(2000000U);
  EXPECT_EQ(s.sequence, 1U);
  EXPECT_EQ(s.sample_time_us, 1000000U);  // the age keeps growing: the supervisor sees it stale
  EXPECT_EQ(drv.stats().repeated_epochs, 3U);
  EXPECT_EQ(drv.stats().faults(), 3U);
  uart.load(kGga2);
  drv.poll(2100000U);
  s = drv.latest(2100000U);
  EXPECT_EQ(s.sequence, 2U);
  // An RMC-only stream repeating itself, likewise.
  ScriptUart u2;
  GnssDriver d2(u2, GnssConfig{});
  u2.load(kRmc1 + kRmc1);
  d2.poll(0U);
  EXPECT_EQ(d2.latest(0U).sequence, 1U);
  EXPECT_EQ(d2.stats().repeated_epochs, 1U);
}

TEST(GnssDriver, RmcBeforeGgaIsStillOneEpoch) {
  ScriptUart uart;
  GnssDriver drv(uart, GnssConfig{});
  uart.load(kRmc1 + kGga1);
  drv.poll(0U);
  const GnssSample s = drv.latest(0U);
  EXPECT_EQ(s.sequence, 1U);
  EXPECT_EQ(s.fix.source, Source::kNmeaGga);
  EXPECT_EQ(s.fix.quality, FixQuality::kRtkFixed);
  EXPECT_TRUE(s.fix.time.date_valid);
  EXPECT_TRUE(s.fix.height_valid);
}

TEST(GnssDriver, GstBeforeGgaAddsAccuracy) {
  ScriptUart uart;
  GnssDriver drv(uart, GnssConfig{});
  uart.load(board::sim::nmea_sentence("GNGST,133859.80,0.5,0.1,0.1,0.0,0.012,0.011,0.020") + kGga1);
  drv.poll(0U);
  const GnssSample s = drv.latest(0U);
  ASSERT_TRUE(s.fix.accuracy_valid);
  EXPECT_FLOAT_EQ(s.fix.sigma_north_m, 0.012F);
  EXPECT_FLOAT_EQ(s.fix.sigma_up_m, 0.020F);
}

TEST(GnssDriver, ConfiguredOriginAndEnu) {
  ScriptUart uart;
  GnssConfig cfg;
  cfg.origin_valid = true;
  cfg.origin = Geodetic{41.575, -93.7506, 248.0};
  GnssDriver drv(uart, cfg);
  uart.load(kGga1);
  drv.poll(0U);
  const GnssSample s = drv.latest(0U);
  ASSERT_TRUE(s.enu_valid);
  double e = 0.0;
  double n = 0.0;
  double u = 0.0;
  drv.frame().to_enu(Geodetic{s.fix.lat_deg, s.fix.lon_deg, s.fix.height_m}, e, n, u);
  EXPECT_NEAR(static_cast<double>(s.enu.east_m), e, 1e-3);
  EXPECT_NEAR(static_cast<double>(s.enu.north_m), n, 1e-3);
  EXPECT_NEAR(n, (41.0 + 34.50180205 / 60.0 - 41.575) * 111080.0, 0.5);
}

TEST(GnssDriver, FaultsNeverChangeTheFix) {
  ScriptUart uart;
  GnssDriver drv(uart, GnssConfig{});
  uart.load(kGga1);
  drv.poll(0U);
  std::string bad = kGga2;
  bad[bad.size() - 4U] = '0';  // checksum digit
  uart.load(bad + "$GNGGA,133859.90,4134.5018" + "\x01\x02\x03" + "garbage\r\n");
  drv.poll(200000U);
  const GnssSample s = drv.latest(200000U);
  EXPECT_EQ(s.sequence, 1U);
  EXPECT_EQ(s.sample_time_us, 0U);
  EXPECT_EQ(s.age_us, 200000U);  // the estimator sees the fix getting old
  const GnssStats st = drv.stats();
  EXPECT_EQ(st.nmea.checksum_errors, 1U);
  EXPECT_EQ(st.nmea.truncated, 1U);
  EXPECT_GE(st.faults(), 2U);
}

TEST(GnssDriver, UbxHighPrecisionMergesIntoTheNavPvtEpoch) {
  ScriptUart uart;
  GnssDriver drv(uart, GnssConfig{});
  GnssFix f;
  f.quality = FixQuality::kRtkFixed;
  f.position_valid = true;
  f.height_valid = true;
  f.msl_valid = true;
  f.lat_deg = 47.123456789;
  f.lon_deg = 15.987654321;
  f.height_m = 800.1234;
  f.height_msl_m = 750.0;
  f.time.utc_valid = true;
  f.time.utc_ms_of_day = 1000U;
  const auto pvt = board::sim::ubx_nav_pvt(f, 5000U);
  const auto hp = board::sim::ubx_nav_hpposllh(f, 5000U);
  uart.load(pvt);
  uart.load(hp);
  drv.poll(0U);
  GnssSample s = drv.latest(0U);
  EXPECT_EQ(s.sequence, 1U);
  EXPECT_NEAR(s.fix.lat_deg, 47.123456789, 0.5e-9 + 1e-13);  // HP precision, not 1e-7
  EXPECT_NEAR(s.fix.lon_deg, 15.987654321, 0.5e-9 + 1e-13);
  // HP before PVT (order depends on receiver configuration): merged all the same.
  uart.load(board::sim::ubx_nav_hpposllh(f, 6000U));
  uart.load(board::sim::ubx_nav_pvt(f, 6000U));
  drv.poll(200000U);
  s = drv.latest(200000U);
  EXPECT_EQ(s.sequence, 2U);
  EXPECT_NEAR(s.fix.lat_deg, 47.123456789, 0.5e-9 + 1e-13);
}

TEST(GnssDriver, PollIsBoundedAndAllocationFree) {
  ScriptUart uart;
  uart.chunk = 16U;
  std::string many;
  for (int i = 0; i < 100; ++i) {
    many += kGga1;
  }
  uart.load(many);
  static GnssDriver drv(uart, GnssConfig{});
  {
    tt::test::AllocGuard guard;
    drv.poll(0U);
    EXPECT_EQ(guard.allocations(), 0U);
  }
  EXPECT_EQ(uart.reads, GnssDriver::kMaxReadsPerPoll);  // bounded work per call
  std::size_t polls = 1U;
  for (; polls < 1000U && drv.stats().nmea.decoded < 100U; ++polls) {
    drv.poll(polls * 10000U);
  }
  EXPECT_EQ(drv.stats().nmea.decoded, 100U);
  // The same sentence 100 times: one fix and 99 repeats of its epoch (a frozen stream), no
  // other fault.
  EXPECT_EQ(drv.stats().repeated_epochs, 99U);
  EXPECT_EQ(drv.stats().faults(), 99U);
}

TEST(GnssDriver, AFullRingOfSmallMessagesIsNotAnOverflow) {
  ScriptUart uart;
  uart.chunk = 100000U;
  std::string many;
  const std::string hdt = "$GPHDT,274.07,T*03\r\n";  // 20 bytes: 204 fill the ring
  for (int i = 0; i < 400; ++i) {
    many += hdt;
  }
  uart.load(kGga1 + many);
  GnssDriver drv(uart, GnssConfig{});
  for (int p = 0; p < 10; ++p) {
    drv.poll(static_cast<std::uint64_t>(p));
  }
  EXPECT_EQ(drv.stats().nmea.decoded, 401U);
  EXPECT_EQ(drv.stats().ring_overflow, 0U);
  EXPECT_EQ(drv.stats().faults(), 0U);
}

TEST(GnssDriver, FeedWithoutUart) {
  ScriptUart uart;
  GnssDriver drv(uart, GnssConfig{});
  const std::string s = kGga1 + kGga2;
  drv.feed(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), 42U);
  EXPECT_EQ(drv.latest(42U).sequence, 2U);
  EXPECT_EQ(uart.reads, 0U);
}

}  // namespace
}  // namespace tt::drivers::gnss
