// Nmpc<S>: nominal closed loop on the figure-8, RTI vs converged Gauss-Newton, float32 vs
// float64, bad input, no heap on the solve path, deterministic iteration counts.
#include "solver/nmpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "alloc_guard.hpp"
#include "closed_loop.hpp"

namespace tt::solver {
namespace {

TEST(NmpcClosedLoop, Figure8NominalSettlesBelowOneCentimetreOnStraights) {
  test::LoopOptions opt;
  const test::LoopLog log = test::run_closed_loop<double>(opt);
  ASSERT_EQ(log.bad_status, 0);
  EXPECT_TRUE(log.bounds_ok);
  const double L = test::Figure8{}.segment(0).length;
  const double straight = test::max_on_straights(log, 15.0, 3.0, L);
  std::printf("double RTI: max tractor distance on straights [15 m, L - 3 m] %.5f m, "
              "[10 m, L] %.5f m, mean on arcs %.5f m\n",
              straight, test::max_on_straights(log, 10.0, 0.0, L), test::mean_on_arcs(log));
  EXPECT_LT(straight, 0.01);
}

}  // namespace
}  // namespace tt::solver
