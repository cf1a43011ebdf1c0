#pragma once
// The keys of every JSON input object, each listed once with what a reader of the file needs to
// know: its JSON type, its bound and unit, its default, its choices and a one-line meaning. The
// parser reads through the same table (a KeyTable is the JsonReader's list of allowed keys, and
// ReadNumber, ReadInteger, ... take the bound and the default from its entry), and
// tests/schemas/schema_probe --keys prints every table, from which schemas/make_schemas.py writes
// the JSON Schemas and the key tables of docs/study_files.md and docs/tuning.md. A key the
// parser accepts is therefore documented, and a documented bound is the one the parser checks.
//
//   constexpr KeyTable<2> kSanity{"study.sanity", "bounds beyond which a trial fails", {{
//       input::Number("max_speed_mps", Range::Closed(1e-6, 1e9, "m/s"), 50, "speed"),
//       input::Number("max_angular_rate_radps", Range::Closed(1e-6, 1e9, "rad/s"), 50, "..."),
//   }}};
//   const JsonReader in = study.Child("sanity", kSanity);      // allowed keys: the table's
//   s.max_speed_mps = ReadNumber(in, kSanity["max_speed_mps"]);  // a misspelt key: no build

#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/json_reader.h"

namespace uvms {

/// What a key's value is in the file.
enum class KeyType : std::uint8_t {
  kNumber,   ///< a number in `range`
  kInteger,  ///< an integer in `integers`
  kBoolean,
  kString,
  kEnum,      ///< a string among `choices`
  kNumbers,   ///< an array of `size` numbers in `range` (size 0: one per joint of the model)
  kPerDof,    ///< one number for every DOF, or 6 + n numbers ordered like xi, in `range`
  kQuantity,  ///< a model file's {"value", "unit", "source", "note"}: `size` numbers in `range`
              ///< (size 0: one number), in the unit the file must state, range.unit
  kObject,    ///< an object with a table of its own
  kArray,     ///< an array (of objects with a table of their own, or as `description` says)
  kOther,     ///< any other shape, as `description` says (a name or an object, a map, ...)
};

/// One key of an input object.
struct InputKey {
  std::string_view name;
  KeyType type = KeyType::kOther;
  /// One line: what the key means, without its unit, bound or default (those are below).
  std::string_view description;
  Range range = {};            ///< kNumber, kNumbers, kPerDof: the bound the parser checks
  IntegerRange integers = {};  ///< kInteger
  Keys choices = {};           ///< kEnum
  /// kNumbers: the entries (0: one per joint of the model). kQuantity: 0 one number, n > 0 n
  /// numbers (9: a 3x3 matrix, by rows), -1 an array of any length (a column, whose source its
  /// parent states).
  int size = 0;
  /// The default of a number or an integer, the one the parser takes when the key is missing.
  std::optional<double> number_default = std::nullopt;
  /// The default of any other type: an enumeration's by its name ("cvode"), the rest as JSON
  /// text ("true", "\"\""), or in words when the program computes it ("the file's stem");
  /// empty when the key has none or is required.
  std::string_view default_text = "";
  bool required = false;
  /// The unit documented when it differs from the bound's (a bound read without brackets in
  /// messages, such as a spread, still documents "-").
  std::string_view unit = "";

