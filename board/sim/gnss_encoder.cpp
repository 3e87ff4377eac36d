#include "gnss_encoder.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "drivers/crc.hpp"
#include "drivers/gnss/decode.hpp"
#include "drivers/gnss/geodesy.hpp"

namespace tt::board::sim {
namespace {

void put_u8(Bytes& b, std::uint8_t v) { b.push_back(v); }
void put_u16(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFFU));
  b.push_back(static_cast<std::uint8_t>(v >> 8U));
}
void put_u32(Bytes& b, std::uint32_t v) {
  for (unsigned i = 0U; i < 4U; ++i) {
    b.push_back(static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU));
  }
}
void put_i32(Bytes& b, std::int32_t v) {
  std::uint32_t u = 0U;
  std::memcpy(&u, &v, sizeof u);
  put_u32(b, u);
}
void put_i8(Bytes& b, int v) {
  const auto s = static_cast<std::int8_t>(v);
  std::uint8_t u = 0U;
  std::memcpy(&u, &s, 1U);
  b.push_back(u);
}
void put_f32(Bytes& b, float v) {
  std::uint32_t u = 0U;
  std::memcpy(&u, &v, sizeof u);
  put_u32(b, u);
}
void put_f64(Bytes& b, double v) {
  std::uint64_t u = 0U;
  std::memcpy(&u, &v, sizeof u);
  put_u32(b, static_cast<std::uint32_t>(u & 0xFFFFFFFFU));
  put_u32(b, static_cast<std::uint32_t>(u >> 32U));
}

/// Fixed-point text of v with `decimals` decimals.
std::string fmt_fixed(int decimals, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string nmea_time(const GnssFix& f) {
  if (!f.time.utc_valid) {
    return "";
  }
  const std::uint32_t ms = f.time.utc_ms_of_day;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02u%02u%02u.%02u", ms / 3600000U, (ms / 60000U) % 60U, (ms / 1000U) % 60U,
                (ms % 1000U) / 10U);
  return buf;
}

std::string lat_lon(const GnssFix& f, int decimals) {
  if (!f.position_valid) {
    return ",,,";
  }
  return nmea_angle(std::fabs(f.lat_deg), 2, decimals) + (f.lat_deg < 0.0 ? ",S," : ",N,") +
         nmea_angle(std::fabs(f.lon_deg), 3, decimals) + (f.lon_deg < 0.0 ? ",W" : ",E");
}

constexpr double kKnot = 1852.0 / 3600.0;

}  // namespace

std::uint8_t nmea_checksum(const std::string& body) {
  std::uint8_t x = 0U;
  for (const char c : body) {
    x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(c));
  }
  return x;
}

std::string nmea_sentence(const std::string& body) {
  char cs[8];
  std::snprintf(cs, sizeof cs, "*%02X\r\n", nmea_checksum(body));
  return "$" + body + cs;
}

std::string nmea_angle(double deg_abs, int deg_digits, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const auto total = static_cast<long long>(std::llround(deg_abs * 60.0 * scale));  // minutes * 10^d
  const auto per_deg = static_cast<long long>(std::llround(60.0 * scale));
  const long long deg = total / per_deg;
  const long long min_scaled = total % per_deg;
  const auto iscale = static_cast<long long>(std::llround(scale));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%0*lld%02lld.%0*lld", deg_digits, deg, min_scaled / iscale, decimals,
                min_scaled % iscale);
  return buf;
}

int gga_quality_code(FixQuality q) {
  switch (q) {
    case FixQuality::kSingle:
      return 1;
    case FixQuality::kDgnss:
      return 2;
    case FixQuality::kRtkFixed:
      return 4;
    case FixQuality::kRtkFloat:
      return 5;
    case FixQuality::kNone:
    default:
      return 0;
  }
}

std::uint8_t sbf_mode_code(FixQuality q) {
  switch (q) {
    case FixQuality::kSingle:
      return 1U;
    case FixQuality::kDgnss:
      return 2U;
    case FixQuality::kRtkFixed:
      return 4U;
    case FixQuality::kRtkFloat:
      return 5U;
    case FixQuality::kNone:
    default:
      return 0U;
  }
}

