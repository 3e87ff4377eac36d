#include "firmware/driver_adapters.hpp"

namespace tt::fw {

namespace {
FixQuality map_quality(drivers::gnss::FixQuality q) noexcept {
  switch (q) {
    case drivers::gnss::FixQuality::kNone: return FixQuality::kNone;
    case drivers::gnss::FixQuality::kSingle: return FixQuality::kSingle;
    case drivers::gnss::FixQuality::kDgnss: return FixQuality::kDgps;
    case drivers::gnss::FixQuality::kRtkFloat: return FixQuality::kRtkFloat;
    case drivers::gnss::FixQuality::kRtkFixed: return FixQuality::kRtkFixed;
  }
  return FixQuality::kNone;
}
}  // namespace

GnssSample to_fw_gnss(const drivers::gnss::GnssSample& tractor, const drivers::gnss::GnssSample& trailer) noexcept {
  GnssSample g{};
  g.seq = (tractor.sequence << 16U) ^ (trailer.sequence & 0xFFFFU);
  g.t_us = tractor.sample_time_us < trailer.sample_time_us ? tractor.sample_time_us : trailer.sample_time_us;
  const FixQuality qt = tractor.valid ? map_quality(tractor.fix.quality) : FixQuality::kNone;
  const FixQuality qi = trailer.valid ? map_quality(trailer.fix.quality) : FixQuality::kNone;
  g.quality = static_cast<std::uint8_t>(qt) < static_cast<std::uint8_t>(qi) ? qt : qi;
  g.tractor_valid = tractor.valid && tractor.enu_valid && tractor.fix.position_valid;
  g.trailer_valid = trailer.valid && trailer.enu_valid && trailer.fix.position_valid;
  g.x_t_m = tractor.enu.east_m;
  g.y_t_m = tractor.enu.north_m;
  g.x_i_m = trailer.enu.east_m;
  g.y_i_m = trailer.enu.north_m;
  return g;
}

SteeringSample to_fw_steering(const drivers::sensors::AngleSample& delta_t, const drivers::sensors::AngleSample& delta_i,
                              const drivers::sensors::AngleSample& beta, std::uint64_t now_us) noexcept {
  SteeringSample s{};
  s.t_us = now_us;
  s.delta_t_valid = delta_t.valid;
  s.delta_i_valid = delta_i.valid;
  s.beta_valid = beta.valid;
  s.delta_t_rad = delta_t.angle_rad.to_float();
  s.delta_i_rad = delta_i.angle_rad.to_float();
  s.beta_rad = beta.angle_rad.to_float();
  return s;
}

}  // namespace tt::fw
