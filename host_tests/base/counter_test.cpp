#include "base/counter.hpp"

#include <gtest/gtest.h>

TEST(CountSat, IncrementsAndStopsAtTheMaximum) {
  std::uint32_t c = 0U;
  tt::base::count_sat(c);
  EXPECT_EQ(c, 1U);
  c = 0xFFFFFFFEU;
  tt::base::count_sat(c);
  EXPECT_EQ(c, 0xFFFFFFFFU);
  tt::base::count_sat(c);
  EXPECT_EQ(c, 0xFFFFFFFFU);  // saturates, never wraps to 0
}
