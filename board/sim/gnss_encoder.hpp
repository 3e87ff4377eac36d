// Host-only encoders of the GNSS protocols the drivers decode: NMEA GGA/RMC/VTG/GST/HDT,
// UBX NAV-PVT/NAV-HPPOSLLH and SBF PVTGeodetic/PVTCartesian (revisions 0..2), written from
// the public protocol layouts. Used by the simulated receiver and to make test vectors that no
// shared capture holds (e.g. RTK-fixed SBF epochs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/gnss/types.hpp"

namespace tt::board::sim {

using drivers::gnss::FixQuality;
using drivers::gnss::GnssFix;
using Bytes = std::vector<std::uint8_t>;

/// NMEA checksum (XOR of the characters between '$' and '*').
std::uint8_t nmea_checksum(const std::string& body);
/// "$" + body + "*hh\r\n".
std::string nmea_sentence(const std::string& body);

/// GGA from a fix (time: utc_ms_of_day; position with `decimals` decimals of minutes;
/// MSL height and geoid separation when height_valid / msl_valid).
std::string nmea_gga(const GnssFix& f, const char* talker = "GP", int decimals = 7);
std::string nmea_rmc(const GnssFix& f, const char* talker = "GP", int decimals = 7);
std::string nmea_vtg(const GnssFix& f, const char* talker = "GP");
std::string nmea_gst(const GnssFix& f, const char* talker = "GP");
std::string nmea_hdt(float heading_deg, const char* talker = "GP");
/// Format angle as [d]ddmm.mmm with `decimals` decimals; `deg_digits` 2 (lat) or 3 (lon).
std::string nmea_angle(double deg_abs, int deg_digits, int decimals);

/// Whole UBX frame (sync, class, id, length, payload, checksum).
Bytes ubx_frame(std::uint8_t cls, std::uint8_t id, const Bytes& payload);
Bytes ubx_nav_pvt(const GnssFix& f, std::uint32_t itow_ms);
Bytes ubx_nav_hpposllh(const GnssFix& f, std::uint32_t itow_ms);

/// Whole SBF block: sync, CRC, ID (number | revision << 13), length (padded to 4), body.
Bytes sbf_block(std::uint16_t number, std::uint8_t revision, const Bytes& body_after_header);
/// PVTGeodetic (4007) / PVTCartesian (4006). `mode` < 0: derived from f.quality.
Bytes sbf_pvt_geodetic(const GnssFix& f, std::uint8_t revision = 2U, int mode = -1, std::uint8_t error = 0U);
Bytes sbf_pvt_cartesian(const GnssFix& f, std::uint8_t revision = 2U, int mode = -1, std::uint8_t error = 0U);

int gga_quality_code(FixQuality q);
std::uint8_t sbf_mode_code(FixQuality q);

}  // namespace tt::board::sim
