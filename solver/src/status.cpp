#include "solver/status.hpp"

namespace tt::solver {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kMaxIter:
      return "max_iter";
    case Status::kMinStep:
      return "min_step";
    case Status::kNaN:
      return "nan";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kNotInitialised:
      return "not_initialised";
  }
  return "unknown";
}

}  // namespace tt::solver
