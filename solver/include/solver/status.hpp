// Status returned by every solver entry point. Callers must handle every value
// ([[nodiscard]] on the functions that return it); there are no magic-number statuses.
#pragma once

#include <cstdint>

namespace tt::solver {

enum class Status : std::uint8_t {
  kOk = 0,          ///< converged / step accepted
  kMaxIter,         ///< iteration cap reached; the returned iterate is feasible but not optimal
  kMinStep,         ///< no progress possible (step below tolerance)
  kNaN,             ///< a NaN or Inf appeared in the data or the iterate; output not updated
  kInfeasible,      ///< the constraints cannot be met
  kNotInitialised,  ///< called before init()/prepare()
};

/// Short stable name for logs and reports.
const char* to_string(Status s) noexcept;

}  // namespace tt::solver
