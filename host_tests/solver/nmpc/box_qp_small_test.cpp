// BoxQp on small hand-made problems (H = identity: the solution is the clamped -g): infinite
// Hessian data and step overflow reported as kNaN, a variable that does not move never blocks,
// the iteration cap clamped to [1, 4 n], a prepared factor reused.
// Its own executable: a second BoxQp size in box_qp_test.cpp would make gcov drop the branch
// data of that file's instantiation (gcov prints no branches for lines with several instances).
#include <gtest/gtest.h>

#include <limits>

#include "solver/box_qp.hpp"

namespace tt::solver {
namespace {

using Qp3 = BoxQp<double, 3>;

struct Small {
  Qp3::Mat H = Qp3::Mat::Identity();
  Qp3::Vec g = Qp3::Vec(2.0, 0.0, -0.1);
  Qp3::Vec lb = Qp3::Vec::Constant(-1.0);
  Qp3::Vec ub = Qp3::Vec::Constant(1.0);
  Qp3::Vec z = Qp3::Vec::Zero();
  Qp3::WorkingSet ws{};
  Qp3 qp;
  Qp3::Result run(int max_iter) { return qp.solve(H, g, lb, ub, z, ws, max_iter, 1e-12); }
};

TEST(BoxQp, InfiniteHessianEntryIsReportedAsNaN) {
  Small s;
  s.H(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.qp.factorise(s.H, s.ws), Status::kNaN);
  EXPECT_EQ(s.run(10).status, Status::kNaN);
}

TEST(BoxQp, StepOverflowOfANearlySingularHessianIsReportedAsNaN) {
  Small s;
  s.H = 1.0e-300 * Qp3::Mat::Identity();  // positive definite and finite, but the step is 1e300 g
  s.g = Qp3::Vec::Constant(1.0e10);
  EXPECT_EQ(s.run(10).status, Status::kNaN);
}

TEST(BoxQp, VariableWithZeroStepNeverBlocksTheStep) {
  Small s;  // step from 0: (-2, 0, 0.1): the middle variable does not move
  const Qp3::Result r = s.run(10);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_DOUBLE_EQ(s.z(0), -1.0);
  EXPECT_DOUBLE_EQ(s.z(1), 0.0);
  EXPECT_DOUBLE_EQ(s.z(2), 0.1);
  EXPECT_EQ(r.active, 1);
}

TEST(BoxQp, IterationCapIsRaisedToOneAndLimitedToFourTimesTheSize) {
  Small s;
  s.g = Qp3::Vec(3.0, -3.0, 3.0);  // every variable ends on a bound: several solves needed
  const Qp3::Result one = s.run(0);
  EXPECT_EQ(one.iterations, 1);
  EXPECT_EQ(one.status, Status::kMaxIter);
  Small t;
  t.g = s.g;
  const Qp3::Result many = t.run(1000);
  EXPECT_EQ(many.status, Status::kOk);
  EXPECT_LE(many.iterations, 4 * 3);
  EXPECT_EQ(t.z, Qp3::Vec(-1.0, 1.0, -1.0));
}

TEST(BoxQp, PrefactorisedWorkingSetIsReused) {
  Small s;
  ASSERT_EQ(s.qp.factorise(s.H, s.ws), Status::kOk);
  s.g = Qp3::Vec(0.5, -0.25, 0.0);  // interior solution: one solve with the prepared factor
  const Qp3::Result r = s.run(10);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.active, 0);
  EXPECT_DOUBLE_EQ(s.z(0), -0.5);
  EXPECT_DOUBLE_EQ(s.z(1), 0.25);
}

TEST(BoxQp, FactorOfAnotherWorkingSetIsNotReused) {
  Small s;
  ASSERT_EQ(s.qp.factorise(s.H, s.ws), Status::kOk);  // all free
  s.ws[0] = Qp3::Bound::kLower;  // warm start with variable 0 at its lower bound
  s.z(0) = s.lb(0);
  const Qp3::Result r = s.run(10);  // g = (2, 0, -0.1): variable 0 stays at -1
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_EQ(s.z, Qp3::Vec(-1.0, 0.0, 0.1));
  EXPECT_EQ(s.ws[0], Qp3::Bound::kLower);
}

}  // namespace
}  // namespace tt::solver
