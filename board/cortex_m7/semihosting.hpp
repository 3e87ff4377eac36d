// ARM semihosting for the Cortex-M7 image under QEMU: text output (to QEMU's stderr) and exit
// status (SYS_EXIT_EXTENDED passes the code through as QEMU's exit code). Integer formatting
// only: newlib stdio allocates and is not linked.
#pragma once

#include <cstdint>

namespace tt::board::semihost {

void write(const char* text) noexcept;
void write_int(std::int64_t value) noexcept;
void write_uint(std::uint64_t value) noexcept;
void write_hex(std::uint32_t value) noexcept;
void write_line(const char* text) noexcept;
[[noreturn]] void exit(int code) noexcept;

}  // namespace tt::board::semihost
