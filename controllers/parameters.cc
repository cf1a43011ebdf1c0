#include "controllers/parameters.h"

#include <cmath>
#include <set>

namespace uvms {
namespace {

// Shortest text that reads back as the same double; NaN and infinities spelled out (JSON has
// no literal for them).
std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return nlohmann::json(value).dump();
}

std::string BoundText(const ParameterDescription& d) {
  return "a finite number in [" + FormatNumber(d.lower) + ", " + FormatNumber(d.upper) + "]" +
         (d.unit.empty() ? "" : " [" + d.unit + "]");
}

std::string KnownKeys(std::span<const ParameterDescription> descriptions) {
  std::string out;
  for (const ParameterDescription& d : descriptions) out += (out.empty() ? "" : ", ") + d.name;
  return out.empty() ? "no parameters" : "one of " + out;
}

double ReadNumber(const ParameterDescription& d, const nlohmann::json& value,
                  const std::string& source, const std::string& path) {
  // A JSON boolean is not a number here, although nlohmann would convert it.
  if (!value.is_number()) {
    throw InputError(FormatInputError(source, path, value.dump(), BoundText(d)));
  }
  const double x = value.get<double>();
  CheckParameterValue(d, x, source, path);
  return x;
}

}  // namespace

double ResolvedValue(const nlohmann::json& resolved, const std::string& name, int dof) {
  const nlohmann::json& value = resolved.at(name);
  return value.is_array() ? value.at(dof).get<double>() : value.get<double>();
}

void CheckParameterValue(const ParameterDescription& d, double value, const std::string& source,
                         const std::string& json_path) {
  if (!(std::isfinite(value) && value >= d.lower && value <= d.upper)) {
    throw InputError(FormatInputError(source, json_path, FormatNumber(value), BoundText(d)));
  }
}

nlohmann::json ResolveParameters(std::span<const ParameterDescription> descriptions,
                                 const nlohmann::json& params, const std::string& source,
                                 const std::string& json_path) {
  if (!params.is_null() && !params.is_object()) {
    throw InputError(
        FormatInputError(source, json_path, params.dump(), "an object of controller parameters"));
  }
  if (params.is_object()) {
    for (const auto& [key, value] : params.items()) {
      bool known = false;
      for (const ParameterDescription& d : descriptions) known = known || d.name == key;
      if (!known) {
        throw InputError(FormatInputError(source, json_path + "/" + key,
                                          "unknown parameter '" + key + "'",
                                          KnownKeys(descriptions)));
      }
    }
  }
  nlohmann::json resolved = nlohmann::json::object();
  for (const ParameterDescription& d : descriptions) {
    const std::string path = json_path + "/" + d.name;
    const bool given = params.is_object() && params.contains(d.name);
    if (!d.per_dof) {
      resolved[d.name] =
          given ? ReadNumber(d, params.at(d.name), source, path) : d.default_value[0];
      continue;
    }
    std::vector<double> values(d.default_value.data(), d.default_value.data() + kNumDof);
    if (given) {
      const nlohmann::json& value = params.at(d.name);
      if (value.is_array()) {
        if (value.size() != static_cast<std::size_t>(kNumDof)) {
          throw InputError(FormatInputError(
              source, path, value.dump() + " (" + std::to_string(value.size()) + " values)",
              "one number or an array of 8 numbers ordered like xi (x y z phi theta psi q1 q2)"));
        }
        for (int i = 0; i < kNumDof; ++i) {
          values[i] = ReadNumber(d, value[i], source, path + "/" + std::to_string(i));
        }
      } else {
        values.assign(kNumDof, ReadNumber(d, value, source, path));
      }
    }
    resolved[d.name] = values;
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
