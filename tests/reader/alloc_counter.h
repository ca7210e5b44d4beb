// A replaced global operator new that counts allocations, so a test can show that a stretch of
// code allocates nothing, and that fails them (std::bad_alloc) while g_fail_allocations is set,
// so a test can show what a function does when the heap runs out. Include in exactly one source
// file of a test executable.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace cspz::test {
inline std::atomic<uint64_t> g_allocations{0};
inline std::atomic<bool> g_fail_allocations{false};
}  // namespace cspz::test

void* operator new(std::size_t n) {
  cspz::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (cspz::test::g_fail_allocations.load(std::memory_order_relaxed)) throw std::bad_alloc();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  cspz::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (cspz::test::g_fail_allocations.load(std::memory_order_relaxed)) throw std::bad_alloc();
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
// The replaced operators allocate with malloc, so free is the matching release; GCC, which sees
// only a delete calling free, would warn at every inlined delete without this.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
