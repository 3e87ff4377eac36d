// Simulated twin: the GNSS byte-stream generator (board/sim) encodes a truth trajectory in
// NMEA, UBX and SBF with noise and dropouts; the real driver decodes it through the simulated
// UART. Checks: every sent epoch is decoded, positions match the encoded fix to the protocol's
// resolution, ENU matches the truth within the noise, dropouts are gaps, not faults.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "drivers/gnss/gnss_driver.hpp"
#include "gnss_sim.hpp"

namespace tt::drivers::gnss {
namespace {

using board::sim::EnuPoint;
using board::sim::GnssProtocol;
using board::sim::GnssSimConfig;
using board::sim::GnssStreamGenerator;
using board::sim::SimUart;

EnuPoint circle(double t) {
  // The paper's test field is a few tens of metres; 1 m/s on a 20 m radius circle.
  const double w = 1.0 / 20.0;
  return EnuPoint{20.0 * std::sin(w * t), 20.0 * (1.0 - std::cos(w * t)), 0.1 * std::sin(t)};
}

struct SimRun {
  std::size_t sent = 0U;
  std::size_t decoded = 0U;
  double max_pos_err_deg = 0.0;  // decoded vs encoded fix
  double max_enu_err_m = 0.0;    // decoded ENU vs truth
  GnssStats stats{};
};

SimRun run_protocol(GnssProtocol p, double noise_m, double dropout, std::size_t chunk, FixQuality q) {
  GnssSimConfig cfg;
  cfg.origin = Geodetic{52.2345, 5.6789, 12.0};
  cfg.protocol = p;
  cfg.quality = q;
  cfg.noise_m = noise_m;
  cfg.dropout_probability = dropout;
  cfg.seed = 7U;
  GnssStreamGenerator gen(cfg, circle);
  SimUart uart(chunk);
  GnssConfig dcfg;
  dcfg.origin_valid = true;
  dcfg.origin = cfg.origin;
  GnssDriver drv(uart, dcfg);
  SimRun r;
  std::uint32_t last_seq = 0U;
  constexpr double kDt = 0.2;  // 5 Hz
  for (int k = 0; k < 300; ++k) {
    const double t = k * kDt;
    uart.push(gen.epoch(t));
    const auto now_us = static_cast<std::uint64_t>(std::llround(t * 1e6));
    for (int i = 0; i < 4; ++i) {  // the 100 Hz loop polls several times per epoch
      drv.poll(now_us + static_cast<std::uint64_t>(i) * 10000U);
    }
    const auto& ep = gen.epochs().back();
    r.sent += ep.dropped ? 0U : 1U;
    const GnssSample s = drv.latest(now_us);
    if (!ep.dropped) {
      EXPECT_NE(s.sequence, last_seq) << "epoch " << k << " not decoded";
      if (s.sequence != last_seq) {
        ++r.decoded;
        last_seq = s.sequence;
        EXPECT_EQ(s.fix.quality, q);
        if (p == GnssProtocol::kSbf) {  // SBF reports GPS time only
          EXPECT_EQ(s.fix.time.gps_tow_ms, ep.sent.time.gps_tow_ms);
          EXPECT_FALSE(s.fix.time.utc_valid);
        } else {
          EXPECT_EQ(s.fix.time.utc_ms_of_day, ep.sent.time.utc_ms_of_day);
        }
        r.max_pos_err_deg = std::fmax(r.max_pos_err_deg, std::fabs(s.fix.lat_deg - ep.sent.lat_deg));
        r.max_pos_err_deg = std::fmax(r.max_pos_err_deg, std::fabs(s.fix.lon_deg - ep.sent.lon_deg));
        EXPECT_TRUE(s.enu_valid);
        const double de = static_cast<double>(s.enu.east_m) - ep.truth.east_m;
        const double dn = static_cast<double>(s.enu.north_m) - ep.truth.north_m;
        r.max_enu_err_m = std::fmax(r.max_enu_err_m, std::hypot(de, dn));
      }
    } else {
      EXPECT_EQ(s.sequence, last_seq) << "a dropped epoch produced a fix";
    }
  }
  r.stats = drv.stats();
  return r;
}

TEST(GnssSim, NmeaGgaRmcStream) {
  const SimRun r = run_protocol(GnssProtocol::kNmea, 0.02, 0.05, 13U, FixQuality::kRtkFixed);
  EXPECT_EQ(r.decoded, r.sent);
  EXPECT_LT(r.sent, 300U);  // some dropouts happened
  EXPECT_LE(r.max_pos_err_deg, 0.5e-8 / 60.0 + 1e-12);  // 8 decimals of minutes
  EXPECT_LT(r.max_enu_err_m, 0.02 * 6.0);               // 6 sigma of 2-D noise
  EXPECT_EQ(r.stats.faults(), 0U);
  EXPECT_EQ(r.stats.nmea.decoded, 2U * r.sent);
}

TEST(GnssSim, UbxNavPvtWithHighPrecision) {
  const SimRun r = run_protocol(GnssProtocol::kUbx, 0.02, 0.05, 0U, FixQuality::kRtkFloat);
  EXPECT_EQ(r.decoded, r.sent);
  EXPECT_LE(r.max_pos_err_deg, 0.5e-9 + 1e-12);  // NAV-HPPOSLLH resolution
  EXPECT_LT(r.max_enu_err_m, 0.12);
  EXPECT_EQ(r.stats.faults(), 0U);
}

TEST(GnssSim, SbfPvtGeodeticRtkFixed) {
  const SimRun r = run_protocol(GnssProtocol::kSbf, 0.02, 0.05, 7U, FixQuality::kRtkFixed);
  EXPECT_EQ(r.decoded, r.sent);
  EXPECT_LE(r.max_pos_err_deg, 1e-13);  // float64 radians
  EXPECT_LT(r.max_enu_err_m, 0.12);
  EXPECT_EQ(r.stats.faults(), 0U);
}

TEST(GnssSim, NoiselessTruthIsReproducedToMillimetres) {
  const SimRun r = run_protocol(GnssProtocol::kSbf, 0.0, 0.0, 0U, FixQuality::kRtkFixed);
  EXPECT_EQ(r.decoded, 300U);
  EXPECT_LT(r.max_enu_err_m, 1e-3);  // float32 ENU within 30 m of the origin
}

TEST(GnssSim, DriverPollOnTheSimulatedUartDoesNotAllocate) {
  GnssSimConfig cfg;
  cfg.origin = Geodetic{52.2345, 5.6789, 12.0};
  cfg.protocol = GnssProtocol::kUbx;
  GnssStreamGenerator gen(cfg, circle);
  SimUart uart(0U);
  uart.push(gen.run(0.0, 2.0, 0.2));  // bytes generated before the guard is armed
  static GnssDriver drv(uart, GnssConfig{});
  {
    tt::test::AllocGuard guard;
    drv.poll(0U);
    EXPECT_EQ(guard.allocations(), 0U);
  }
  EXPECT_EQ(drv.latest(0U).sequence, 10U);
}

TEST(GnssSim, UartOverrunLosesBytesTheParserRecovers) {
  GnssSimConfig cfg;
  cfg.origin = Geodetic{52.2345, 5.6789, 12.0};
  cfg.protocol = GnssProtocol::kSbf;
  GnssStreamGenerator gen(cfg, circle);
  SimUart uart(0U);
  GnssDriver drv(uart, GnssConfig{});
  uart.push(gen.epoch(0.0));
  uart.overrun(10U);  // head of the first block lost
  uart.push(gen.epoch(0.2));
  drv.poll(0U);
  EXPECT_EQ(drv.latest(0U).sequence, 1U);  // only the intact second epoch
  EXPECT_EQ(drv.uart_errors().overrun, 1U);
}

}  // namespace
}  // namespace tt::drivers::gnss
