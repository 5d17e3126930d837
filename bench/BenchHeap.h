#pragma once
// Benchmarks only: live heap bytes and their high-water mark, by interposing malloc/calloc/
// realloc/free (glibc's __libc_* do the work), so Eigen's allocations and operator new's alike are
// seen. Include in exactly one translation unit of a benchmark executable.
#include <malloc.h>

#include <atomic>
#include <cstddef>
#include <cstdio>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace aspace::bench {
inline std::atomic<long long> g_live{0}, g_peak{0};
inline void track(long long delta) {
  const long long live = g_live += delta;
  long long peak = g_peak.load(std::memory_order_relaxed);
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {}
}
/// Starts a measurement: returns the live bytes now and resets the high-water mark to them.
inline long long startHeapPeak() {
  g_peak.store(g_live.load());
  return g_live.load();
}
/// Peak live bytes above `base` since startHeapPeak().
inline long long heapPeakSince(long long base) { return g_peak.load() - base; }
}  // namespace aspace::bench

extern "C" {
void* malloc(std::size_t n) {
  void* p = __libc_malloc(n);
  if (p) aspace::bench::track(static_cast<long long>(malloc_usable_size(p)));
  return p;
}
void* calloc(std::size_t a, std::size_t b) {
  void* p = __libc_calloc(a, b);
  if (p) aspace::bench::track(static_cast<long long>(malloc_usable_size(p)));
  return p;
}
void* realloc(void* old, std::size_t n) {
  const long long before = old ? static_cast<long long>(malloc_usable_size(old)) : 0;
  void* p = __libc_realloc(old, n);
  if (p) aspace::bench::track(static_cast<long long>(malloc_usable_size(p)) - before);
  else if (n == 0 && old) aspace::bench::track(-before);
  return p;
}
void free(void* p) {
  if (!p) return;
  aspace::bench::track(-static_cast<long long>(malloc_usable_size(p)));
  __libc_free(p);
}
}
