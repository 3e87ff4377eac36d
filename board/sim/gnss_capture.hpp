// Host-only reader of GNSS capture files (gpsd regression logs, raw SBF), header-only so the
// command-line decoder and the tests of every target (aarch64 under qemu included) share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace tt::board::sim {

/// Strip gpsd comment lines: a '#' at the start of the data or right after '\n' begins a
/// comment only if every byte up to the next '\n' is text (no control character other than
/// tab and CR; UTF-8 bytes >= 0x80 are text). A 0x0A 0x23 pair inside a
/// UBX payload (ublox-zed-f9p-rtk.log has three) is therefore kept.
inline std::vector<std::uint8_t> strip_gpsd_comments(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> out;
  out.reserve(raw.size());
  std::size_t i = 0U;
  while (i < raw.size()) {
    const bool line_start = i == 0U || raw[i - 1U] == '\n';
    if (line_start && raw[i] == '#') {
      std::size_t j = i;
      bool text = true;
      while (j < raw.size() && raw[j] != '\n') {
        const std::uint8_t c = raw[j];
        if ((c < 0x20U || c == 0x7FU) && c != '\r' && c != '\t') {
          text = false;
          break;
        }
        ++j;
      }
      if (text) {
        i = j < raw.size() ? j + 1U : j;  // drop the comment line and its '\n'
        continue;
      }
    }
    out.push_back(raw[i]);
    ++i;
  }
  return out;
}

/// Read a whole file. Returns false with `error` set when it cannot be read.
inline bool load_capture(const std::string& path, bool strip_comments, std::vector<std::uint8_t>& out,
                         std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open '" + path + "'";
    return false;
  }
  const std::vector<std::uint8_t> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = "read error on '" + path + "'";
    return false;
  }
  out = strip_comments ? strip_gpsd_comments(raw) : raw;
  return true;
}

}  // namespace tt::board::sim
