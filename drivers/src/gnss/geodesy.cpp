#include "drivers/gnss/geodesy.hpp"

#include <cmath>

namespace tt::drivers::gnss {

Ecef geodetic_to_ecef(const Geodetic& g) noexcept {
  const double lat = g.lat_deg * kDegToRad;
  const double lon = g.lon_deg * kDegToRad;
  const double sl = std::sin(lat);
  const double cl = std::cos(lat);
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * sl * sl);
  Ecef e;
  e.x = (n + g.height_m) * cl * std::cos(lon);
  e.y = (n + g.height_m) * cl * std::sin(lon);
  e.z = (n * (1.0 - kWgs84E2) + g.height_m) * sl;
  return e;
}

bool ecef_to_geodetic(const Ecef& e, Geodetic& out) noexcept {
  const double a = kWgs84A;
  const double b = a * (1.0 - kWgs84F);
  const double a2 = a * a;
  const double b2 = b * b;
  const double e2 = kWgs84E2;
  const double ep2 = (a2 - b2) / b2;
  const double r2 = e.x * e.x + e.y * e.y;
  const double p = std::sqrt(r2);
  if (!std::isfinite(p) || !std::isfinite(e.z) || (r2 + e.z * e.z) < 2.5e9) {  // |r| < 50 km
    return false;
  }
  const double z2 = e.z * e.z;
  const double f = 54.0 * b2 * z2;
  const double g = r2 + (1.0 - e2) * z2 - e2 * (a2 - b2);
  const double c = e2 * e2 * f * r2 / (g * g * g);
  const double s = std::cbrt(1.0 + c + std::sqrt(c * c + 2.0 * c));
  const double k = s + 1.0 + 1.0 / s;
  const double pp = f / (3.0 * k * k * g * g);
  const double q = std::sqrt(1.0 + 2.0 * e2 * e2 * pp);
  const double r0_arg = 0.5 * a2 * (1.0 + 1.0 / q) - pp * (1.0 - e2) * z2 / (q * (1.0 + q)) - 0.5 * pp * r2;
  const double r0 = -(pp * e2 * p) / (1.0 + q) + std::sqrt(r0_arg > 0.0 ? r0_arg : 0.0);
  const double t = p - e2 * r0;
  const double u = std::sqrt(t * t + z2);
  const double v = std::sqrt(t * t + (1.0 - e2) * z2);
  const double z0 = b2 * e.z / (a * v);
  Geodetic r;
  r.height_m = u * (1.0 - b2 / (a * v));
  r.lat_deg = std::atan2(e.z + ep2 * z0, p) * kRadToDeg;
  r.lon_deg = std::atan2(e.y, e.x) * kRadToDeg;
  if (!std::isfinite(r.lat_deg) || !std::isfinite(r.lon_deg) || !std::isfinite(r.height_m)) {
    return false;
  }
  out = r;
  return true;
}

bool geodetic_in_range(const Geodetic& g) noexcept {
  return std::isfinite(g.lat_deg) && std::isfinite(g.lon_deg) && std::isfinite(g.height_m) && g.lat_deg >= -90.0 &&
         g.lat_deg <= 90.0 && g.lon_deg >= -180.0 && g.lon_deg <= 180.0 && g.height_m > -1000.0 &&
         g.height_m < 100000.0;
}

bool LocalFrame::set_origin(const Geodetic& origin) noexcept {
  if (!geodetic_in_range(origin)) {
    return false;
  }
  origin_ = origin;
  origin_ecef_ = geodetic_to_ecef(origin);
  sin_lat_ = std::sin(origin.lat_deg * kDegToRad);
  cos_lat_ = std::cos(origin.lat_deg * kDegToRad);
  sin_lon_ = std::sin(origin.lon_deg * kDegToRad);
  cos_lon_ = std::cos(origin.lon_deg * kDegToRad);
  valid_ = true;
  return true;
}

void LocalFrame::to_enu(const Geodetic& g, double& e, double& n, double& u) const noexcept {
  if (!valid_) {
    e = 0.0;
    n = 0.0;
    u = 0.0;
    return;
  }
  const Ecef p = geodetic_to_ecef(g);
  const double dx = p.x - origin_ecef_.x;
  const double dy = p.y - origin_ecef_.y;
  const double dz = p.z - origin_ecef_.z;
  e = -sin_lon_ * dx + cos_lon_ * dy;
  n = -sin_lat_ * cos_lon_ * dx - sin_lat_ * sin_lon_ * dy + cos_lat_ * dz;
  u = cos_lat_ * cos_lon_ * dx + cos_lat_ * sin_lon_ * dy + sin_lat_ * dz;
}

Enu LocalFrame::to_enu(const Geodetic& g) const noexcept {
  double e = 0.0;
  double n = 0.0;
  double u = 0.0;
  to_enu(g, e, n, u);
  Enu r;
  r.east_m = static_cast<float>(e);
  r.north_m = static_cast<float>(n);
  r.up_m = static_cast<float>(u);
  return r;
}

Geodetic LocalFrame::from_enu(double e, double n, double u) const noexcept {
  Ecef p = origin_ecef_;
  p.x += -sin_lon_ * e - sin_lat_ * cos_lon_ * n + cos_lat_ * cos_lon_ * u;
  p.y += cos_lon_ * e - sin_lat_ * sin_lon_ * n + cos_lat_ * sin_lon_ * u;
  p.z += cos_lat_ * n + sin_lat_ * u;
  Geodetic g = origin_;
  const bool ok = ecef_to_geodetic(p, g);
  return ok ? g : origin_;
}

}  // namespace tt::drivers::gnss
