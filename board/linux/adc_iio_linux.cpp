#include "adc_iio_linux.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace tt::board::linux_adc {

bool parse_raw(const char* text, std::size_t n, std::uint32_t& out) noexcept {
  std::uint64_t v = 0U;
  std::size_t digits = 0U;
  for (std::size_t i = 0U; i < n && i < 32U; ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      if (digits >= 10U) {
        return false;
      }
      v = v * 10U + static_cast<std::uint64_t>(c - '0');
      ++digits;
    } else if (c == '\n' || c == '\0' || c == ' ') {
      break;
    } else {
      return false;
    }
  }
  if (digits == 0U || v > 0x7FFFFFFFULL) {
    return false;
  }
  out = static_cast<std::uint32_t>(v);
  return true;
}

IioAdc::~IioAdc() { close_all(); }

void IioAdc::close_all() noexcept {
  for (int& fd : fd_) {
    if (fd >= 0) {
      static_cast<void>(::close(fd));
      fd = -1;
    }
  }
}

int IioAdc::attach(std::uint8_t ch, const char* path) noexcept {
  if (ch >= kChannels || path == nullptr) {
    return EINVAL;
  }
  if (fd_[ch] >= 0) {
    static_cast<void>(::close(fd_[ch]));
    fd_[ch] = -1;
  }
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return errno;
  }
  fd_[ch] = fd;
  return 0;
}

drivers::hal::AdcReading IioAdc::read(std::uint8_t channel) noexcept {
  drivers::hal::AdcReading r{};
  if (channel >= kChannels || fd_[channel] < 0) {
    r.status = drivers::hal::AdcStatus::BadChannel;
    return r;
  }
  char buf[24] = {};
  const ssize_t n = ::pread(fd_[channel], &buf[0], sizeof buf - 1U, 0);
  std::uint32_t v = 0U;
  if (n <= 0 || !parse_raw(&buf[0], static_cast<std::size_t>(n), v)) {
    if (errors_ < 0xFFFFFFFFU) {
      ++errors_;
    }
    r.status = drivers::hal::AdcStatus::Error;
    return r;
  }
  r.counts = v;
  r.status = drivers::hal::AdcStatus::Ok;
  return r;
}

}  // namespace tt::board::linux_adc
