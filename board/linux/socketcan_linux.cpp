// SocketCAN system calls (Linux only).
#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "socketcan_linux.hpp"

namespace tt::board::linux_can {
namespace {

std::uint64_t mono_us() noexcept {
  timespec ts{};
  static_cast<void>(clock_gettime(CLOCK_MONOTONIC, &ts));
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ULL + static_cast<std::uint64_t>(ts.tv_nsec) / 1000ULL;
}

std::uint64_t real_us() noexcept {
  timespec ts{};
  static_cast<void>(clock_gettime(CLOCK_REALTIME, &ts));
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ULL + static_cast<std::uint64_t>(ts.tv_nsec) / 1000ULL;
}

OpenResult fail(const char* step, int err) noexcept {
  OpenResult r{};
  r.ok = false;
  r.err = err;
  r.step = step;
  return r;
}

}  // namespace

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) {
    static_cast<void>(::close(fd_));
    fd_ = -1;
  }
  status_ = hal::CanStatus{};
}

OpenResult SocketCanBus::open(const char* ifname, const J1939Filter* filters, std::size_t n_filters) noexcept {
  close();
  if (ifname == nullptr || ifname[0] == '\0' || std::strlen(ifname) >= IFNAMSIZ) {
    return fail("ifname", EINVAL);
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return fail("socket", errno);  // EAFNOSUPPORT on kernels without CAN
  }
  can_filter f[kMaxFilters]{};
  const std::size_t nf = build_filters(filters, n_filters, &f[0], kMaxFilters);
  if (nf > 0U && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &f[0], static_cast<socklen_t>(nf * sizeof(can_filter))) != 0) {
    const int e = errno;
    static_cast<void>(::close(fd));
    return fail("filter", e);
  }
  const can_err_mask_t em = error_mask();
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) != 0) {
    const int e = errno;
    static_cast<void>(::close(fd));
    return fail("err_filter", e);
  }
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) {
    const int e = errno;
    static_cast<void>(::close(fd));
    return fail("timestamp", e);
  }
  ifreq ifr{};
  std::memcpy(&ifr.ifr_name[0], ifname, std::strlen(ifname) + 1U);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    const int e = errno;
    static_cast<void>(::close(fd));
    return fail("ifindex", e);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {  // MISRA-DEV DEV-8.2.5-01
    const int e = errno;
    static_cast<void>(::close(fd));
    return fail("bind", e);
  }
  fd_ = fd;
  status_ = hal::CanStatus{};
  status_.state = hal::CanBusState::ErrorActive;
  OpenResult ok{};
  ok.ok = true;
  ok.step = "open";
  return ok;
}

hal::CanTxResult SocketCanBus::send(const hal::CanFrame& frame) noexcept {
  if (fd_ < 0) {
    return hal::CanTxResult::Error;
  }
  can_frame cf{};
  if (!to_kernel(frame, cf)) {
    return hal::CanTxResult::InvalidFrame;
  }
  const ssize_t n = ::write(fd_, &cf, sizeof cf);
  if (n == static_cast<ssize_t>(sizeof cf)) {
    return hal::CanTxResult::Ok;
  }
  return classify_tx_errno(n < 0 ? errno : EIO, status_.state);
}

hal::CanRxResult SocketCanBus::receive(hal::CanFrame& out) noexcept {
  if (fd_ < 0) {
    return hal::CanRxResult::Error;
  }
  // Error frames are folded into status_ and skipped; at most 16 per call.
  for (unsigned guard = 0U; guard < 16U; ++guard) {
    can_frame cf{};
    iovec iov{};
    iov.iov_base = &cf;
    iov.iov_len = sizeof cf;
    alignas(cmsghdr) unsigned char ctrl[CMSG_SPACE(sizeof(timeval))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = &ctrl[0];
    msg.msg_controllen = sizeof ctrl;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        return hal::CanRxResult::Empty;
      }
      if (errno == ENETDOWN) {
        status_.state = hal::CanBusState::Stopped;
      }
      return hal::CanRxResult::Error;
    }
    if (n != static_cast<ssize_t>(sizeof cf)) {
      continue;  // not a classic CAN frame
    }
    ErrorEvent ev{};
    if (decode_error(cf, ev)) {
      ++error_frames_;
      apply_error(ev, status_);
      continue;
    }
    if (!from_kernel(cf, out)) {
      continue;
    }
    // Kernel receive time (CLOCK_REALTIME) mapped onto the monotonic board clock.
    std::uint64_t ts = mono_us();
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        const std::uint64_t rx_real =
            static_cast<std::uint64_t>(tv.tv_sec) * 1000000ULL + static_cast<std::uint64_t>(tv.tv_usec);
        const std::uint64_t now_real = real_us();
        const std::uint64_t age = now_real > rx_real ? now_real - rx_real : 0U;
        ts = ts > age ? ts - age : 0U;
      }
    }
    out.timestamp_us = ts;
    if (status_.state == hal::CanBusState::BusOff) {
      status_.state = hal::CanBusState::ErrorActive;  // receiving again: the controller is back
    }
    return hal::CanRxResult::Frame;
  }
  return hal::CanRxResult::Empty;
}

}  // namespace tt::board::linux_can
