#include "base/perf_counter.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {
std::uint32_t g_fake_now = 0U;
std::uint32_t fake_now() { return g_fake_now; }
const tt::perf::CycleClock kFake{&fake_now, 1000000U};  // 1 tick = 1 us
}  // namespace

TEST(PerfCounter, ElapsedKeepsCountMinMeanMaxLast) {
  tt::perf::ElapsedCounter c("section");
  for (std::uint32_t d : {10U, 30U, 20U}) {
    c.begin(kFake);
    g_fake_now += d;
    EXPECT_EQ(c.end(kFake), d);
  }
  EXPECT_EQ(c.stats().count, 3U);
  EXPECT_EQ(c.stats().min, 10U);
  EXPECT_EQ(c.stats().max, 30U);
  EXPECT_EQ(c.stats().mean(), 20U);
  EXPECT_EQ(c.stats().last, 20U);
  EXPECT_STREQ(c.name(), "section");
}

TEST(PerfCounter, EndWithoutBeginRecordsNothing) {
  tt::perf::ElapsedCounter c;
  EXPECT_EQ(c.end(kFake), 0U);
  EXPECT_EQ(c.stats().count, 0U);
  EXPECT_EQ(c.stats().min_or_zero(), 0U);
}

TEST(PerfCounter, ElapsedIsExactAcrossCounterWrap) {
  tt::perf::ElapsedCounter c;
  g_fake_now = 0xFFFFFFF0U;
  c.begin(kFake);
  g_fake_now = 0x00000010U;
  EXPECT_EQ(c.end(kFake), 0x20U);
}

TEST(PerfCounter, IntervalMeasuresJitterBetweenEvents) {
  tt::perf::IntervalCounter iv("task");
  EXPECT_EQ(iv.event_at(1000U), 0U);  // first event only arms
  EXPECT_EQ(iv.event_at(2000U), 1000U);
  EXPECT_EQ(iv.event_at(3100U), 1100U);
  EXPECT_EQ(iv.event_at(3900U), 800U);
  EXPECT_EQ(iv.stats().count, 3U);
  EXPECT_EQ(iv.stats().min, 800U);
  EXPECT_EQ(iv.stats().max, 1100U);
  iv.reset();
  EXPECT_EQ(iv.event_at(10U), 0U);
  EXPECT_EQ(iv.stats().count, 0U);
}

TEST(PerfCounter, ScopedElapsedRecordsOnScopeExit) {
  tt::perf::ElapsedCounter c;
  {
    tt::perf::ScopedElapsed probe(c, kFake);
    g_fake_now += 42U;
  }
  EXPECT_EQ(c.stats().last, 42U);
  EXPECT_DOUBLE_EQ(kFake.to_us(c.stats().last), 42.0);
}

TEST(PerfCounter, MissingClockReadsZeroAndConvertsToZero) {
  const tt::perf::CycleClock none{};
  EXPECT_FALSE(none.valid());
  EXPECT_EQ(none.read(), 0U);
  EXPECT_EQ(none.to_us(100U), 0.0);
}

TEST(PerfCounter, StatsCountSaturatesInsteadOfWrapping) {
  tt::perf::Stats s;
  s.count = 0xFFFFFFFEU;
  s.sum = 0U;
  s.add(5U);
  s.add(7U);
  EXPECT_EQ(s.count, 0xFFFFFFFFU);
  EXPECT_EQ(s.max, 7U);
  EXPECT_EQ(s.last, 7U);
}
