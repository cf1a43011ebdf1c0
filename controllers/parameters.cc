#include "controllers/parameters.h"

#include <cmath>
#include <set>
#include <string_view>
#include <vector>

#include "plant/dof_vocabulary.h"
#include "plant/json_reader.h"

namespace uvms {
namespace {

// d's bound, in d's unit ("m/s^2 | rad/s^2": translations | rotations and joints).
Range RangeOf(const ParameterDescription& d) { return Range::Closed(d.lower, d.upper, d.unit); }

// "xi (x y z phi theta psi q1 q2)": how a per-DOF parameter's entries are ordered.
std::string DofOrder() {
  std::string out = "xi (";
  for (std::size_t i = 0; i < kDofNames.size(); ++i) {
    if (i > 0) out += ' ';
    out += kDofNames[i];
  }
  out += ')';
  return out;
}

}  // namespace

double ResolvedValue(const nlohmann::json& resolved, const std::string& name, int dof) {
  const nlohmann::json& value = resolved.at(name);
  return value.is_array() ? value.at(dof).get<double>() : value.get<double>();
}

void CheckParameterValue(const ParameterDescription& d, double value, const std::string& source,
                         const std::string& json_path) {
  CheckNumber(value, RangeOf(d), source, json_path);
}

nlohmann::json ResolveParameters(std::span<const ParameterDescription> descriptions,
                                 const nlohmann::json& params, const std::string& source,
                                 const std::string& json_path) {
  // null stands for no parameters given: every one takes its default.
  const nlohmann::json none = nlohmann::json::object();
  std::vector<std::string_view> names;
  for (const ParameterDescription& d : descriptions) names.push_back(d.name);
  const JsonReader in(params.is_null() ? none : params, source, json_path, names);
  static const std::string order = DofOrder();
  nlohmann::json resolved = nlohmann::json::object();
  for (const ParameterDescription& d : descriptions) {
    if (d.per_dof) {
      const Vector8 values = in.OneOrN<kNumDof>(d.name, d.default_value, RangeOf(d), order);
      resolved[d.name] = std::vector<double>(values.data(), values.data() + kNumDof);
    } else {
      resolved[d.name] = in.Number(d.name, d.default_value[0], RangeOf(d));
    }
  }
  return resolved;
}

void CheckParameterDescriptions(std::span<const ParameterDescription> descriptions,
                                const std::string& source) {
  std::set<std::string> names;
  for (const ParameterDescription& d : descriptions) {
    const std::string path = "/" + d.name;
    if (d.name.empty() || !names.insert(d.name).second) {
      throw InputError(
          FormatInputError(source, path, "'" + d.name + "'", "a unique, non-empty parameter name"));
    }
    if (!(std::isfinite(d.lower) && std::isfinite(d.upper) && d.lower <= d.upper)) {
      throw InputError(FormatInputError(
          source, path, "[" + FormatNumber(d.lower) + ", " + FormatNumber(d.upper) + "]",
          "finite bounds with lower <= upper"));
    }
    if (d.log_scale && !(d.lower > 0.0)) {
      throw InputError(FormatInputError(source, path, "lower = " + FormatNumber(d.lower),
                                        "lower > 0 for a log-scale parameter"));
    }
    for (int i = 0; i < (d.per_dof ? kNumDof : 1); ++i) {
      CheckParameterValue(d, d.default_value[i], source, path + " (default)");
    }
  }
}

}  // namespace uvms
