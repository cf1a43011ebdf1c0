#pragma once
// Controller parameters: what the registry lists, validates and the tuner optimises over.
//
// Each controller's parameters are a plain aggregate with in-class defaults (e.g.
// SmcEalParameters) and a static table of ParameterField entries binding each JSON key to a
// member. That one table is the single source of the key's name, unit, bounds and scale; the
// default comes from the aggregate's default-constructed value, so it is written once.
//
// JSON form of a parameter object: {"key": value, ...}. A missing key takes its default. A
// per-DOF parameter takes an array of 8 numbers ordered like xi (x y z phi theta psi q1 q2) or a
// single number standing for all 8. Unknown keys, wrong types, wrong lengths, non-finite or
// out-of-bound values are refused with an InputError naming the key, the value and the bound.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "plant/input_error.h"
#include "plant/types.h"

namespace uvms {

/// One parameter as the registry lists it.
struct ParameterDescription {
  std::string name;     ///< JSON key
  std::string unit;     ///< e.g. "m/s^2 | rad/s^2" (translations | rotations and joints)
  std::string meaning;  ///< one line for `uvmsbench list`
  /// For a scalar parameter all 8 entries hold the one value.
  Vector8 default_value = Vector8::Zero();
  double lower = 0.0;      ///< inclusive, applies to every DOF
  double upper = 0.0;      ///< inclusive, applies to every DOF
  bool per_dof = false;    ///< 8 values, ordered like xi
  bool log_scale = false;  ///< tune log(value) rather than value; then lower > 0
  bool tunable = true;     ///< false for switches and safety limits the tuner must not touch
  bool operator==(const ParameterDescription&) const = default;
};

/// `name`'s resolved value in a ResolveParameters() result: the scalar, or entry `dof`.
double ResolvedValue(const nlohmann::json& resolved, const std::string& name, int dof = 0);

/// Checks `params` (an object or null) against `descriptions` and returns a complete object:
/// every key present, per-DOF values as arrays of 8, scalars as numbers. `source` and
/// `json_path` (where the object sits in its file) prefix every error message.
nlohmann::json ResolveParameters(std::span<const ParameterDescription> descriptions,
                                 const nlohmann::json& params, const std::string& source,
                                 const std::string& json_path = "");

/// Throws InputError unless lower <= value <= upper and value is finite.
void CheckParameterValue(const ParameterDescription& description, double value,
                         const std::string& source, const std::string& json_path);

/// Throws InputError if the descriptions themselves are inconsistent (duplicate name, default
/// out of bound, log scale with lower <= 0). The registry runs it on every entry it accepts.
void CheckParameterDescriptions(std::span<const ParameterDescription> descriptions,
                                const std::string& source);

/// Binds one JSON key to a member of the parameter aggregate P. A `double` member is a scalar
/// parameter, a `Vector8` member a per-DOF one.
template <typename P>
struct ParameterField {
  std::string name;
  std::string unit;
  std::string meaning;
  double lower = 0.0;
  double upper = 0.0;
  bool log_scale = false;
  bool tunable = true;
  std::variant<double P::*, Vector8 P::*> member;
};

/// P's parameter table as descriptions, defaults taken from P{}.
template <typename P>
std::vector<ParameterDescription> DescribeParameters() {
  const P defaults{};
  std::vector<ParameterDescription> out;
  for (const ParameterField<P>& field : P::Fields()) {
    ParameterDescription d{.name = field.name,
                           .unit = field.unit,
                           .meaning = field.meaning,
                           .lower = field.lower,
                           .upper = field.upper,
                           .log_scale = field.log_scale,
                           .tunable = field.tunable};
    if (const auto* scalar = std::get_if<double P::*>(&field.member)) {
      d.default_value = Vector8::Constant(defaults.**scalar);
    } else {
      d.default_value = defaults.*std::get<Vector8 P::*>(field.member);
      d.per_dof = true;
    }
    out.push_back(std::move(d));
  }
  return out;
}

/// Fills P from a ResolveParameters() result (no further checks: it is complete and in bounds).
template <typename P>
P ParametersFromResolved(const nlohmann::json& resolved) {
  P p{};
  for (const ParameterField<P>& field : P::Fields()) {
    if (const auto* scalar = std::get_if<double P::*>(&field.member)) {
      p.** scalar = ResolvedValue(resolved, field.name);
    } else {
      Vector8& v = p.*std::get<Vector8 P::*>(field.member);
      for (int i = 0; i < kNumDof; ++i) v[i] = ResolvedValue(resolved, field.name, i);
    }
  }
  return p;
}

/// Reads and checks P from JSON; a missing key takes P{}'s value.
template <typename P>
P ParseParameters(const nlohmann::json& params, const std::string& source,
                  const std::string& json_path = "") {
  return ParametersFromResolved<P>(
      ResolveParameters(DescribeParameters<P>(), params, source, json_path));
}

/// Checks every value of p against P's bounds; constructors call it so that a controller built
/// in C++ is held to the same bounds as one built from JSON.
template <typename P>
void CheckParameters(const P& p, const std::string& source) {
  for (const ParameterField<P>& field : P::Fields()) {
    const ParameterDescription d{.name = field.name,
                                 .unit = field.unit,
                                 .meaning = field.meaning,
                                 .lower = field.lower,
                                 .upper = field.upper};
    if (const auto* scalar = std::get_if<double P::*>(&field.member)) {
      CheckParameterValue(d, p.**scalar, source, "/" + field.name);
    } else {
      const Vector8& v = p.*std::get<Vector8 P::*>(field.member);
      for (int i = 0; i < kNumDof; ++i) {
        CheckParameterValue(d, v[i], source, "/" + field.name + "/" + std::to_string(i));
      }
    }
  }
}

/// CheckParameters(p, source), then p: for a constructor's initialiser list, so that the checks
/// run before any base class sees the values.
template <typename P>
const P& CheckedParameters(const P& p, const std::string& source) {
  CheckParameters(p, source);
  return p;
}

/// p as the complete JSON object ResolveParameters() returns.
template <typename P>
nlohmann::json ParametersToJson(const P& p) {
  nlohmann::json out = nlohmann::json::object();
  for (const ParameterField<P>& field : P::Fields()) {
    if (const auto* scalar = std::get_if<double P::*>(&field.member)) {
      out[field.name] = p.**scalar;
    } else {
      const Vector8& v = p.*std::get<Vector8 P::*>(field.member);
      out[field.name] = std::vector<double>(v.data(), v.data() + kNumDof);
    }
  }
  return out;
}

/// nlohmann::json hooks for every parameter aggregate with a Fields() table, so that
/// `json j = p;` and `j.get<P>()` work (found by argument-dependent lookup).
template <typename P>
concept HasParameterFields = requires {
  P::Fields();
};

template <HasParameterFields P>
void to_json(nlohmann::json& j, const P& p) {
  j = ParametersToJson(p);
}

template <HasParameterFields P>
void from_json(const nlohmann::json& j, P& p) {
  p = ParseParameters<P>(j, "parameters");
}

}  // namespace uvms
