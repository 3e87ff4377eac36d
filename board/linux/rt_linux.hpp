// Real-time set-up for the Linux PLC: SCHED_FIFO and mlockall when permitted. Without
// CAP_SYS_NICE / CAP_IPC_LOCK (or RLIMIT_RTPRIO / RLIMIT_MEMLOCK) the process continues
// with the default policy and reports why.
#pragma once

#include <cstdint>

namespace tt::board::linux_rt {

struct RtStatus {
  bool fifo = false;     ///< running SCHED_FIFO at `priority`
  int fifo_errno = 0;    ///< errno of sched_setscheduler (EPERM without the capability)
  bool locked = false;   ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  int lock_errno = 0;    ///< errno of mlockall (EPERM / ENOMEM)
  std::uint8_t priority = 0U;
};

/// priority 0 = do not ask for SCHED_FIFO. Also pre-faults `stack_bytes` of stack.
RtStatus enter_realtime(std::uint8_t priority, bool lock_memory, std::uint32_t stack_bytes = 65536U) noexcept;
/// Back to SCHED_OTHER and munlockall (tests, orderly shutdown).
void leave_realtime() noexcept;

}  // namespace tt::board::linux_rt