std::string nmea_gga(const GnssFix& f, const char* talker, int decimals) {
  const int q = f.position_valid ? gga_quality_code(f.quality) : 0;
  std::string s = std::string(talker) + "GGA," + nmea_time(f) + "," + lat_lon(f, decimals) + "," +
                  std::to_string(q) + "," + (f.num_sv > 0U ? std::to_string(f.num_sv) : std::string()) + ",0.9,";
  if (f.msl_valid) {
    s += fmt_fixed(3, f.height_msl_m) + ",M,";
    s += f.height_valid ? fmt_fixed(3, f.height_m - f.height_msl_m) + ",M," : std::string(",M,");
  } else {
    s += ",M,,M,";
  }
  s += q >= 2 ? "1.0,0001" : ",";
  return nmea_sentence(s);
}

std::string nmea_rmc(const GnssFix& f, const char* talker, int decimals) {
  const bool ok = f.position_valid && f.quality != FixQuality::kNone;
  char date[16] = "";
  if (f.time.date_valid) {
    std::snprintf(date, sizeof date, "%02u%02u%02u", f.time.day, f.time.month, f.time.year % 100U);
  }
  const char* mode = "N";
  switch (f.quality) {
    case FixQuality::kSingle:
      mode = "A";
      break;
    case FixQuality::kDgnss:
      mode = "D";
      break;
    case FixQuality::kRtkFloat:
      mode = "F";
      break;
    case FixQuality::kRtkFixed:
      mode = "R";
      break;
    case FixQuality::kNone:
    default:
      break;
  }
  std::string s = std::string(talker) + "RMC," + nmea_time(f) + (ok ? ",A," : ",V,") + lat_lon(f, decimals) + ",";
  if (f.velocity_valid) {
    s += fmt_fixed(3, static_cast<double>(f.speed_mps) / kKnot) + "," + fmt_fixed(2, static_cast<double>(f.course_deg));
  } else {
    s += ",";
  }
  s += std::string(",") + date + ",,," + (ok ? mode : "N");
  return nmea_sentence(s);
}

std::string nmea_vtg(const GnssFix& f, const char* talker) {
  if (!f.velocity_valid) {
    return nmea_sentence(std::string(talker) + "VTG,,T,,M,,N,,K,N");
  }
  const auto v = static_cast<double>(f.speed_mps);
  return nmea_sentence(std::string(talker) + "VTG," + fmt_fixed(2, static_cast<double>(f.course_deg)) + ",T,,M," +
                       fmt_fixed(3, v / kKnot) + ",N," + fmt_fixed(3, v * 3.6) + ",K,A");
}

std::string nmea_gst(const GnssFix& f, const char* talker) {
  return nmea_sentence(std::string(talker) + "GST," + nmea_time(f) + ",0.5,0.1,0.1,0.0," +
                       fmt_fixed(3, static_cast<double>(f.sigma_north_m)) + "," +
                       fmt_fixed(3, static_cast<double>(f.sigma_east_m)) + "," +
                       fmt_fixed(3, static_cast<double>(f.sigma_up_m)));
}

std::string nmea_hdt(float heading_deg, const char* talker) {
  return nmea_sentence(std::string(talker) + "HDT," + fmt_fixed(2, static_cast<double>(heading_deg)) + ",T");
}

Bytes ubx_frame(std::uint8_t cls, std::uint8_t id, const Bytes& payload) {
  Bytes b{drivers::gnss::kUbxSync1, drivers::gnss::kUbxSync2, cls, id};
  put_u16(b, static_cast<std::uint16_t>(payload.size()));
  b.insert(b.end(), payload.begin(), payload.end());
  std::uint8_t a = 0U;
  std::uint8_t c = 0U;
  drivers::gnss::ubx_checksum(b.data() + 2, b.size() - 2U, a, c);
  b.push_back(a);
  b.push_back(c);
  return b;
}

