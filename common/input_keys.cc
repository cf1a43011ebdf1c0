#include "common/input_keys.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uvms {
namespace {

using nlohmann::json;

// A default the table was asked for and does not hold is the parser's mistake, not the file's.
[[noreturn]] void NoDefault(const InputKey& key) {
  throw std::logic_error("input key '" + std::string(key.name) + "' has no default in its table");
}

std::string_view TypeName(KeyType type) {
  switch (type) {
    case KeyType::kNumber:
      return "number";
    case KeyType::kInteger:
      return "integer";
    case KeyType::kBoolean:
      return "boolean";
    case KeyType::kString:
      return "string";
    case KeyType::kEnum:
      return "enum";
    case KeyType::kNumbers:
      return "numbers";
    case KeyType::kPerDof:
      return "per_dof";
    case KeyType::kQuantity:
      return "quantity";
    case KeyType::kObject:
      return "object";
    case KeyType::kArray:
      return "array";
    case KeyType::kOther:
      return "other";
  }
  return "other";
}

bool HasUnit(KeyType type) {
  return type == KeyType::kNumber || type == KeyType::kInteger || type == KeyType::kNumbers ||
         type == KeyType::kPerDof || type == KeyType::kQuantity;
}

void AddBounds(const Range& r, json& out) {
  if (std::isfinite(r.lower)) out[r.lower_open ? "exclusiveMinimum" : "minimum"] = r.lower;
  if (std::isfinite(r.upper)) out[r.upper_open ? "exclusiveMaximum" : "maximum"] = r.upper;
}

void AddBounds(const IntegerRange& r, json& out) {
  if (r.lower != IntegerRange{}.lower) out["minimum"] = r.lower;
  if (r.upper != IntegerRange{}.upper) out["maximum"] = r.upper;
}

}  // namespace

std::string_view InputKey::Unit() const {
  if (!unit.empty()) return unit;
  const std::string_view bound = type == KeyType::kInteger ? integers.unit : range.unit;
  if (!bound.empty()) return bound;
  return HasUnit(type) ? "-" : "";
}

double ReadNumber(const JsonReader& in, const InputKey& key) {
  if (!key.number_default) NoDefault(key);
  return in.Number(key.name, *key.number_default, key.range);
}

double ReadNumber(const JsonReader& in, const InputKey& key, double fallback) {
  return in.Number(key.name, fallback, key.range);
}

std::int64_t ReadInteger(const JsonReader& in, const InputKey& key) {
  if (!key.number_default) NoDefault(key);
  return in.Integer(key.name, static_cast<std::int64_t>(*key.number_default), key.integers);
}

std::int64_t ReadInteger(const JsonReader& in, const InputKey& key, std::int64_t fallback) {
  return in.Integer(key.name, fallback, key.integers);
}

bool ReadBoolean(const JsonReader& in, const InputKey& key) {
  if (key.default_text != "true" && key.default_text != "false") NoDefault(key);
  return in.Boolean(key.name, key.default_text == "true");
}

std::string ReadEnum(const JsonReader& in, const InputKey& key) {
  if (std::find(key.choices.begin(), key.choices.end(), key.default_text) == key.choices.end()) {
    NoDefault(key);
  }
  return in.Enum(key.name, std::string(key.default_text), key.choices);
}

json ToJson(const InputObject& object) {
  json keys = json::array();
  for (const InputKey& key : object.keys) {
    json k = {{"name", key.name}, {"type", TypeName(key.type)}, {"description", key.description}};
    if (HasUnit(key.type)) k["unit"] = key.Unit();
    if (key.type == KeyType::kInteger) {
      AddBounds(key.integers, k);
    } else if (HasUnit(key.type)) {
      AddBounds(key.range, k);
    }
    if (key.number_default) {
      if (key.type == KeyType::kInteger) {
        k["default"] = static_cast<std::int64_t>(*key.number_default);
      } else {
        k["default"] = *key.number_default;
      }
    } else if (key.type == KeyType::kEnum && std::find(key.choices.begin(), key.choices.end(),
                                                       key.default_text) != key.choices.end()) {
      k["default"] = key.default_text;
    } else if (!key.default_text.empty()) {
      // JSON text is the default itself; words are what the program does without the key.
      const json value = json::parse(key.default_text, nullptr, /*allow_exceptions=*/false);
      if (value.is_discarded()) {
        k["default_text"] = key.default_text;
      } else {
        k["default"] = value;
      }
    }
    if (key.type == KeyType::kEnum) {
      json names = json::array();
      for (const std::string_view name : key.choices) names.push_back(name);
      k["enum"] = names;
    }
    if (key.type == KeyType::kNumbers || key.type == KeyType::kQuantity) k["size"] = key.size;
    k["required"] = key.required;
    keys.push_back(std::move(k));
  }
  return {{"id", object.id}, {"description", object.description}, {"keys", keys}};
}

}  // namespace uvms
