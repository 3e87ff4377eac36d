#include "stack_paint.hpp"

#include <cstdint>

extern "C" {
extern std::uint32_t __stack_limit;
extern std::uint32_t __stack_top;
}

namespace tt::board {
namespace {
constexpr std::uint32_t kPattern = 0xC5AC5AC5U;
constexpr std::uint32_t kGuardWords = 16U;  // leave the caller's live frame alone
constexpr std::uint32_t kMaxStackWords = 4U * 1024U * 1024U / 4U;  // RAM size bound for the loops
}  // namespace

void stack_paint() noexcept {
  std::uint32_t* sp = nullptr;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  std::uint32_t* const end = sp - kGuardWords;
  std::uint32_t* p = &__stack_limit;
  for (std::uint32_t i = 0U; (i < kMaxStackWords) && (p < end); ++i, ++p) {
    *p = kPattern;
  }
}

std::uint32_t stack_high_water() noexcept {
  const std::uint32_t* p = &__stack_limit;
  for (std::uint32_t i = 0U; (i < kMaxStackWords) && (p < &__stack_top); ++i, ++p) {
    if (*p != kPattern) {
      break;
    }
  }
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) - reinterpret_cast<std::uintptr_t>(p));  // MISRA-DEV DEV-8.2.7-01
}

std::uint32_t stack_size() noexcept {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) - reinterpret_cast<std::uintptr_t>(&__stack_limit));  // MISRA-DEV DEV-8.2.7-01
}

}  // namespace tt::board
