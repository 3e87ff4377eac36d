// Timing probes in the spirit of PX4's perf counters: statically allocated, no I/O, clock
// supplied by the board. Two kinds:
//   ElapsedCounter  - execution time of a code section (begin()/end() or ScopedElapsed)
//   IntervalCounter - interval between successive events (jitter of a periodic task)
// Each keeps count, min, mean, max and last in ticks of the board's cycle counter.
#pragma once

#include <cstdint>
#include <limits>

namespace tt::perf {

/// The board's free-running cycle counter. 32 bits, wraps; intervals are computed with
/// unsigned subtraction, so any interval shorter than one wrap period is exact.
struct CycleClock {
  std::uint32_t (*now)() = nullptr;  ///< current counter value; nullptr = no clock
  std::uint32_t hz = 0U;             ///< counter frequency in Hz (0 = unknown)

  [[nodiscard]] bool valid() const noexcept { return now != nullptr; }
  [[nodiscard]] std::uint32_t read() const noexcept { return now != nullptr ? now() : 0U; }
  /// Convert ticks to microseconds (0 when the frequency is unknown).
  [[nodiscard]] double to_us(std::uint64_t ticks) const noexcept {
    return hz == 0U ? 0.0 : static_cast<double>(ticks) * 1.0e6 / static_cast<double>(hz);
  }
};

/// Running statistics over uint32 samples. Sum is 64-bit: 2^32 samples of 2^32 ticks cannot
/// overflow it.
struct Stats {
  std::uint32_t count = 0U;
  std::uint32_t min = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t max = 0U;
  std::uint32_t last = 0U;
  std::uint64_t sum = 0U;

  constexpr void add(std::uint32_t sample) noexcept {
    if (count < std::numeric_limits<std::uint32_t>::max()) {
      ++count;
      sum += sample;
    }  // saturates: count and sum freeze; min/max/last keep updating
    if (sample < min) {
      min = sample;
    }
    if (sample > max) {
      max = sample;
    }
    last = sample;
  }
  [[nodiscard]] constexpr std::uint32_t mean() const noexcept {
    return count == 0U ? 0U : static_cast<std::uint32_t>(sum / count);
  }
  [[nodiscard]] constexpr std::uint32_t min_or_zero() const noexcept { return count == 0U ? 0U : min; }
  constexpr void reset() noexcept { *this = Stats{}; }
};

/// Execution time of a section.
class ElapsedCounter {
 public:
  constexpr ElapsedCounter() noexcept = default;
  constexpr explicit ElapsedCounter(const char* name) noexcept : name_(name) {}

  void begin(const CycleClock& clk) noexcept {
    start_ = clk.read();
    running_ = true;
  }
  /// Records the section and returns its length in ticks (0 if begin() was not called).
  std::uint32_t end(const CycleClock& clk) noexcept {
    if (!running_) {
      return 0U;
    }
    running_ = false;
    const std::uint32_t dt = clk.read() - start_;
    stats_.add(dt);
    return dt;
  }
  void record(std::uint32_t ticks) noexcept { stats_.add(ticks); }

  [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
  [[nodiscard]] const char* name() const noexcept { return name_; }
  void reset() noexcept { stats_.reset(); }

 private:
  const char* name_ = "";
  Stats stats_{};
  std::uint32_t start_ = 0U;
  bool running_ = false;
};

/// Interval between successive events (the first event only arms it).
class IntervalCounter {
 public:
  constexpr IntervalCounter() noexcept = default;
  constexpr explicit IntervalCounter(const char* name) noexcept : name_(name) {}

  /// Returns the interval since the previous event in ticks (0 for the first event).
  std::uint32_t event(const CycleClock& clk) noexcept { return event_at(clk.read()); }
  std::uint32_t event_at(std::uint32_t now) noexcept {
    if (!armed_) {
      armed_ = true;
      prev_ = now;
      return 0U;
    }
    const std::uint32_t dt = now - prev_;
    prev_ = now;
    stats_.add(dt);
    return dt;
  }
  [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
  [[nodiscard]] const char* name() const noexcept { return name_; }
  void reset() noexcept {
    stats_.reset();
    armed_ = false;
  }

 private:
  const char* name_ = "";
  Stats stats_{};
  std::uint32_t prev_ = 0U;
  bool armed_ = false;
};

/// RAII section timer: begin on construction, end on destruction.
class ScopedElapsed {
 public:
  ScopedElapsed(ElapsedCounter& c, const CycleClock& clk) noexcept : c_(c), clk_(clk) { c_.begin(clk_); }
  ~ScopedElapsed() { c_.end(clk_); }
  ScopedElapsed(const ScopedElapsed&) = delete;
  ScopedElapsed& operator=(const ScopedElapsed&) = delete;
  ScopedElapsed(ScopedElapsed&&) = delete;
  ScopedElapsed& operator=(ScopedElapsed&&) = delete;

 private:
  ElapsedCounter& c_;
  const CycleClock& clk_;
};

}  // namespace tt::perf
