#pragma once
// Reading a study or tune file with every refusal naming the file, the JSON path, the value and
// the bound (exit code 2 at the command line).

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "plant/types.h"

namespace uvms {

class JsonInput {
 public:
  explicit JsonInput(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void Fail(const std::string& path, const nlohmann::json& value,
                         const std::string& expected) const;

  /// Throws unless `node` is an object whose keys are all in `known`.
  void Object(const nlohmann::json& node, const std::string& path,
              std::initializer_list<const char*> known) const;

  /// `node[key]` if present, else `fallback`, checked to be a finite number in [lower, upper].
  double Number(const nlohmann::json& node, const std::string& path, const char* key,
                double fallback, double lower, double upper) const;
  /// The same for integers.
  std::int64_t Integer(const nlohmann::json& node, const std::string& path, const char* key,
                       std::int64_t fallback, std::int64_t lower, std::int64_t upper) const;
  bool Boolean(const nlohmann::json& node, const std::string& path, const char* key,
               bool fallback) const;
  std::string String(const nlohmann::json& node, const std::string& path, const char* key,
                     const std::string& fallback) const;
  /// One of `choices`.
  std::string Choice(const nlohmann::json& node, const std::string& path, const char* key,
                     const std::string& fallback, std::initializer_list<const char*> choices) const;
  /// An array of 8 numbers in [lower, upper], or a scalar standing for all 8.
  Vector8 Vector8Or(const nlohmann::json& node, const std::string& path, const char* key,
                    const Vector8& fallback, double lower, double upper) const;

 private:
  std::string source_;
};

/// A number, or null where it is NaN or infinite (JSON has no such numbers): how every result
/// table writes a metric that could not be computed.
nlohmann::json FiniteOrNull(double x);

/// The 8 entries of v as a JSON array.
nlohmann::json ToJsonArray(const Vector8& v);

/// "/a/b" + "c" -> "/a/b/c".
inline std::string JoinPath(const std::string& path, const std::string& key) {
  return path + "/" + key;
}

}  // namespace uvms
