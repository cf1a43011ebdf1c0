#pragma once
// A parameter struct's number- and integer-valued keys as one table each: the key in the JSON
// file, the member it fills and its bound with its unit. The same table drives parsing (Read*),
// writing back (Write*), validation of a struct built in code (Check*, the same messages as the
// parser) and the reader's list of allowed keys (KeysOf, JoinKeys) and its entry in the key tables (AppendInputKeys: the schema and the docs),
// so that a key is spelt once.
// Used by the waves' and the ocean current's parameters (plant/waves.cc, plant/ocean_current.cc).

#include <algorithm>
#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "common/input_error.h"
#include "common/input_keys.h"
#include "common/json_reader.h"

namespace uvms {

/// The key of the on/off switch that the current's and the waves' parameter objects put first.
inline constexpr std::string_view kEnabledKey = "enabled";

template <typename Parameters>
struct NumberField {
  std::string_view key;
  double Parameters::*member;
  Range range;
  std::string_view description = "";  ///< one line, for the schema and the docs
  /// to_json leaves the key out when the value is 0 (a key added later, so that the tables
  /// written before it keep their bytes).
  bool omitted_when_zero = false;
};

template <typename Parameters>
struct IntegerField {
  std::string_view key;
  int Parameters::*member;
  IntegerRange range;
  std::string_view description = "";  ///< one line, for the schema and the docs
};

/// "json_path/key", the pointer of a key in messages.
inline std::string FieldPath(const std::string& json_path, std::string_view key) {
  return json_path + "/" + std::string(key);
}

/// The keys of a table, in its order.
template <typename Field, std::size_t N>
constexpr std::array<std::string_view, N> KeysOf(const std::array<Field, N>& fields) {
  std::array<std::string_view, N> keys;
  for (std::size_t i = 0; i < N; ++i) keys[i] = fields[i].key;
  return keys;
}

/// The key lists one after the other, e.g. JoinKeys(std::array{kEnabledKey}, KeysOf(kFields)).
template <std::size_t... N>
constexpr std::array<std::string_view, (N + ...)> JoinKeys(
    const std::array<std::string_view, N>&... lists) {
  std::array<std::string_view, (N + ...)> keys;
  std::size_t k = 0;
  ((std::copy(lists.begin(), lists.end(), keys.begin() + k), k += N), ...);
  return keys;
}

/// The fields as common/input_keys.h lists keys, appended to *keys, each default the member of
/// `defaults` (Parameters{}: the struct's in-class default is the one the parser keeps).
template <typename Parameters, std::size_t N>
void AppendInputKeys(const std::array<NumberField<Parameters>, N>& fields,
                     const Parameters& defaults, std::vector<InputKey>* keys) {
  for (const NumberField<Parameters>& field : fields) {
    keys->push_back(
        input::Number(field.key, field.range, defaults.*field.member, field.description));
  }
}
template <typename Parameters, std::size_t N>
void AppendInputKeys(const std::array<IntegerField<Parameters>, N>& fields,
                     const Parameters& defaults, std::vector<InputKey>* keys) {
  for (const IntegerField<Parameters>& field : fields) {
    keys->push_back(input::Integer(field.key, field.range,
                                   static_cast<double>(defaults.*field.member), field.description));
  }
}

/// The table of a disturbance's parameters: "enabled" (`meaning` says what it switches on) and
/// then the keys AppendInputKeys adds, in the reader's order.
inline InputObject EnabledInputObject(std::string_view id, std::string_view description,
                                      bool enabled, std::string_view meaning) {
  return {id, description, {input::Boolean("enabled", enabled ? "true" : "false", meaning)}};
}

/// Each field's key present in `in` replaces its member of *p, after checking its bound.
template <typename Parameters, std::size_t N>
void ReadNumbers(const JsonReader& in, const std::array<NumberField<Parameters>, N>& fields,
                 Parameters* p) {
  for (const NumberField<Parameters>& field : fields) {
    p->*field.member = in.Number(field.key, p->*field.member, field.range);
  }
}
template <typename Parameters, std::size_t N>
void ReadIntegers(const JsonReader& in, const std::array<IntegerField<Parameters>, N>& fields,
                  Parameters* p) {
  for (const IntegerField<Parameters>& field : fields) {
    p->*field.member = static_cast<int>(in.Integer(field.key, p->*field.member, field.range));
  }
}

/// Every field of `p` written to the object j, in the table's order.
template <typename Parameters, std::size_t N>
void WriteNumbers(const std::array<NumberField<Parameters>, N>& fields, const Parameters& p,
                  nlohmann::json& j) {
  for (const NumberField<Parameters>& field : fields) {
    if (field.omitted_when_zero && p.*field.member == 0.0) continue;
    j[field.key] = p.*field.member;
  }
}
template <typename Parameters, std::size_t N>
void WriteIntegers(const std::array<IntegerField<Parameters>, N>& fields, const Parameters& p,
                   nlohmann::json& j) {
  for (const IntegerField<Parameters>& field : fields) j[field.key] = p.*field.member;
}

/// Throws InputError "source: json_path/key: VALUE: expected BOUND" for the first field of `p`
/// outside its bound, as the parser would.
template <typename Parameters, std::size_t N>
void CheckNumbers(const std::array<NumberField<Parameters>, N>& fields, const Parameters& p,
                  const std::string& source, const std::string& json_path) {
  for (const NumberField<Parameters>& field : fields) {
    CheckNumber(p.*field.member, field.range, source, FieldPath(json_path, field.key));
  }
}
template <typename Parameters, std::size_t N>
void CheckIntegers(const std::array<IntegerField<Parameters>, N>& fields, const Parameters& p,
                   const std::string& source, const std::string& json_path) {
  for (const IntegerField<Parameters>& field : fields) {
    const int value = p.*field.member;
    if (!field.range.Contains(value)) {
      throw InputError(FormatInputError(source, FieldPath(json_path, field.key),
                                        std::to_string(value), field.range.Describe()));
    }
  }
}

}  // namespace uvms
