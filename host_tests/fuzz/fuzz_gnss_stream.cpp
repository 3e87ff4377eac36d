// libFuzzer harness: the GNSS stream demultiplexer (NMEA / UBX / SBF) and the fix assembler.
// Input: raw bytes (seeded with the shared receiver captures). Properties checked (abort =
// finding): decoding does not depend on how the bytes are split into UART reads (1-byte pieces
// and one block give the same messages and counters), every position handed on is on the globe,
// and the assembler's ENU is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "drivers/gnss/fix_assembler.hpp"
#include "drivers/gnss/stream_parser.hpp"

namespace gnss = tt::drivers::gnss;

namespace {

struct Result {
  std::size_t messages = 0U;
  double lat_sum = 0.0;
  gnss::GnssStats stats{};
};

gnss::GnssRing g_ring;

Result run(const std::uint8_t* data, std::size_t size, std::size_t chunk, gnss::FixAssembler* fixes) {
  Result r;
  g_ring.clear();
  gnss::StreamParser parser;
  std::size_t off = 0U;
  for (std::size_t pass = 0U; pass <= size && off < size; ++pass) {
    const std::size_t want = size - off < chunk ? size - off : chunk;
    off += g_ring.push(data + off, want);
    gnss::Message m;
    while (parser.next(g_ring, m) == gnss::ParseStatus::kMessage) {
      ++r.messages;
      const gnss::GnssFix& f = m.fix;
      if (f.position_valid) {
        if (!(std::fabs(f.lat_deg) <= 90.0) || !(std::fabs(f.lon_deg) <= 180.0)) {
          std::abort();
        }
        r.lat_sum += f.lat_deg;
      }
      if (fixes != nullptr) {
        static_cast<void>(fixes->apply(m, 0U));
        const gnss::GnssSample s = fixes->latest(0U);
        if (s.enu_valid && (!std::isfinite(s.enu.east_m) || !std::isfinite(s.enu.north_m))) {
          std::abort();
        }
      }
    }
  }
  r.stats = parser.stats();
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gnss::GnssConfig cfg;
  gnss::FixAssembler fixes(cfg);
  const Result whole = run(data, size, gnss::kGnssRingCapacity, &fixes);
  const Result bytewise = run(data, size, 1U, nullptr);
  if (whole.messages != bytewise.messages || whole.lat_sum != bytewise.lat_sum ||
      whole.stats.faults() != bytewise.stats.faults() || whole.stats.garbage_bytes != bytewise.stats.garbage_bytes) {
    std::abort();
  }
  return 0;
}
