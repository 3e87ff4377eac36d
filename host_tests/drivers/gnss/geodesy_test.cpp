#include <gtest/gtest.h>

#include <cmath>

#include "drivers/gnss/geodesy.hpp"

namespace tt::drivers::gnss {
namespace {

TEST(Geodesy, EcefOfKnownPoints) {
  const Ecef e0 = geodetic_to_ecef(Geodetic{0.0, 0.0, 0.0});
  EXPECT_NEAR(e0.x, kWgs84A, 1e-6);
  EXPECT_NEAR(e0.y, 0.0, 1e-6);
  EXPECT_NEAR(e0.z, 0.0, 1e-6);
  const Ecef np = geodetic_to_ecef(Geodetic{90.0, 0.0, 0.0});
  EXPECT_NEAR(np.z, kWgs84A * (1.0 - kWgs84F), 1e-6);  // semi-minor axis
  EXPECT_NEAR(std::hypot(np.x, np.y), 0.0, 1e-6);
}

TEST(Geodesy, EcefRoundTripIsSubMillimetre) {
  for (double lat = -89.5; lat <= 89.5; lat += 7.3) {
    for (double lon = -179.0; lon <= 179.0; lon += 23.7) {
      for (const double h : {-50.0, 0.0, 131.186, 2500.0}) {
        const Geodetic g{lat, lon, h};
        Geodetic back;
        ASSERT_TRUE(ecef_to_geodetic(geodetic_to_ecef(g), back));
        EXPECT_NEAR(back.lat_deg, lat, 1e-10);  // 1e-10 deg = 11 um
        EXPECT_NEAR(back.lon_deg, lon, 1e-10);
        EXPECT_NEAR(back.height_m, h, 1e-6);
      }
    }
  }
  Geodetic g;
  EXPECT_FALSE(ecef_to_geodetic(Ecef{1.0, 2.0, 3.0}, g));  // Earth's centre: no fix
}

TEST(Geodesy, EnuAxes) {
  LocalFrame fr;
  EXPECT_FALSE(fr.valid());
  EXPECT_FALSE(fr.set_origin(Geodetic{91.0, 0.0, 0.0}));
  ASSERT_TRUE(fr.set_origin(Geodetic{47.1290927, 15.2120432, 869.218}));
  const double m_per_deg_lat = 111200.0;  // about, at 47 deg
  double e = 0.0;
  double n = 0.0;
  double u = 0.0;
  fr.to_enu(Geodetic{47.1290927 + 1e-5, 15.2120432, 869.218}, e, n, u);
  EXPECT_NEAR(n, 1e-5 * m_per_deg_lat, 0.01);
  EXPECT_NEAR(e, 0.0, 1e-6);
  EXPECT_NEAR(u, 0.0, 1e-4);
  fr.to_enu(Geodetic{47.1290927, 15.2120432 + 1e-5, 869.218}, e, n, u);
  EXPECT_GT(e, 0.7);
  EXPECT_LT(e, 0.8);
  EXPECT_NEAR(n, 0.0, 1e-6);
  const Enu up = fr.to_enu(Geodetic{47.1290927, 15.2120432, 870.218});
  EXPECT_NEAR(static_cast<double>(up.up_m), 1.0, 1e-6);
}

TEST(Geodesy, FromEnuInvertsToEnu) {
  LocalFrame fr;
  ASSERT_TRUE(fr.set_origin(Geodetic{41.575, -93.7506, 246.7}));
  const Geodetic g = fr.from_enu(123.456, -987.654, 2.5);
  double e = 0.0;
  double n = 0.0;
  double u = 0.0;
  fr.to_enu(g, e, n, u);
  EXPECT_NEAR(e, 123.456, 1e-6);
  EXPECT_NEAR(n, -987.654, 1e-6);
  EXPECT_NEAR(u, 2.5, 1e-6);
}

TEST(Geodesy, Float32EnuKeepsMillimetresWithinTwoKilometres) {
  LocalFrame fr;
  ASSERT_TRUE(fr.set_origin(Geodetic{52.0, 5.0, 10.0}));
  const Geodetic g = fr.from_enu(1999.9876, -1500.0012, 0.5);
  const Enu f = fr.to_enu(g);
  EXPECT_NEAR(static_cast<double>(f.east_m), 1999.9876, 1e-3);
  EXPECT_NEAR(static_cast<double>(f.north_m), -1500.0012, 1e-3);
}

}  // namespace
}  // namespace tt::drivers::gnss
