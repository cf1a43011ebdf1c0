#pragma once
// Numbers every layer names: the one spelling of a value that does not exist.

#include <limits>

namespace uvms {

/// A value that does not exist (a metric with no samples, a time never reached, a cost not
/// computed): a quiet NaN, which the JSON output writes as null (common/json_output.h).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace uvms