  /// The documented unit: `unit`, else the bound's, else "-" for a number.
  std::string_view Unit() const;
  /// The same key, required.
  constexpr InputKey Required() const {
    InputKey k = *this;
    k.required = true;
    return k;
  }
  /// The same key, documenting `u` as its unit.
  constexpr InputKey InUnit(std::string_view u) const {
    InputKey k = *this;
    k.unit = u;
    return k;
  }
};

/// Makers of the table's entries, by type.
namespace input {
constexpr InputKey Number(std::string_view name, const Range& range, std::optional<double> fallback,
                          std::string_view description) {
  return {.name = name,
          .type = KeyType::kNumber,
          .description = description,
          .range = range,
          .number_default = fallback};
}
constexpr InputKey Integer(std::string_view name, const IntegerRange& range,
                           std::optional<double> fallback, std::string_view description) {
  return {.name = name,
          .type = KeyType::kInteger,
          .description = description,
          .integers = range,
          .number_default = fallback};
}
constexpr InputKey Boolean(std::string_view name, std::string_view fallback,
                           std::string_view description) {
  return {.name = name,
          .type = KeyType::kBoolean,
          .description = description,
          .default_text = fallback};
}
constexpr InputKey String(std::string_view name, std::string_view fallback,
                          std::string_view description) {
  return {
      .name = name, .type = KeyType::kString, .description = description, .default_text = fallback};
}
constexpr InputKey Enum(std::string_view name, Keys choices, std::string_view fallback,
                        std::string_view description) {
  return {.name = name,
          .type = KeyType::kEnum,
          .description = description,
          .choices = choices,
          .default_text = fallback};
}
constexpr InputKey Numbers(std::string_view name, int size, const Range& range,
                           std::string_view fallback, std::string_view description) {
  return {.name = name,
          .type = KeyType::kNumbers,
          .description = description,
          .range = range,
          .size = size,
          .default_text = fallback};
}
constexpr InputKey PerDof(std::string_view name, const Range& range, std::string_view fallback,
                          std::string_view description) {
  return {.name = name,
          .type = KeyType::kPerDof,
          .description = description,
          .range = range,
          .default_text = fallback};
}
constexpr InputKey Quantity(std::string_view name, int size, const Range& range,
                            std::string_view description) {
  return {.name = name,
          .type = KeyType::kQuantity,
          .description = description,
          .range = range,
          .size = size};
}
constexpr InputKey Object(std::string_view name, std::string_view fallback,
                          std::string_view description) {
  return {
      .name = name, .type = KeyType::kObject, .description = description, .default_text = fallback};
}
constexpr InputKey Array(std::string_view name, std::string_view fallback,
                         std::string_view description) {
  return {
      .name = name, .type = KeyType::kArray, .description = description, .default_text = fallback};
}
constexpr InputKey Other(std::string_view name, std::string_view fallback,
                         std::string_view description) {
  return {
      .name = name, .type = KeyType::kOther, .description = description, .default_text = fallback};
}
}  // namespace input

/// An input object's table as the dump shows it: "study", "study.realism", "trajectory.helix".
struct InputObject {
  std::string_view id;
  std::string_view description;
  std::vector<InputKey> keys;
};

/// The keys of one input object, with its id and meaning. Converts to the JsonReader's allowed
/// keys, in the table's order (which is the order messages list them in).
template <std::size_t N>
class KeyTable {
 public:
  constexpr KeyTable(std::string_view id, std::string_view description,
                     const std::array<InputKey, N>& keys)
      : id_(id), description_(description), keys_(keys) {
    for (std::size_t i = 0; i < N; ++i) names_[i] = keys_[i].name;
  }

  /// The entry of `name`; a name the table lacks does not compile.
  consteval const InputKey& operator[](std::string_view name) const {
    for (const InputKey& key : keys_) {
      if (key.name == name) return key;
    }
    throw "KeyTable: no such key";  // not a constant expression: the build fails here
  }

  constexpr operator Keys() const { return names_; }  // NOLINT: the allowed keys
  constexpr const std::array<std::string_view, N>& names() const { return names_; }
  InputObject Object() const { return {id_, description_, {keys_.begin(), keys_.end()}}; }

 private:
  std::string_view id_;
  std::string_view description_;
  std::array<InputKey, N> keys_;
  std::array<std::string_view, N> names_{};
};

/// Reads `key` as its table says: its bound, and its default when the file leaves it out (the
/// forms with a fallback take that one instead: a default the program computes).
double ReadNumber(const JsonReader& in, const InputKey& key);
double ReadNumber(const JsonReader& in, const InputKey& key, double fallback);
std::int64_t ReadInteger(const JsonReader& in, const InputKey& key);
std::int64_t ReadInteger(const JsonReader& in, const InputKey& key, std::int64_t fallback);
/// Boolean and Enum with the table's default_text ("true" or "false"; a choice's name).
bool ReadBoolean(const JsonReader& in, const InputKey& key);
std::string ReadEnum(const JsonReader& in, const InputKey& key);

/// {"id", "description", "keys": [{"name", "type", "description", "unit", bounds as JSON
/// Schema spells them (minimum, exclusiveMinimum, ...), "default", "enum", "size",
/// "required"}]}: what schema_probe --keys prints for schemas/make_schemas.py.
nlohmann::json ToJson(const InputObject& object);

}  // namespace uvms