Bytes ubx_nav_pvt(const GnssFix& f, std::uint32_t itow_ms) {
  Bytes p;
  put_u32(p, itow_ms);
  put_u16(p, f.time.year);
  put_u8(p, f.time.month);
  put_u8(p, f.time.day);
  const std::uint32_t ms = f.time.utc_ms_of_day;
  put_u8(p, static_cast<std::uint8_t>(ms / 3600000U));
  put_u8(p, static_cast<std::uint8_t>((ms / 60000U) % 60U));
  put_u8(p, static_cast<std::uint8_t>((ms / 1000U) % 60U));
  put_u8(p, static_cast<std::uint8_t>((f.time.date_valid ? 0x01U : 0U) | (f.time.utc_valid ? 0x02U : 0U)));
  put_u32(p, 20U);                                                        // tAcc ns
  put_i32(p, static_cast<std::int32_t>((ms % 1000U) * 1000000U));         // nano
  const bool fix = f.position_valid && f.quality != FixQuality::kNone;
  put_u8(p, fix ? (f.height_valid ? 3U : 2U) : 0U);                        // fixType
  std::uint8_t flags = fix ? 0x01U : 0U;
  if (f.quality == FixQuality::kDgnss || f.quality == FixQuality::kRtkFloat || f.quality == FixQuality::kRtkFixed) {
    flags = static_cast<std::uint8_t>(flags | 0x02U);
  }
  if (f.quality == FixQuality::kRtkFloat) {
    flags = static_cast<std::uint8_t>(flags | 0x40U);
  }
  if (f.quality == FixQuality::kRtkFixed) {
    flags = static_cast<std::uint8_t>(flags | 0x80U);
  }
  put_u8(p, flags);
  put_u8(p, 0xE0U);  // flags2
  put_u8(p, f.num_sv);
  put_i32(p, static_cast<std::int32_t>(std::llround(f.lon_deg * 1e7)));
  put_i32(p, static_cast<std::int32_t>(std::llround(f.lat_deg * 1e7)));
  put_i32(p, static_cast<std::int32_t>(std::llround(f.height_m * 1e3)));
  put_i32(p, static_cast<std::int32_t>(std::llround(f.height_msl_m * 1e3)));
  put_u32(p, static_cast<std::uint32_t>(std::llround(static_cast<double>(f.sigma_north_m) * 1.41421356 * 1e3)));
  put_u32(p, static_cast<std::uint32_t>(std::llround(static_cast<double>(f.sigma_up_m) * 1e3)));
  const double v = static_cast<double>(f.speed_mps);
  const double c = static_cast<double>(f.course_deg) * drivers::gnss::kDegToRad;
  put_i32(p, static_cast<std::int32_t>(std::llround(v * std::cos(c) * 1e3)));  // velN
  put_i32(p, static_cast<std::int32_t>(std::llround(v * std::sin(c) * 1e3)));  // velE
  put_i32(p, 0);                                                               // velD
  put_i32(p, f.velocity_valid ? static_cast<std::int32_t>(std::llround(v * 1e3)) : -1);  // gSpeed
  put_i32(p, static_cast<std::int32_t>(std::llround(static_cast<double>(f.course_deg) * 1e5)));
  put_u32(p, 100U);  // sAcc
  put_u32(p, 100000U);  // headAcc
  put_u16(p, 150U);  // pDOP
  put_u16(p, 0U);    // flags3
  put_u32(p, 0U);    // reserved
  put_i32(p, 0);     // headVeh
  put_u16(p, 0U);    // magDec
  put_u16(p, 0U);    // magAcc
  return ubx_frame(drivers::gnss::kUbxClassNav, drivers::gnss::kUbxIdNavPvt, p);
}

