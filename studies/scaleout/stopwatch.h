#pragma once
// The wall time of a campaign since it started, for the table's timing (never its results).

#include <chrono>

namespace uvms {

class Stopwatch {
 public:
  /// Seconds since construction [s].
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace uvms
