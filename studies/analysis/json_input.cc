#include "studies/analysis/json_input.h"

#include <cmath>
#include <sstream>

#include "plant/input_error.h"

namespace uvms {
namespace {

std::string Interval(double lower, double upper) {
  std::ostringstream out;
  out << "[" << lower << ", " << upper << "]";
  return out.str();
}

}  // namespace

nlohmann::json FiniteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json ToJsonArray(const Vector8& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < kNumDof; ++i) out.push_back(v[i]);
  return out;
}

void JsonInput::Fail(const std::string& path, const nlohmann::json& value,
                     const std::string& expected) const {
  std::string shown = value.is_null() ? "missing" : value.dump();
  if (shown.size() > 80) shown = shown.substr(0, 77) + "...";
  throw InputError(FormatInputError(source_, path, shown, expected));
}

void JsonInput::Object(const nlohmann::json& node, const std::string& path,
                       std::initializer_list<const char*> known) const {
  if (!node.is_object()) Fail(path, node, "an object");
  for (auto it = node.begin(); it != node.end(); ++it) {
    bool found = false;
    std::string list;
    for (const char* key : known) {
      found = found || it.key() == key;
      list += (list.empty() ? "" : ", ") + std::string(key);
    }
    if (!found) Fail(JoinPath(path, it.key()), it.value(), "no such key (known: " + list + ")");
  }
}

double JsonInput::Number(const nlohmann::json& node, const std::string& path, const char* key,
                         double fallback, double lower, double upper) const {
  if (!node.contains(key)) return fallback;
  const nlohmann::json& value = node.at(key);
  const double x = value.is_number() ? value.get<double>() : NAN;
  if (!value.is_number() || !std::isfinite(x) || x < lower || x > upper) {
    Fail(JoinPath(path, key), value, "a number in " + Interval(lower, upper));
  }
  return x;
}

std::int64_t JsonInput::Integer(const nlohmann::json& node, const std::string& path,
                                const char* key, std::int64_t fallback, std::int64_t lower,
                                std::int64_t upper) const {
  if (!node.contains(key)) return fallback;
  const nlohmann::json& value = node.at(key);
  if (!value.is_number_integer() || value.get<std::int64_t>() < lower ||
      value.get<std::int64_t>() > upper) {
    Fail(JoinPath(path, key), value,
         "an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]");
  }
  return value.get<std::int64_t>();
}

bool JsonInput::Boolean(const nlohmann::json& node, const std::string& path, const char* key,
                        bool fallback) const {
  if (!node.contains(key)) return fallback;
  const nlohmann::json& value = node.at(key);
  if (!value.is_boolean()) Fail(JoinPath(path, key), value, "true or false");
  return value.get<bool>();
}

std::string JsonInput::String(const nlohmann::json& node, const std::string& path, const char* key,
                              const std::string& fallback) const {
  if (!node.contains(key)) return fallback;
  const nlohmann::json& value = node.at(key);
  if (!value.is_string()) Fail(JoinPath(path, key), value, "a string");
  return value.get<std::string>();
}

std::string JsonInput::Choice(const nlohmann::json& node, const std::string& path, const char* key,
                              const std::string& fallback,
                              std::initializer_list<const char*> choices) const {
  const std::string value = String(node, path, key, fallback);
  std::string list;
  for (const char* choice : choices) {
    if (value == choice) return value;
    list += (list.empty() ? "" : ", ") + std::string(choice);
  }
  Fail(JoinPath(path, key), node.at(key), "one of: " + list);
}

Vector8 JsonInput::Vector8Or(const nlohmann::json& node, const std::string& path, const char* key,
                             const Vector8& fallback, double lower, double upper) const {
  if (!node.contains(key)) return fallback;
  const nlohmann::json& value = node.at(key);
  const std::string here = JoinPath(path, key);
  const std::string expected = "8 numbers (or one for all 8) in " + Interval(lower, upper);
  if (value.is_number()) {
    const double x = value.get<double>();
    if (!std::isfinite(x) || x < lower || x > upper) Fail(here, value, expected);
    return Vector8::Constant(x);
  }
  if (!value.is_array() || value.size() != kNumDof) Fail(here, value, expected);
  Vector8 out;
  for (int i = 0; i < kNumDof; ++i) {
    const nlohmann::json& entry = value[i];
    const double x = entry.is_number() ? entry.get<double>() : NAN;
    if (!entry.is_number() || !std::isfinite(x) || x < lower || x > upper) {
      Fail(here + "/" + std::to_string(i), entry, "a number in " + Interval(lower, upper));
    }
    out[i] = x;
  }
  return out;
}

}  // namespace uvms
