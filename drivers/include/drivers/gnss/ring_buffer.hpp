// Fixed-capacity byte ring buffer between a UART and the GNSS stream parser (ETL style:
// capacity is a compile-time constant, no heap). Single producer / single consumer in one
// thread of control: the driver writes received bytes, the parser peeks and discards.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tt::drivers::gnss {

template <std::size_t N>
class ByteRing {
  static_assert(N >= 16U && (N & (N - 1U)) == 0U, "capacity must be a power of two >= 16");

 public:
  static constexpr std::size_t kCapacity = N;

  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] std::size_t free_space() const noexcept { return N - count_; }
  [[nodiscard]] bool empty() const noexcept { return count_ == 0U; }
  [[nodiscard]] bool full() const noexcept { return count_ == N; }

  /// Append up to `n` bytes; returns how many fit (the rest is the caller's overflow).
  std::size_t push(const std::uint8_t* data, std::size_t n) noexcept {
    const std::size_t take = n < free_space() ? n : free_space();
    for (std::size_t i = 0U; i < take; ++i) {  // bounded by N
      buf_[(head_ + count_ + i) & kMask] = data[i];
    }
    count_ += take;
    return take;
  }

  /// Contiguous free region after the last byte, for a zero-copy UART read. Write at most
  /// `*len` bytes to the returned pointer, then call commit() with the number written.
  std::uint8_t* write_span(std::size_t* len) noexcept {
    const std::size_t tail = (head_ + count_) & kMask;
    const std::size_t to_end = N - tail;
    const std::size_t fs = free_space();
    *len = fs < to_end ? fs : to_end;
    return &buf_[tail];
  }
  /// Account for `n` bytes written through write_span() (clamped to the free space).
  void commit(std::size_t n) noexcept { count_ += (n < free_space() ? n : free_space()); }

  /// Byte at offset `i` from the oldest byte; 0 when i >= size() (callers check size first).
  [[nodiscard]] std::uint8_t peek(std::size_t i) const noexcept {
    return i < count_ ? buf_[(head_ + i) & kMask] : std::uint8_t{0U};
  }

  /// Copy `n` bytes starting at offset `off` into `dst`; returns the number copied
  /// (fewer when the ring holds less).
  std::size_t copy_out(std::size_t off, std::uint8_t* dst, std::size_t n) const noexcept {
    if (off >= count_) {
      return 0U;
    }
    const std::size_t avail = count_ - off;
    const std::size_t take = n < avail ? n : avail;
    for (std::size_t i = 0U; i < take; ++i) {  // bounded by N
      dst[i] = buf_[(head_ + off + i) & kMask];
    }
    return take;
  }

  /// The stored bytes [off, off + n) as at most two contiguous spans, for checksums that run
  /// over the ring in place. Returns the number of spans (0, 1 or 2).
  std::size_t spans(std::size_t off, std::size_t n, const std::uint8_t* ptr[2], std::size_t len[2]) const noexcept {
    if (off >= count_ || n == 0U) {
      return 0U;
    }
    const std::size_t avail = count_ - off;
    const std::size_t take = n < avail ? n : avail;
    const std::size_t start = (head_ + off) & kMask;
    const std::size_t first = (N - start) < take ? (N - start) : take;
    ptr[0] = &buf_[start];
    len[0] = first;
    if (first == take) {
      return 1U;
    }
    ptr[1] = &buf_[0];
    len[1] = take - first;
    return 2U;
  }

  /// Drop the `n` oldest bytes (clamped to size()).
  void discard(std::size_t n) noexcept {
    const std::size_t d = n < count_ ? n : count_;
    head_ = (head_ + d) & kMask;
    count_ -= d;
  }
  void clear() noexcept {
    head_ = 0U;
    count_ = 0U;
  }

 private:
  static constexpr std::size_t kMask = N - 1U;
  std::uint8_t buf_[N] = {};  // NOLINT(cppcoreguidelines-avoid-c-arrays)
  std::size_t head_ = 0U;
  std::size_t count_ = 0U;
};

}  // namespace tt::drivers::gnss
