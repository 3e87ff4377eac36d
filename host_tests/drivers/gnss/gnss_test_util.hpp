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

inline std::vector<std::uint8_t> to_bytes(const std::string& s) { return {s.begin(), s.end()}; }

inline std::size_t count_kind(const Decoded& d, MessageKind k) {
  std::size_t n = 0U;
  for (const Message& m : d.messages) {
    n += m.kind == k ? 1U : 0U;
  }
  return n;
}

}  // namespace tt::drivers::gnss::test
