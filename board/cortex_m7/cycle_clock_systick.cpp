// 32-bit cycle counter from SysTick (24-bit down counter at the 25 MHz processor clock of the
// mps2 boards) extended by an overflow count kept in SysTick_Handler. Under QEMU with
// -icount shift=0 one tick is exactly 40 executed instructions, a deterministic clock.
#include "board/cycle_clock.hpp"

namespace {
constexpr std::uintptr_t kSysTickCtrl = 0xE000E010U;
constexpr std::uintptr_t kSysTickLoad = 0xE000E014U;
constexpr std::uintptr_t kSysTickVal = 0xE000E018U;
constexpr std::uintptr_t kIcsr = 0xE000ED04U;
constexpr std::uint32_t kPendStSet = 1U << 26U;
constexpr std::uint32_t kReload = 0x00FFFFFFU;
constexpr std::uint32_t kCoreHz = 25000000U;

volatile std::uint32_t g_wraps = 0U;

volatile std::uint32_t& reg(std::uintptr_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }  // MISRA-DEV DEV-8.2.7-01

std::uint32_t systick_now() {
  // With interrupts masked: if the counter has reloaded but the wrap interrupt has not run yet
  // (SysTick pending), count that wrap here and re-read the post-reload value.
  std::uint32_t primask = 0U;
  __asm__ volatile("mrs %0, primask\n cpsid i" : "=r"(primask) : : "memory");
  std::uint32_t wraps = g_wraps;
  std::uint32_t val = reg(kSysTickVal) & kReload;
  if ((reg(kIcsr) & kPendStSet) != 0U) {
    val = reg(kSysTickVal) & kReload;
    ++wraps;
  }
  __asm__ volatile("msr primask, %0" : : "r"(primask) : "memory");
  return (wraps << 24U) | (kReload - val);
}
}  // namespace

extern "C" void SysTick_Handler() { g_wraps = g_wraps + 1U; }

namespace tt::board {

void cycle_clock_init() {
  reg(kSysTickCtrl) = 0U;
  reg(kSysTickLoad) = kReload;
  reg(kSysTickVal) = 0U;
  reg(kSysTickCtrl) = 0x7U;  // processor clock, interrupt on wrap, enable
  // The first decrement loads RELOAD (without an interrupt); wait for it so the counter never
  // appears to run backwards. Bounded: it happens on the next counter clock.
  for (unsigned i = 0U; i < 1000U; ++i) {
    if ((reg(kSysTickVal) & kReload) != 0U) {
      break;
    }
  }
}

perf::CycleClock cycle_clock() { return perf::CycleClock{&systick_now, kCoreHz}; }

}  // namespace tt::board
