// Host-side decoder of the firmware flight recorder (firmware/recorder.hpp): checks the
// header (magic, version, field count, record size) and turns the records into CSV with a
// header row of "name[unit]" columns, one row per record, oldest first.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/recorder.hpp"

namespace tt::tools {

struct DecodedLog {
  std::uint16_t version = 0U;
  std::uint32_t dropped = 0U;     ///< records overwritten in the ring before export
  std::vector<fw::Record> records;
};

/// Parse an export_to() image. Returns false and sets `error` on a malformed image.
bool decode_recorder(const std::vector<std::uint8_t>& bytes, DecodedLog& out, std::string& error);

/// CSV header row (no newline).
std::string recorder_csv_header();
/// One CSV row (no newline). Floats with 9 significant digits (exact float32 round trip).
std::string recorder_csv_row(const fw::Record& r);
/// Whole log as CSV.
void write_recorder_csv(const DecodedLog& log, std::ostream& os);

}  // namespace tt::tools
