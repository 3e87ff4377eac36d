#include <sched.h>
#include <time.h>

#include <gtest/gtest.h>

#include <cerrno>

#include "rt_linux.hpp"
#include "tick_linux.hpp"

namespace lt = tt::board::linux_time;

TEST(LinuxTick, CatchUpSkipsMissedDeadlines) {
  lt::Catchup c = lt::catch_up(1000U, 900U, 100U);
  EXPECT_EQ(c.next_deadline, 1000U);
  EXPECT_EQ(c.missed, 0U);
  c = lt::catch_up(1000U, 1000U, 100U);
  EXPECT_EQ(c.missed, 0U);
  c = lt::catch_up(1000U, 1001U, 100U);
  EXPECT_EQ(c.next_deadline, 1100U);
  EXPECT_EQ(c.missed, 1U);
  c = lt::catch_up(1000U, 1350U, 100U);
  EXPECT_EQ(c.next_deadline, 1400U);
  EXPECT_EQ(c.missed, 4U);
}

TEST(LinuxTick, AbsoluteDeadlinesDoNotDrift) {
  lt::PeriodicTick tick;
  tick.start(2000U);
  tt::drivers::hal::TickInfo prev = tick.wait_next();
  ASSERT_TRUE(prev.ok);
  for (int i = 0; i < 10; ++i) {
    const tt::drivers::hal::TickInfo t = tick.wait_next();
    ASSERT_TRUE(t.ok);
    EXPECT_GE(t.woke_us, t.deadline_us);  // never released early
    // Deadlines sit on the period grid, whatever the wake-up latency was.
    EXPECT_EQ(t.deadline_us - prev.deadline_us, 2000ULL * (1U + t.missed));
    prev = t;
  }
}

TEST(LinuxTick, OverrunIsCountedNotReplayed) {
  lt::PeriodicTick tick;
  tick.start(1000U);
  const auto first = tick.wait_next();
  timespec busy{0, 5500000};  // the "loop" takes 5.5 periods
  static_cast<void>(nanosleep(&busy, nullptr));
  const auto t = tick.wait_next();
  EXPECT_GE(t.missed, 5U);
  EXPECT_EQ(t.deadline_us - first.deadline_us, 1000ULL * (1U + t.missed));
  EXPECT_GE(tick.total_missed(), 5U);
}

TEST(LinuxRt, RealTimeWhenPermittedGracefulWhenNot) {
  const tt::board::linux_rt::RtStatus s = tt::board::linux_rt::enter_realtime(1U, true, 16384U);
  EXPECT_EQ(s.fifo, sched_getscheduler(0) == SCHED_FIFO);
  if (!s.fifo) {
    EXPECT_TRUE(s.fifo_errno == EPERM || s.fifo_errno == EINVAL || s.fifo_errno == ENOSYS) << s.fifo_errno;
  }
  if (!s.locked) {
    EXPECT_NE(s.lock_errno, 0);
  }
  tt::board::linux_rt::leave_realtime();
  EXPECT_NE(sched_getscheduler(0), SCHED_FIFO);
  const auto none = tt::board::linux_rt::enter_realtime(0U, false);
  EXPECT_FALSE(none.fifo);
  EXPECT_FALSE(none.locked);
  EXPECT_EQ(none.fifo_errno, 0);
}
