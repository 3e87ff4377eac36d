// Path file of the Linux PLC (`path.file` in steering.conf): the field path as a start pose
// and a list of straight / arc segments (firmware/guidance/path.hpp), one item per line.
//
//   # comment                      blank lines and '#' comments are ignored
//   figure8 <c_m> <r_m>            the paper's course (make_figure8), alone in the file
//   start <x0_m> <y0_m> <heading0_deg>
//   line <length_m>
//   arc <length_m> <radius_m>      radius > 0 turns left, < 0 right
//   closed                         the path is a loop (laps)
#pragma once

#include <cstddef>

#include "firmware/guidance/path.hpp"

namespace tt::board::path_file {

enum class PathFileStatus : unsigned char { kOk = 0, kIoError, kTooLarge, kSyntax, kEmpty, kTooManySegments };
const char* to_string(PathFileStatus s) noexcept;

struct PathFileResult {
  PathFileStatus status = PathFileStatus::kIoError;
  int io_errno = 0;
  std::size_t line = 0U;  ///< 1-based line of a syntax error
};

/// Parses the text (not necessarily NUL-terminated, `n` bytes).
[[nodiscard]] PathFileResult parse_path(const char* text, std::size_t n, fw::PathSpec& out) noexcept;
/// Reads and parses a file (into a static buffer; no heap).
[[nodiscard]] PathFileResult load_path_file(const char* path, fw::PathSpec& out) noexcept;

}  // namespace tt::board::path_file
