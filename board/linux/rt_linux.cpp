#include "rt_linux.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>

namespace tt::board::linux_rt {
namespace {

constexpr std::uint32_t kMaxPrefault = 256U * 1024U;

/// Touch one byte per page of a stack array so those pages are resident before the loop runs.
unsigned prefault_stack(std::uint32_t bytes) noexcept {
  volatile unsigned char pages[kMaxPrefault];
  const std::uint32_t n = bytes > kMaxPrefault ? kMaxPrefault : bytes;
  unsigned touched = 0U;
  for (std::uint32_t i = 0U; i < n; i += 4096U) {
    pages[i] = 1U;
    touched += pages[i];
  }
  return touched;
}

}  // namespace

RtStatus enter_realtime(std::uint8_t priority, bool lock_memory, std::uint32_t stack_bytes) noexcept {
  RtStatus s{};
  s.priority = priority;
  if (lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      s.locked = true;
      static_cast<void>(prefault_stack(stack_bytes));
    } else {
      s.lock_errno = errno;
    }
  }
  if (priority > 0U) {
    sched_param sp{};
    const int maxp = sched_get_priority_max(SCHED_FIFO);
    sp.sched_priority = priority > maxp ? maxp : static_cast<int>(priority);
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      s.fifo = true;
    } else {
      s.fifo_errno = errno;
    }
  }
  return s;
}

void leave_realtime() noexcept {
  sched_param sp{};
  sp.sched_priority = 0;
  static_cast<void>(sched_setscheduler(0, SCHED_OTHER, &sp));
  static_cast<void>(munlockall());
}

}  // namespace tt::board::linux_rt
