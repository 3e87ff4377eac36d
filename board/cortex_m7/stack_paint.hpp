// Stack painting on the Cortex-M7 image: the reset handler fills the unused main stack with a
// pattern; stack_high_water() later finds the deepest word that was overwritten. The measured
// figure is compared with the static bound of tools/audit/stack_audit.py.
#pragma once

#include <cstdint>

namespace tt::board {

/// Fill the main stack below the current stack pointer (minus a guard) with the pattern.
/// Called once by Reset_Handler before anything else uses the stack.
void stack_paint() noexcept;
/// Bytes of the main stack used so far (from the top down to the deepest overwritten word).
std::uint32_t stack_high_water() noexcept;
/// Configured main stack size in bytes (from the linker script).
std::uint32_t stack_size() noexcept;

}  // namespace tt::board
