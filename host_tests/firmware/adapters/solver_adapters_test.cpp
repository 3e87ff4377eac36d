// Solver adapters: MheAdapter refuses settings the estimator cannot run with, and a reset
// before init leaves the estimator uninitialised (no half-configured solver).
#include "firmware/solver_adapters.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

namespace {

using tt::solver::Status;

TEST(SolverAdapters, MheAdapterRejectsEachInvalidSlipBoundOrSampleTime) {
  struct Bad {
    const char* what;
    float slip_min, slip_max, dt;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Bad cases[] = {{"slip_min 0", 0.0F, 1.0F, 0.2F},   {"slip_min NaN", nan, 1.0F, 0.2F},
                       {"min > max", 0.9F, 0.5F, 0.2F},    {"slip_max NaN", 0.25F, nan, 0.2F},
                       {"dt 0", 0.25F, 1.0F, 0.0F},        {"dt NaN", 0.25F, 1.0F, nan}};
  auto a = std::make_unique<tt::fw::MheAdapter>();
  for (const Bad& c : cases) {
    tt::solver::MheSettings<float> s;
    s.slip_min = c.slip_min;
    s.slip_max = c.slip_max;
    s.dt = c.dt;
    EXPECT_EQ(a->init(s, tt::perf::CycleClock{}), Status::kInfeasible) << c.what;
  }
  EXPECT_EQ(a->init(tt::solver::MheSettings<float>{}, tt::perf::CycleClock{}), Status::kOk);
  EXPECT_EQ(a->prepare(), Status::kOk);
}

TEST(SolverAdapters, MheAdapterResetBeforeInitLeavesTheEstimatorUninitialised) {
  auto a = std::make_unique<tt::fw::MheAdapter>();
  a->reset();
  EXPECT_EQ(a->prepare(), Status::kNotInitialised);
  tt::fw::EstimatorMeasurement m{};
  tt::fw::EstimateMsg e{};
  EXPECT_EQ(a->feedback(m, e), Status::kNotInitialised);
  EXPECT_FALSE(e.valid);
}

}  // namespace
