#pragma once
// Proves that a call allocates nothing on the heap. Two independent guards:
//  - a replacement global operator new that counts every allocation in the process;
//  - Eigen's run-time check (EIGEN_RUNTIME_NO_MALLOC), which asserts inside Eigen itself.
//
//   uvms::testing::NoAllocationScope scope;
//   model.InverseDynamics(...);
//   EXPECT_EQ(scope.Allocations(), 0);

#include <cstddef>

namespace uvms::testing {

/// Allocations made by operator new since the process started.
std::size_t AllocationCount();

class NoAllocationScope {
 public:
  NoAllocationScope();
  ~NoAllocationScope();
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;
  /// Allocations made since construction.
  std::size_t Allocations() const;

 private:
  std::size_t start_;
};

}  // namespace uvms::testing
