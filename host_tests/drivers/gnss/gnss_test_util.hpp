// Helpers shared by the GNSS tests: run a byte stream through the ring + stream parser.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "drivers/gnss/stream_parser.hpp"

namespace tt::drivers::gnss::test {

struct Decoded {
  std::vector<Message> messages;
  GnssStats stats{};
};

/// Push `bytes` into a ring in chunks of `chunk` bytes (0 = as much as fits) and collect every
/// decoded message.
inline Decoded decode_stream(const std::vector<std::uint8_t>& bytes, std::size_t chunk = 0U) {
  Decoded d;
  auto ring = std::make_unique<GnssRing>();
  StreamParser parser;
  std::size_t off = 0U;
  const std::size_t max_passes = bytes.size() + 1U;
  for (std::size_t pass = 0U; pass < max_passes; ++pass) {
    std::size_t want = bytes.size() - off;
    if (chunk != 0U && want > chunk) {
      want = chunk;
    }
    off += ring->push(bytes.data() + off, want);
    Message m;
    while (parser.next(*ring, m) == ParseStatus::kMessage) {
      d.messages.push_back(m);
    }
    if (off == bytes.size()) {
      break;
    }
  }
  d.stats = parser.stats();
  return d;
}

/// A complete RTK fix with every field set (binary encoder round trips).
inline GnssFix full_fix(FixQuality q, double lat_deg, double lon_deg, double height_m) {
  GnssFix f;
  f.quality = q;
  f.position_valid = true;
  f.lat_deg = lat_deg;
  f.lon_deg = lon_deg;
  f.height_m = height_m;
  f.height_msl_m = height_m - 47.0;
  f.height_valid = true;
  f.msl_valid = true;
  f.num_sv = 21U;
  f.time.utc_valid = true;
  f.time.utc_ms_of_day = 45296200U;  // 12:34:56.200
  f.time.date_valid = true;
  f.time.year = 2025U;
  f.time.month = 6U;
  f.time.day = 30U;
  f.time.gps_tow_valid = true;
  f.time.gps_tow_ms = 131714200U;
  f.time.gps_week_valid = true;
  f.time.gps_week = 2373U;
  f.velocity_valid = true;
  f.speed_mps = 1.25F;
  f.course_deg = 90.0F;
  f.accuracy_valid = true;
  f.sigma_north_m = 0.014F;
  f.sigma_east_m = 0.014F;
  f.sigma_up_m = 0.02F;
  return f;
}

inline std::vector<std::uint8_t> to_bytes(const std::string& s) { return {s.begin(), s.end()}; }

inline std::size_t count_kind(const Decoded& d, MessageKind k) {
  std::size_t n = 0U;
  for (const Message& m : d.messages) {
    n += m.kind == k ? 1U : 0U;
  }
  return n;
}

}  // namespace tt::drivers::gnss::test
