#pragma once
// Writing numbers into result tables: the JSON spellings every table shares.

#include <nlohmann/json.hpp>

#include "plant/types.h"

namespace uvms {

/// A number, or null where it is NaN or infinite (JSON has no such numbers): how every result
/// table writes a metric that could not be computed.
nlohmann::json FiniteOrNull(double x);

/// The 6 + n entries of v as a JSON array.
nlohmann::json ToJsonArray(const DofVector& v);

}  // namespace uvms
