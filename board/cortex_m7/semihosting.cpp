#include "semihosting.hpp"

namespace tt::board::semihost {
namespace {

constexpr std::uint32_t kSysWrite0 = 0x04U;
constexpr std::uint32_t kSysExitExtended = 0x20U;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026U;

std::uint32_t call(std::uint32_t op, const void* arg) noexcept {
  register std::uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write(const char* text) noexcept { static_cast<void>(call(kSysWrite0, text)); }

void write_uint(std::uint64_t value) noexcept {
  char buf[21];
  char* p = &buf[20];
  *p = '\0';
  for (unsigned i = 0U; i < 20U; ++i) {  // at most 20 decimal digits
    --p;
    *p = static_cast<char>('0' + static_cast<char>(value % 10U));
    value /= 10U;
    if (value == 0U) {
      break;
    }
  }
  write(p);
}

void write_int(std::int64_t value) noexcept {
  if (value < 0) {
    write("-");
    write_uint(~static_cast<std::uint64_t>(value) + 1U);
  } else {
    write_uint(static_cast<std::uint64_t>(value));
  }
}

void write_hex(std::uint32_t value) noexcept {
  char buf[11] = {'0', 'x'};
  for (unsigned i = 0U; i < 8U; ++i) {
    const std::uint32_t nib = (value >> (28U - 4U * i)) & 0xFU;
    buf[2U + i] = static_cast<char>(nib < 10U ? ('0' + static_cast<char>(nib)) : ('a' + static_cast<char>(nib - 10U)));
  }
  buf[10] = '\0';
  write(buf);
}

void write_line(const char* text) noexcept {
  write(text);
  write("\n");
}

void exit(int code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  static_cast<void>(call(kSysExitExtended, block));
  for (;;) {
  }
}

}  // namespace tt::board::semihost
