// Start-up code for the Cortex-M7 image: vector table, reset handler, fault handlers.
// Reset: enable the FPU (CPACR CP10/CP11 full access) before any floating-point instruction,
// copy .data from flash, zero .bss, run static constructors, call tt_image_main(), exit through
// semihosting with its return value. Every fault exits with a distinct code (QEMU would
// otherwise stop in "Lockup").
#include <cstdint>

#include "semihosting.hpp"
#include "stack_paint.hpp"

extern "C" {
extern std::uint32_t __data_start;
extern std::uint32_t __data_end;
extern const std::uint32_t __data_load;
extern std::uint32_t __bss_start;
extern std::uint32_t __bss_end;
extern std::uint32_t __stack_top;
extern std::uint32_t __stack_limit;
using InitFn = void (*)();
extern const InitFn __init_array_start[];
extern const InitFn __init_array_end[];

/// Entry point of the image (each Cortex-M7 image defines it; C++ forbids calling main()).
int tt_image_main();
[[noreturn]] void Reset_Handler();
void SysTick_Handler();
}

namespace {

constexpr int kExitHardFault = 101;
constexpr int kExitMemManage = 102;
constexpr int kExitBusFault = 103;
constexpr int kExitUsageFault = 104;
constexpr int kExitNmi = 105;
constexpr int kExitUnexpectedIrq = 106;

volatile std::uint32_t& reg(std::uintptr_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }  // MISRA-DEV DEV-8.2.7-01

[[noreturn]] void fault(const char* what, int code) {
  tt::board::semihost::write("FAULT: ");
  tt::board::semihost::write(what);
  tt::board::semihost::write(" CFSR=");
  tt::board::semihost::write_hex(reg(0xE000ED28U));
  tt::board::semihost::write("\n");
  tt::board::semihost::exit(code);
}

void nmi_handler() { fault("NMI", kExitNmi); }
void hardfault_handler() { fault("HardFault", kExitHardFault); }
void memmanage_handler() { fault("MemManage", kExitMemManage); }
void busfault_handler() { fault("BusFault", kExitBusFault); }
void usagefault_handler() { fault("UsageFault", kExitUsageFault); }
void default_handler() { fault("unexpected interrupt", kExitUnexpectedIrq); }

}  // namespace

extern "C" [[noreturn]] void Reset_Handler() {
  // FPU: CPACR.CP10 = CP11 = full access.
  reg(0xE000ED88U) = reg(0xE000ED88U) | (0xFU << 20U);
  __asm__ volatile("dsb\n isb" ::: "memory");
  tt::board::stack_paint();

  const std::uint32_t* src = &__data_load;
  for (std::uint32_t* dst = &__data_start; dst < &__data_end; ++dst, ++src) {  // bounded by the linker symbols
    *dst = *src;
  }
  for (std::uint32_t* dst = &__bss_start; dst < &__bss_end; ++dst) {
    *dst = 0U;
  }
  const auto n_init = static_cast<std::uintptr_t>(__init_array_end - __init_array_start);
  for (std::uintptr_t i = 0U; i < n_init; ++i) {
    __init_array_start[i]();
  }
  const int rc = tt_image_main();
  tt::board::semihost::exit(rc);
}

namespace {
using Vector = void (*)();
constexpr unsigned kNumVectors = 16U + 48U;  // 16 system exceptions + the AN500's external IRQs
}  // namespace

// MISRA-DEV DEV-8.2.7-01: the initial stack pointer is stored in the vector table as a function pointer.
extern "C" __attribute__((section(".vectors"), used)) const Vector g_vector_table[kNumVectors] = {
    reinterpret_cast<Vector>(&__stack_top),
    Reset_Handler,
    nmi_handler,
    hardfault_handler,
    memmanage_handler,
    busfault_handler,
    usagefault_handler,
    default_handler, default_handler, default_handler, default_handler,  // reserved
    default_handler,                                                     // SVCall
    default_handler,                                                     // DebugMon
    default_handler,                                                     // reserved
    default_handler,                                                     // PendSV
    SysTick_Handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
};
