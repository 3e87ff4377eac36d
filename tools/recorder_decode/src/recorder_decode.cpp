#include "recorder_decode/recorder_decode.hpp"

#include <cstdio>
#include <cstring>
#include <type_traits>

namespace tt::tools {

namespace {
std::uint32_t rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8U) |
         (static_cast<std::uint32_t>(p[2]) << 16U) | (static_cast<std::uint32_t>(p[3]) << 24U);
}
std::uint16_t rd16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(static_cast<unsigned>(p[0]) | (static_cast<unsigned>(p[1]) << 8U));
}

template <typename T>
void append(std::string& s, T v) {
  char buf[40];
  if constexpr (std::is_floating_point<T>::value) {
    std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(v));
  } else {
    std::snprintf(buf, sizeof(buf), "%llu", static_cast<unsigned long long>(v));
  }
  s += buf;
}
}  // namespace

bool decode_recorder(const std::vector<std::uint8_t>& bytes, DecodedLog& out, std::string& error) {
  if (bytes.size() < fw::kRecorderHeaderSize) {
    error = "file shorter than the header";
    return false;
  }
  if (std::memcmp(bytes.data(), "TTFR", 4U) != 0) {
    error = "bad magic (not a flight-recorder image)";
    return false;
  }
  out.version = rd16(bytes.data() + 4);
  const std::uint16_t fields = rd16(bytes.data() + 6);
  const std::uint32_t rec_size = rd32(bytes.data() + 8);
  const std::uint32_t count = rd32(bytes.data() + 12);
  out.dropped = rd32(bytes.data() + 16);
  if (out.version != fw::kRecordVersion) {
    error = "record version " + std::to_string(out.version) + " not supported (decoder knows " +
            std::to_string(fw::kRecordVersion) + ")";
    return false;
  }
  if (fields != fw::kRecordFieldCount || rec_size != fw::kPackedRecordSize) {
    error = "record layout mismatch (fields/size)";
    return false;
  }
  const std::size_t need = fw::kRecorderHeaderSize + static_cast<std::size_t>(count) * rec_size;
  if (bytes.size() < need) {
    error = "file truncated: " + std::to_string(count) + " records announced";
    return false;
  }
  out.records.resize(count);
  for (std::uint32_t i = 0U; i < count; ++i) {
    static_cast<void>(fw::decode_record(bytes.data() + fw::kRecorderHeaderSize + i * rec_size, out.records[i]));
  }
  return true;
}

std::string recorder_csv_header() {
  std::string s;
#define TT_CSV_HEAD(type, name, unit) \
  s += (s.empty() ? "" : ",");        \
  s += #name "[" unit "]";
  TT_RECORD_FIELDS(TT_CSV_HEAD)
#undef TT_CSV_HEAD
  return s;
}

std::string recorder_csv_row(const fw::Record& r) {
  std::string s;
  bool first = true;
#define TT_CSV_FIELD(type, name, unit) \
  if (!first) {                        \
    s += ',';                          \
  }                                    \
  first = false;                       \
  append<type>(s, r.name);
  TT_RECORD_FIELDS(TT_CSV_FIELD)
#undef TT_CSV_FIELD
  return s;
}

void write_recorder_csv(const DecodedLog& log, std::ostream& os) {
  os << recorder_csv_header() << '\n';
  for (const fw::Record& r : log.records) {
    os << recorder_csv_row(r) << '\n';
  }
}

}  // namespace tt::tools
