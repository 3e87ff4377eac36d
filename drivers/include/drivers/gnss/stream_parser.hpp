// Streaming demultiplexer for mixed NMEA 0183 / UBX / SBF byte streams. It works in place on
// the ring buffer: a frame is only consumed once it is complete and its checksum verified; a
// failed candidate drops just its first byte, so the search resumes inside it and a real frame
// hidden behind garbage or a corrupt header is still found (resynchronisation). Allocation-free,
// no recursion, every loop bounded by the ring capacity.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/gnss/decode.hpp"
#include "drivers/gnss/ring_buffer.hpp"
#include "drivers/gnss/types.hpp"

namespace tt::drivers::gnss {

/// Ring capacity. The longest binary frame accepted equals the capacity, so a frame that is not
/// yet complete always fits; a corrupt length field can delay resynchronisation by at most this
/// many bytes (0.36 s at 115200 baud).
inline constexpr std::size_t kGnssRingCapacity = 4096U;
inline constexpr std::size_t kMaxBinaryFrame = kGnssRingCapacity;
/// Longest PVT block accepted (revision 2 is 96 bytes; later revisions append fields).
inline constexpr std::size_t kSbfMaxPvtBlock = 256U;
using GnssRing = ByteRing<kGnssRingCapacity>;

enum class [[nodiscard]] ParseStatus : std::uint8_t {
  kMessage = 0,  ///< `out` holds a decoded message
  kNeedMore,     ///< ring empty or the frame at its head is incomplete
};

class StreamParser {
 public:
  /// Consume bytes from `ring` until one supported message is decoded or more input is needed.
  ParseStatus next(GnssRing& ring, Message& out) noexcept;

  [[nodiscard]] const GnssStats& stats() const noexcept { return stats_; }
  void reset_stats() noexcept { stats_ = GnssStats{}; }

 private:
  enum class Step : std::uint8_t { kMessage, kNeedMore, kContinue };
  Step try_nmea(GnssRing& ring, Message& out) noexcept;
  Step try_ubx(GnssRing& ring, Message& out) noexcept;
  Step try_sbf(GnssRing& ring, Message& out) noexcept;
  Step finish(GnssRing& ring, std::size_t frame_len, DecodeStatus st, ProtocolStats& ps) noexcept;
  void garbage(GnssRing& ring, std::size_t n) noexcept;

  GnssStats stats_{};
  std::uint8_t scratch_[kSbfMaxPvtBlock] = {};  // NOLINT(cppcoreguidelines-avoid-c-arrays) decoded frame copy
  char text_[kNmeaMaxSentence] = {};             // NOLINT(cppcoreguidelines-avoid-c-arrays) sentence copy
};

}  // namespace tt::drivers::gnss
