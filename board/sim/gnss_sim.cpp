#include "gnss_sim.hpp"

#include <cmath>
#include <utility>

namespace tt::board::sim {

GnssStreamGenerator::GnssStreamGenerator(const GnssSimConfig& cfg, Trajectory truth)
    : cfg_(cfg), truth_(std::move(truth)), rng_(cfg.seed) {
  static_cast<void>(frame_.set_origin(cfg_.origin));
}

Bytes GnssStreamGenerator::epoch(double t_s) {
  GnssSimEpoch ep;
  ep.t_s = t_s;
  ep.truth = truth_(t_s);
  const double e = ep.truth.east_m + cfg_.noise_m * noise_(rng_);
  const double n = ep.truth.north_m + cfg_.noise_m * noise_(rng_);
  const double u = ep.truth.up_m + cfg_.noise_m * noise_(rng_);
  ep.dropped = uniform_(rng_) < cfg_.dropout_probability;
  const drivers::gnss::Geodetic g = frame_.from_enu(e, n, u);
  GnssFix& f = ep.sent;
  f.quality = cfg_.quality;
  f.position_valid = cfg_.quality != FixQuality::kNone;
  f.lat_deg = g.lat_deg;
  f.lon_deg = g.lon_deg;
  f.height_m = g.height_m;
  f.height_valid = true;
  f.height_msl_m = g.height_m - 47.4;  // constant geoid undulation of the simulated site
  f.msl_valid = true;
  f.num_sv = 18U;
  const auto tow = static_cast<std::uint32_t>(cfg_.start_tow_ms + static_cast<std::uint32_t>(std::llround(t_s * 1000.0)));
  f.time.gps_tow_ms = tow;
  f.time.gps_tow_valid = true;
  f.time.gps_week = cfg_.gps_week;
  f.time.gps_week_valid = true;
  f.time.utc_ms_of_day = (tow + 604800000U - cfg_.leap_seconds * 1000U) % 86400000U;
  f.time.utc_valid = true;
  f.time.year = cfg_.year;
  f.time.month = cfg_.month;
  f.time.day = cfg_.day;
  f.time.date_valid = true;
  // Velocity from the truth trajectory (central difference).
  const EnuPoint a = truth_(t_s - 0.05);
  const EnuPoint b = truth_(t_s + 0.05);
  const double ve = (b.east_m - a.east_m) / 0.1;
  const double vn = (b.north_m - a.north_m) / 0.1;
  f.speed_mps = static_cast<float>(std::hypot(ve, vn));
  double course = std::atan2(ve, vn) * drivers::gnss::kRadToDeg;
  if (course < 0.0) {
    course += 360.0;
  }
  f.course_deg = static_cast<float>(course);
  f.velocity_valid = true;
  f.sigma_north_m = static_cast<float>(cfg_.noise_m);
  f.sigma_east_m = static_cast<float>(cfg_.noise_m);
  f.sigma_up_m = static_cast<float>(cfg_.noise_m);
  f.accuracy_valid = true;
  epochs_.push_back(ep);
  if (ep.dropped) {
    return {};
  }
  Bytes out;
  switch (cfg_.protocol) {
    case GnssProtocol::kNmea: {
      const std::string s = nmea_gga(f, cfg_.talker, cfg_.nmea_decimals) + nmea_rmc(f, cfg_.talker, cfg_.nmea_decimals);
      out.assign(s.begin(), s.end());
      break;
    }
    case GnssProtocol::kUbx: {
      out = ubx_nav_pvt(f, tow);
      if (cfg_.ubx_high_precision) {
        const Bytes hp = ubx_nav_hpposllh(f, tow);
        out.insert(out.end(), hp.begin(), hp.end());
      }
      break;
    }
    case GnssProtocol::kSbf:
    default:
      out = sbf_pvt_geodetic(f, 2U);
      break;
  }
  return out;
}

Bytes GnssStreamGenerator::run(double t0_s, double t1_s, double dt_s) {
  Bytes out;
  const auto n = static_cast<long long>(std::floor((t1_s - t0_s) / dt_s + 1e-9));
  for (long long k = 0; k < n; ++k) {
    const Bytes b = epoch(t0_s + static_cast<double>(k) * dt_s);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

void SimUart::overrun(std::size_t n) {
  const std::size_t d = n < pending_.size() ? n : pending_.size();
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(d));
  ++errors_.overrun;
}

std::size_t SimUart::read(std::uint8_t* buf, std::size_t max) noexcept {
  std::size_t n = pending_.size() < max ? pending_.size() : max;
  if (chunk_ != 0U && n > chunk_) {
    n = chunk_;
  }
  for (std::size_t i = 0U; i < n; ++i) {
    buf[i] = pending_.front();
    pending_.pop_front();
  }
  return n;
}

}  // namespace tt::board::sim