Bytes ubx_nav_hpposllh(const GnssFix& f, std::uint32_t itow_ms) {
  Bytes p;
  put_u8(p, 0U);  // version
  put_u8(p, 0U);
  put_u8(p, 0U);
  put_u8(p, f.position_valid ? 0U : 1U);  // flags.invalidLlh
  put_u32(p, itow_ms);
  const long long lon_n = std::llround(f.lon_deg * 1e9);
  const long long lat_n = std::llround(f.lat_deg * 1e9);
  const long long h_t = std::llround(f.height_m * 1e4);  // 0.1 mm
  const long long m_t = std::llround(f.height_msl_m * 1e4);
  // Split into the standard field and the high-precision remainder (same sign rule as u-blox).
  auto split = [](long long v, long long unit, long long& hi, long long& lo) {
    hi = v / unit;  // truncation toward zero keeps |lo| < unit with the sign of v
    lo = v - hi * unit;
  };
  long long lon_hi = 0;
  long long lon_lo = 0;
  long long lat_hi = 0;
  long long lat_lo = 0;
  long long h_hi = 0;
  long long h_lo = 0;
  long long m_hi = 0;
  long long m_lo = 0;
  split(lon_n, 100, lon_hi, lon_lo);
  split(lat_n, 100, lat_hi, lat_lo);
  split(h_t, 10, h_hi, h_lo);
  split(m_t, 10, m_hi, m_lo);
  put_i32(p, static_cast<std::int32_t>(lon_hi));
  put_i32(p, static_cast<std::int32_t>(lat_hi));
  put_i32(p, static_cast<std::int32_t>(h_hi));
  put_i32(p, static_cast<std::int32_t>(m_hi));
  put_i8(p, static_cast<int>(lon_lo));
  put_i8(p, static_cast<int>(lat_lo));
  put_i8(p, static_cast<int>(h_lo));
  put_i8(p, static_cast<int>(m_lo));
  put_u32(p, static_cast<std::uint32_t>(std::llround(static_cast<double>(f.sigma_north_m) * 1.41421356 * 1e4)));
  put_u32(p, static_cast<std::uint32_t>(std::llround(static_cast<double>(f.sigma_up_m) * 1e4)));
  return ubx_frame(drivers::gnss::kUbxClassNav, drivers::gnss::kUbxIdNavHpposllh, p);
}

Bytes sbf_block(std::uint16_t number, std::uint8_t revision, const Bytes& body) {
  Bytes b{0x24U, 0x40U, 0U, 0U};
  put_u16(b, static_cast<std::uint16_t>((number & 0x1FFFU) | (static_cast<unsigned>(revision) << 13U)));
  std::size_t len = 8U + body.size();
  len = (len + 3U) & ~static_cast<std::size_t>(3U);
  put_u16(b, static_cast<std::uint16_t>(len));
  b.insert(b.end(), body.begin(), body.end());
  b.resize(len, 0U);
  const std::uint16_t crc = drivers::crc16_ccitt(b.data() + 4, len - 4U);
  b[2] = static_cast<std::uint8_t>(crc & 0xFFU);
  b[3] = static_cast<std::uint8_t>(crc >> 8U);
  return b;
}

