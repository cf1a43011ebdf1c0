#pragma once
// Writing numbers into result tables: the JSON spellings every table shares.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace uvms {

/// A number, or null where it is NaN or infinite (JSON has no such numbers): how every result
/// table writes a metric that could not be computed.
nlohmann::json FiniteOrNull(double x);

/// The entries of the vector v (e.g. the 6 + n of a DofVector) as a JSON array.
template <typename Derived>
nlohmann::json ToJsonArray(const Eigen::DenseBase<Derived>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace uvms
