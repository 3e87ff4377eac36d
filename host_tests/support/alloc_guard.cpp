#include "alloc_guard.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void __real_free(void* p);
void* __wrap_malloc(std::size_t size);
void* __wrap_calloc(std::size_t n, std::size_t size);
void* __wrap_realloc(void* p, std::size_t size);
void __wrap_free(void* p);
}

namespace {
std::atomic<bool> g_armed{false};
std::atomic<std::size_t> g_count{0U};
std::atomic<std::size_t> g_bytes{0U};

void note(std::size_t size) noexcept {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_count.fetch_add(1U, std::memory_order_relaxed);
    g_bytes.fetch_add(size, std::memory_order_relaxed);
  }
}

void* checked_new(std::size_t size) {
  note(size);
  void* p = __real_malloc(size == 0U ? 1U : size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}

void* checked_new_aligned(std::size_t size, std::align_val_t al) {
  note(size);
  void* p = std::aligned_alloc(static_cast<std::size_t>(al), ((size + static_cast<std::size_t>(al) - 1U) / static_cast<std::size_t>(al)) * static_cast<std::size_t>(al));
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

extern "C" {
void* __wrap_malloc(std::size_t size) {
  note(size);
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  note(n * size);
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  note(size);
  return __real_realloc(p, size);
}
void __wrap_free(void* p) { __real_free(p); }
}

// Replaceable global allocation functions ([new.delete]).
void* operator new(std::size_t size) { return checked_new(size); }
void* operator new[](std::size_t size) { return checked_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note(size);
  return __real_malloc(size == 0U ? 1U : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  note(size);
  return __real_malloc(size == 0U ? 1U : size);
}
void* operator new(std::size_t size, std::align_val_t al) { return checked_new_aligned(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return checked_new_aligned(size, al); }
void operator delete(void* p) noexcept { __real_free(p); }
void operator delete[](void* p) noexcept { __real_free(p); }
void operator delete(void* p, std::size_t) noexcept { __real_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __real_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace tt::test {

AllocGuard::AllocGuard() noexcept
    : start_count_(g_count.load()), start_bytes_(g_bytes.load()), was_armed_(g_armed.exchange(true)) {}

AllocGuard::~AllocGuard() { g_armed.store(was_armed_); }

std::size_t AllocGuard::allocations() const noexcept { return g_count.load() - start_count_; }
std::size_t AllocGuard::bytes() const noexcept { return g_bytes.load() - start_bytes_; }

bool alloc_guard_armed() noexcept { return g_armed.load(); }

}  // namespace tt::test
