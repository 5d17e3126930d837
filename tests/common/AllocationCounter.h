#pragma once
// Counts heap allocations (malloc, so Eigen's and operator new's alike) made by the current thread
// while a scope is active. Used to check that per-frame paths allocate nothing. Not available under
// AddressSanitizer, which owns malloc: available() is then false and tests should skip.
namespace aspace::testing {

bool allocationCountingAvailable();

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  long count() const;

 private:
  long start_;
};

}  // namespace aspace::testing
