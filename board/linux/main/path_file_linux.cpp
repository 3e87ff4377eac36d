// Path file parser (path_file.hpp). Start-up only; no heap.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "path_file.hpp"

namespace tt::board::path_file {
namespace {

constexpr std::size_t kMaxFile = 16384U;
constexpr std::size_t kMaxLine = 256U;
constexpr std::size_t kMaxWords = 5U;
constexpr double kDegToRad = 0.017453292519943295;

/// Splits `line` (NUL-terminated, modified) into words; returns their count (<= kMaxWords + 1).
std::size_t split(char* line, char* (&words)[kMaxWords + 1U]) noexcept {
  std::size_t n = 0U;
  char* p = line;
  for (std::size_t guard = 0U; guard < kMaxLine && *p != '\0'; ++guard) {
    while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r') {
      *p = '\0';
      ++p;
    }
    if (*p == '\0' || *p == '#') {
      *p = '\0';
      break;
    }
    if (n <= kMaxWords) {
      words[n] = p;
    }
    ++n;
    while (*p != '\0' && *p != ' ' && *p != '\t' && *p != ',' && *p != '\r' && *p != '#') {
      ++p;
    }
  }
  return n;
}

bool number(const char* w, double& v) noexcept {
  char* end = nullptr;
  v = std::strtod(w, &end);
  return end != w && *end == '\0' && std::isfinite(v);
}

}  // namespace

const char* to_string(PathFileStatus s) noexcept {
  switch (s) {
    case PathFileStatus::kOk: return "ok";
    case PathFileStatus::kIoError: return "cannot read the file";
    case PathFileStatus::kTooLarge: return "file too large";
    case PathFileStatus::kSyntax: return "syntax error";
    case PathFileStatus::kEmpty: return "no segment";
    case PathFileStatus::kTooManySegments: return "too many segments";
  }
  return "?";
}

PathFileResult parse_path(const char* text, std::size_t n, fw::PathSpec& out) noexcept {
  PathFileResult r{};
  out = fw::PathSpec{};
  bool figure8 = false;
  std::size_t pos = 0U;
  std::size_t lineno = 0U;
  for (std::size_t guard = 0U; guard < kMaxFile && pos < n; ++guard) {
    char line[kMaxLine]{};
    std::size_t len = 0U;
    while (pos < n && text[pos] != '\n') {
      if (len + 1U < kMaxLine) {
        line[len] = text[pos];
        ++len;
      }
      ++pos;
    }
    ++pos;  // the newline
    ++lineno;
    char* w[kMaxWords + 1U]{};
    const std::size_t k = split(&line[0], w);
    if (k == 0U) {
      continue;
    }
    double a = 0.0;
    double b = 0.0;
    double c = 0.0;
    bool ok = false;
    if (std::strcmp(w[0], "closed") == 0 && k == 1U) {
      out.closed = true;
      ok = true;
    } else if (std::strcmp(w[0], "figure8") == 0 && k == 3U && number(w[1], a) && number(w[2], b) && b > 0.0 && a > b &&
        out.count == 0U && !figure8) {
      out = fw::make_figure8(static_cast<fw::Real>(a), static_cast<fw::Real>(b));
      figure8 = true;
      ok = true;
    } else if (figure8) {
      ok = false;  // figure8 stands alone
    } else if (std::strcmp(w[0], "start") == 0 && k == 4U && number(w[1], a) && number(w[2], b) && number(w[3], c)) {
      out.x0_m = static_cast<fw::Real>(a);
      out.y0_m = static_cast<fw::Real>(b);
      out.heading0_rad = static_cast<fw::Real>(c * kDegToRad);
      ok = out.count == 0U;
    } else if ((std::strcmp(w[0], "line") == 0 && k == 2U && number(w[1], a) && a > 0.0) ||
               (std::strcmp(w[0], "arc") == 0 && k == 3U && number(w[1], a) && number(w[2], b) && a > 0.0 &&
                std::fabs(b) > 0.1)) {
      if (out.count >= fw::kMaxSegments) {
        r.status = PathFileStatus::kTooManySegments;
        r.line = lineno;
        return r;
      }
      const bool arc = w[0][0] == 'a';
      out.seg[out.count] = fw::SegmentSpec{static_cast<fw::Real>(a), arc ? static_cast<fw::Real>(1.0 / b) : 0.0F};
      ++out.count;
      ok = true;
    }
    if (!ok) {
      r.status = PathFileStatus::kSyntax;
      r.line = lineno;
      return r;
    }
  }
  r.status = out.count == 0U ? PathFileStatus::kEmpty : PathFileStatus::kOk;
  return r;
}

PathFileResult load_path_file(const char* path, fw::PathSpec& out) noexcept {
  static char buf[kMaxFile + 1U];
  PathFileResult r{};
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    r.io_errno = errno;
    return r;
  }
  std::size_t n = 0U;
  for (std::size_t guard = 0U; guard <= kMaxFile; ++guard) {
    const ssize_t got = ::read(fd, &buf[n], kMaxFile + 1U - n);
    if (got < 0 && errno == EINTR) {
      continue;
    }
    if (got < 0) {
      r.io_errno = errno;
      static_cast<void>(::close(fd));
      return r;
    }
    if (got == 0) {
      break;
    }
    n += static_cast<std::size_t>(got);
    if (n > kMaxFile) {
      static_cast<void>(::close(fd));
      r.status = PathFileStatus::kTooLarge;
      return r;
    }
  }
  static_cast<void>(::close(fd));
  return parse_path(&buf[0], n, out);
}

}  // namespace tt::board::path_file
