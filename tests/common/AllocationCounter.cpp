#include "common/AllocationCounter.h"

#include <cstddef>

namespace {
thread_local long t_allocations = 0;
thread_local int t_active = 0;
}  // namespace

// gcc says __SANITIZE_ADDRESS__; clang says __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ASPACE_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ASPACE_UNDER_ASAN 1
#endif

#if defined(ASPACE_UNDER_ASAN)
namespace aspace::testing {
bool allocationCountingAvailable() { return false; }
}  // namespace aspace::testing
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

// Interpose the allocator entry points; glibc's own functions do the work.
void* malloc(std::size_t n) {
  if (t_active) ++t_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  if (t_active) ++t_allocations;
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  if (t_active) ++t_allocations;
  return __libc_realloc(p, n);
}
}
namespace aspace::testing {
bool allocationCountingAvailable() { return true; }
}  // namespace aspace::testing
#endif

namespace aspace::testing {
AllocationCounter::AllocationCounter() : start_(t_allocations) { ++t_active; }
AllocationCounter::~AllocationCounter() { --t_active; }
long AllocationCounter::count() const { return t_allocations - start_; }
}  // namespace aspace::testing
