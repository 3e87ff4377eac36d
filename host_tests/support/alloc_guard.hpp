// Allocation guard for host tests: while armed, every operator new / new[] and every C
// allocation (malloc, calloc, realloc) made by code linked into the test is counted.
// Control-path code must not allocate after initialisation; tests arm the guard around the
// calls they check and assert that the count stayed zero.
//
//   tt::test::AllocGuard guard;            // armed
//   controller.step(...);
//   EXPECT_EQ(guard.allocations(), 0U);
//
// Eigen: control-path targets define EIGEN_NO_MALLOC, which propagates to every test that
// links them; any dynamic-size Eigen allocation then asserts in debug builds and is counted
// here in all builds (Eigen allocates through malloc).
#pragma once

#include <cstddef>

namespace tt::test {

class AllocGuard {
 public:
  AllocGuard() noexcept;
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;

  /// Allocations counted since this guard was armed.
  [[nodiscard]] std::size_t allocations() const noexcept;
  /// Bytes requested since this guard was armed.
  [[nodiscard]] std::size_t bytes() const noexcept;

 private:
  std::size_t start_count_;
  std::size_t start_bytes_;
  bool was_armed_;
};

/// Whether a guard is armed right now.
bool alloc_guard_armed() noexcept;

}  // namespace tt::test
