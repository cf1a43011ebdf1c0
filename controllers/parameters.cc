#include "controllers/parameters.h"

#include <cmath>
#include <set>
#include <string_view>
#include <vector>

#include "common/json_reader.h"
#include "plant/dof_vocabulary.h"

namespace uvms {
namespace {

// d's bound, in d's unit ("m/s^2 | rad/s^2": translations | rotations and joints).
Range RangeOf(const ParameterDescription& d) { return Range::Closed(d.lower, d.upper, d.unit); }

}  // namespace

DofVector PerDof(double all) { return DofVector::Constant(kVehicleDof + 1, all); }

DofVector PerDof(const Vector6& vehicle, double joint) {
  DofVector out(kVehicleDof + 1);
  out << vehicle, joint;
  return out;
}

DofVector ExpandToDofs(const DofVector& value, int num_dof, const std::string& source,
                       const std::string& json_path) {
  if (value.size() == num_dof) return value;
  if (value.size() == 1) return DofVector::Constant(num_dof, value[0]);
  if (value.size() == kVehicleDof + 1) {
    DofVector out(num_dof);
    out.head<kVehicleDof>() = value.head<kVehicleDof>();
    out.tail(num_dof - kVehicleDof).setConstant(value[kVehicleDof]);
    return out;
  }
  std::string shown;
  for (int i = 0; i < value.size(); ++i) shown += (i == 0 ? "" : ", ") + FormatNumber(value[i]);
  const int joints = num_dof - kVehicleDof;
  throw InputError(FormatInputError(
      source, json_path, "[" + shown + "]",
      "one number or " + std::to_string(num_dof) + " numbers (6 + n for the model's n = " +
          std::to_string(joints) + (joints == 1 ? " joint" : " joints") + ")"));
}

nlohmann::json DefaultForDofs(const ParameterDescription& d, int num_dof) {
  const DofVector v = d.per_dof ? ExpandToDofs(d.default_value, num_dof, "parameter " + d.name,
                                               "/" + d.name + " (default)")
                                : d.default_value;
  if ((v.array() == v[0]).all()) return v[0];
  return std::vector<double>(v.data(), v.data() + v.size());
}
double ResolvedValue(const nlohmann::json& resolved, const std::string& name, int dof) {
  const nlohmann::json& value = resolved.at(name);
  return value.is_array() ? value.at(dof).get<double>() : value.get<double>();
}

void CheckParameterValue(const ParameterDescription& d, double value, const std::string& source,
                         const std::string& json_path) {
  CheckNumber(value, RangeOf(d), source, json_path);
}

nlohmann::json ResolveParameters(std::span<const ParameterDescription> descriptions,
                                 const nlohmann::json& params, const DofVocabulary& dofs,
                                 const std::string& source, const std::string& json_path) {
  // null stands for no parameters given: every one takes its default.
  const nlohmann::json none = nlohmann::json::object();
  std::vector<std::string_view> names;
  for (const ParameterDescription& d : descriptions) names.push_back(d.name);
  const JsonReader in(params.is_null() ? none : params, source, json_path, names);
  const std::string order = dofs.XiOrder();
  const int num_dof = dofs.size();
  nlohmann::json resolved = nlohmann::json::object();
  for (const ParameterDescription& d : descriptions) {
    if (d.per_dof) {
      const DofVector values =
          in.OneOrN(d.name, num_dof, ExpandToDofs(d.default_value, num_dof, source, "/" + d.name),
                    RangeOf(d), order);
      resolved[d.name] = std::vector<double>(values.data(), values.data() + num_dof);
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
    const bool short_form =
        d.default_value.size() == 1 || (d.per_dof && d.default_value.size() == kVehicleDof + 1);
    if (!short_form) {
      throw InputError(FormatInputError(
          source, path + " (default)", std::to_string(d.default_value.size()) + " entries",
          d.per_dof ? "1 or 7 entries (every DOF, or the vehicle's six and one for every joint)"
                    : "1 entry"));
    }
    for (int i = 0; i < d.default_value.size(); ++i) {
      CheckParameterValue(d, d.default_value[i], source, path + " (default)");
    }
  }
}

}  // namespace uvms
