#include "common/json_output.h"

#include <cmath>

namespace uvms {

nlohmann::json FiniteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

}  // namespace uvms
