// Status names used by logs, telemetry and the timing report: every enumerator has its own
// stable name, and a value outside the enum (corrupted telemetry byte) maps to "unknown".
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>

#include "solver/status.hpp"

namespace {

using tt::solver::Status;

TEST(StatusName, EveryStatusHasItsOwnStableName) {
  struct Named {
    Status s;
    const char* name;
  };
  const Named all[] = {{Status::kOk, "ok"},
                       {Status::kMaxIter, "max_iter"},
                       {Status::kMinStep, "min_step"},
                       {Status::kNaN, "nan"},
                       {Status::kInfeasible, "infeasible"},
                       {Status::kNotInitialised, "not_initialised"}};
  std::set<std::string> seen;
  for (const Named& n : all) {
    EXPECT_STREQ(tt::solver::to_string(n.s), n.name);
    seen.insert(tt::solver::to_string(n.s));
  }
  EXPECT_EQ(seen.size(), sizeof(all) / sizeof(all[0]));
}

TEST(StatusName, ValueOutsideTheEnumIsUnknown) {
  const auto bad = static_cast<Status>(static_cast<std::uint8_t>(200));
  EXPECT_STREQ(tt::solver::to_string(bad), "unknown");
}

}  // namespace
