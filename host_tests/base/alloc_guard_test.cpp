// The allocation guard itself must fire, or every "no heap" test built on it proves nothing.
#include "alloc_guard.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <vector>

#include "solver/status.hpp"

namespace {
// Keep the optimiser from removing the allocations under test.
void* volatile g_sink = nullptr;
}  // namespace

TEST(AllocGuard, CountsOperatorNew) {
  tt::test::AllocGuard guard;
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  EXPECT_EQ(guard.allocations(), 1U);
  EXPECT_GE(guard.bytes(), sizeof(int));
}

TEST(AllocGuard, CountsStdVector) {
  tt::test::AllocGuard guard;
  std::vector<double> v(100, 1.0);
  g_sink = v.data();
  EXPECT_GE(guard.allocations(), 1U);
}

TEST(AllocGuard, CountsMalloc) {
  tt::test::AllocGuard guard;
  void* p = std::malloc(64);
  g_sink = p;
  std::free(p);
  EXPECT_EQ(guard.allocations(), 1U);
}

TEST(AllocGuard, NotCountedWhenDisarmed) {
  std::size_t before = 0;
  {
    tt::test::AllocGuard guard;
    before = guard.allocations();
  }
  EXPECT_FALSE(tt::test::alloc_guard_armed());
  auto p = std::make_unique<int>(1);
  g_sink = p.get();
  tt::test::AllocGuard guard2;
  EXPECT_EQ(guard2.allocations(), 0U);
  EXPECT_EQ(before, 0U);
}

TEST(AllocGuard, FixedSizeEigenDoesNotAllocate) {
  tt::test::AllocGuard guard;
  Eigen::Matrix<float, 6, 6> a = Eigen::Matrix<float, 6, 6>::Identity();
  Eigen::Matrix<float, 6, 6> b = a * a + a.transpose();
  g_sink = b.data();
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_STREQ(tt::solver::to_string(tt::solver::Status::kOk), "ok");
}

#ifndef NDEBUG
// Control-path targets define EIGEN_NO_MALLOC (it propagates to this test): a dynamic-size
// Eigen allocation is a runtime assertion failure in every debug build, armed or not.
TEST(AllocGuardDeathTest, DynamicEigenAllocationAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        Eigen::MatrixXd m(10, 10);
        g_sink = m.data();
      },
      "heap allocation is forbidden");
}
#endif
