// libFuzzer harness: the scenario loader (tools/scenario, toml++). Host-only code that may
// throw: its documented error type tt::scenario::ScenarioError is the expected rejection of a
// bad file; any other exception escapes and libFuzzer reports it as a crash (a finding), as do
// sanitizer errors. An accepted scenario must be usable: its epoch count and plant parameters
// (dropout schedule) are computed, and a few invariants are checked.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tt::scenario::Scenario sc = tt::scenario::parse(text, "fuzz.toml");
    if (!(sc.duration > 0.0) || !std::isfinite(sc.duration) || sc.course.segments().empty() ||
        !(sc.course.length() > 0.0)) {
      std::abort();  // accepted but unusable
    }
    const std::uint32_t n = sc.epochs();
    if (n < 1000000U) {  // the schedule draw is linear in the epochs; skip absurd durations
      const auto p = sc.plant_params(sc.seed);
      static_cast<void>(p);
    }
  } catch (const tt::scenario::ScenarioError&) {
    return 0;  // rejected with a message: the documented behaviour
  }
  return 0;
}
