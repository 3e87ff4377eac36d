// WGS-84 geodesy for the GNSS driver: geodetic <-> ECEF and a local east-north-up (ENU)
// tangent frame about a configured origin. Geodetic and ECEF arithmetic is float64
// (DEV-GNSS-01); the ENU output handed to the estimator is float32 metres.
#pragma once

#include <cstdint>

namespace tt::drivers::gnss {

inline constexpr double kWgs84A = 6378137.0;                  // semi-major axis [m]
inline constexpr double kWgs84F = 1.0 / 298.257223563;        // flattening
inline constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);  // first eccentricity squared
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

struct Ecef {  // MISRA-DEV DEV-GNSS-01 float64 Earth-centred, Earth-fixed [m]
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct Geodetic {  // MISRA-DEV DEV-GNSS-01
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;  ///< ellipsoidal
};

/// Local tangent-plane coordinates [m] for the estimator.
struct Enu {
  float east_m = 0.0F;
  float north_m = 0.0F;
  float up_m = 0.0F;
};

[[nodiscard]] Ecef geodetic_to_ecef(const Geodetic& g) noexcept;
/// Closed-form (Heikkinen 1982) ECEF to geodetic, no iteration. Returns false (and leaves `out`
/// untouched) for points within 50 km of the Earth's centre, where no geodetic fix exists.
[[nodiscard]] bool ecef_to_geodetic(const Ecef& e, Geodetic& out) noexcept;
/// Range check of a geodetic position: |lat| <= 90, |lon| <= 180, -1 km < h < 100 km.
[[nodiscard]] bool geodetic_in_range(const Geodetic& g) noexcept;

/// ENU frame about an origin. Until an origin is set, valid() is false and to_enu() returns 0.
class LocalFrame {
 public:
  /// Set the origin; false (frame unchanged) when it is out of range.
  [[nodiscard]] bool set_origin(const Geodetic& origin) noexcept;
  [[nodiscard]] bool valid() const noexcept { return valid_; }
  [[nodiscard]] const Geodetic& origin() const noexcept { return origin_; }
  /// ENU of a point, float64 (for tools and tests).
  void to_enu(const Geodetic& g, double& e, double& n, double& u) const noexcept;
  /// ENU of a point in float32 metres (the estimator's measurement).
  [[nodiscard]] Enu to_enu(const Geodetic& g) const noexcept;
  /// Inverse: ENU (float64) back to geodetic (simulator, tests).
  [[nodiscard]] Geodetic from_enu(double e, double n, double u) const noexcept;

 private:
  Geodetic origin_{};
  Ecef origin_ecef_{};
  double sin_lat_ = 0.0;
  double cos_lat_ = 1.0;
  double sin_lon_ = 0.0;
  double cos_lon_ = 1.0;
  bool valid_ = false;
};

}  // namespace tt::drivers::gnss