namespace {

Bytes sbf_pvt(const GnssFix& f, bool geodetic, std::uint8_t revision, int mode, std::uint8_t error) {
  Bytes p;
  put_u32(p, f.time.gps_tow_valid ? f.time.gps_tow_ms : 0xFFFFFFFFU);
  put_u16(p, f.time.gps_week_valid ? f.time.gps_week : 0xFFFFU);
  const std::uint8_t m = mode >= 0 ? static_cast<std::uint8_t>(mode)
                                   : static_cast<std::uint8_t>(sbf_mode_code(f.position_valid ? f.quality
                                                                                              : FixQuality::kNone) |
                                                               (f.height_valid ? 0U : 0x40U));
  put_u8(p, m);
  put_u8(p, error);
  const bool pos = f.position_valid && (m & 0x0FU) != 0U;
  const double dnu = drivers::gnss::kSbfDoNotUse;
  const auto dnu_f = static_cast<float>(dnu);
  if (geodetic) {
    put_f64(p, pos ? f.lat_deg * drivers::gnss::kDegToRad : dnu);
    put_f64(p, pos ? f.lon_deg * drivers::gnss::kDegToRad : dnu);
    put_f64(p, pos ? f.height_m : dnu);
  } else {
    drivers::gnss::Geodetic g;
    g.lat_deg = f.lat_deg;
    g.lon_deg = f.lon_deg;
    g.height_m = f.height_m;
    const drivers::gnss::Ecef e = drivers::gnss::geodetic_to_ecef(g);
    put_f64(p, pos ? e.x : dnu);
    put_f64(p, pos ? e.y : dnu);
    put_f64(p, pos ? e.z : dnu);
  }
  put_f32(p, pos && f.msl_valid ? static_cast<float>(f.height_m - f.height_msl_m) : dnu_f);  // Undulation
  const double c = static_cast<double>(f.course_deg) * drivers::gnss::kDegToRad;
  const double v = static_cast<double>(f.speed_mps);
  const bool vel = pos && f.velocity_valid;
  if (geodetic) {
    put_f32(p, vel ? static_cast<float>(v * std::cos(c)) : dnu_f);  // Vn
    put_f32(p, vel ? static_cast<float>(v * std::sin(c)) : dnu_f);  // Ve
    put_f32(p, vel ? 0.0F : dnu_f);                                  // Vu
  } else {
    const double lat = f.lat_deg * drivers::gnss::kDegToRad;
    const double lon = f.lon_deg * drivers::gnss::kDegToRad;
    const double vn = v * std::cos(c);
    const double ve = v * std::sin(c);
    put_f32(p, vel ? static_cast<float>(-std::sin(lat) * std::cos(lon) * vn - std::sin(lon) * ve) : dnu_f);
    put_f32(p, vel ? static_cast<float>(-std::sin(lat) * std::sin(lon) * vn + std::cos(lon) * ve) : dnu_f);
    put_f32(p, vel ? static_cast<float>(std::cos(lat) * vn) : dnu_f);
  }
  put_f32(p, vel ? f.course_deg : dnu_f);  // COG
  put_f64(p, 0.5);                         // RxClkBias ms
  put_f32(p, 0.0F);                        // RxClkDrift
  put_u8(p, 0U);                           // TimeSystem GPS
  put_u8(p, 0U);                           // Datum WGS-84
  put_u8(p, pos ? f.num_sv : 255U);        // NrSV
  put_u8(p, 0U);                           // WACorrInfo
  put_u16(p, 0U);                          // ReferenceID
  put_u16(p, 100U);                        // MeanCorrAge 0.01 s
  put_u32(p, 0U);                          // SignalInfo
  put_u8(p, 0U);                           // AlertFlag
  if (revision >= 1U) {
    put_u8(p, 1U);   // NrBases
    put_u16(p, 0U);  // PPPInfo
  }
  if (revision >= 2U) {
    put_u16(p, 10U);  // Latency 0.0001 s
    const bool acc = pos && f.accuracy_valid;
    put_u16(p, acc ? static_cast<std::uint16_t>(std::lround(static_cast<double>(f.sigma_north_m) * 2.8284271 * 100.0))
                   : 65535U);
    put_u16(p, acc ? static_cast<std::uint16_t>(std::lround(static_cast<double>(f.sigma_up_m) * 200.0)) : 65535U);
    put_u8(p, 0U);  // Misc
  }
  return sbf_block(geodetic ? drivers::gnss::kSbfIdPvtGeodetic : drivers::gnss::kSbfIdPvtCartesian, revision, p);
}

}  // namespace

Bytes sbf_pvt_geodetic(const GnssFix& f, std::uint8_t revision, int mode, std::uint8_t error) {
  return sbf_pvt(f, true, revision, mode, error);
}

Bytes sbf_pvt_cartesian(const GnssFix& f, std::uint8_t revision, int mode, std::uint8_t error) {
  return sbf_pvt(f, false, revision, mode, error);
}

}  // namespace tt::board::sim
