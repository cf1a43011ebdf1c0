#pragma once
// The one reader of every JSON input: model, study and tune files, controller parameters,
// integrator and current options, `--set` values and `--state` documents.
//
// A JsonReader is bound to one JSON object, the file it came from, its place in that file (an
// RFC 6901 pointer) and the keys it may hold. Unknown keys are refused when it is made, so a
// misspelt key never falls back silently to its default. Every refusal is one InputError line
//
//   FILE: POINTER: VALUE: expected WHAT
//
// (FormatInputError), with VALUE shown by ShowJson and every number by FormatNumber, and WHAT
// carrying the bound and its unit. Typed reads come in two forms: with a fallback (the key may
// be missing) and without (the key is required).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "common/input_error.h"

namespace uvms {

using Keys = std::span<const std::string_view>;

/// n numbers read at run time, in storage for MaxN (Eigen's MaxRows: a DofVector is
/// VectorUpTo<kMaxDof>); Eigen::Dynamic, the default, holds them on the heap.
template <int MaxN = Eigen::Dynamic>
using VectorUpTo = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;

/// Shortest text that reads back as the same double ("100", "0.1", "1e-06"); NaN and the
/// infinities spelled "nan", "inf", "-inf" (JSON has no literal for them). The one number
/// formatter of every message.
std::string FormatNumber(double value);

/// "a, b, c".
std::string JoinNames(Keys names);

/// A JSON value as a message shows it: numbers by FormatNumber, anything else (null included)
/// dumped and cut to 80 characters.
std::string ShowJson(const nlohmann::json& value);
/// ShowJson(*value), or "missing" for a key that is not there (nullptr): an explicit null in
/// the file reads "null", so that the message says which of the two the file holds.
std::string ShowJson(const nlohmann::json* value);

/// The name among `names` that `wrong` is a near miss of: equal but for case, or at most 2
/// edits away (insertions, deletions, substitutions, swaps of neighbours), and no more than a
/// third of its length, so that a short word is not "corrected" into an unrelated one. The
/// nearest wins, the earlier of equally near ones; empty when none is near.
std::string NearMiss(std::string_view wrong, Keys names);
/// "; did you mean \"NAME\"?" for NearMiss's answer among two names or more, else "": the tail
/// of an "expected one of ..." message.
std::string DidYouMean(std::string_view wrong, Keys names);

/// An interval a number must lie in, with the unit it is read in. The unit is shown in brackets
/// after the bound, e.g. "a finite number >= 0 [s]"; an empty unit shows no brackets.
struct Range {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  std::string_view unit = "";

  static constexpr Range Any(std::string_view unit) { return Range{.unit = unit}; }
  static constexpr Range NonNegative(std::string_view unit) {
    return Range{.lower = 0.0, .unit = unit};
  }
  static constexpr Range Positive(std::string_view unit) {
    return Range{.lower = 0.0, .lower_open = true, .unit = unit};
  }
  static constexpr Range Closed(double lower, double upper, std::string_view unit) {
    return Range{.lower = lower, .upper = upper, .unit = unit};
  }

  /// Finite and inside.
  bool Contains(double x) const;
  /// "a finite number in [0, 1] [s]", "a finite number > 0 [m]", "a finite number [rad]".
  std::string Describe() const;
};

/// An inclusive interval of integers.
struct IntegerRange {
  std::int64_t lower = std::numeric_limits<std::int64_t>::min();
  std::int64_t upper = std::numeric_limits<std::int64_t>::max();
  std::string_view unit = "";
  bool Contains(std::int64_t x) const { return x >= lower && x <= upper; }
  /// "an integer in [1, 100]", "an integer >= 1".
  std::string Describe() const;
};

/// A test's view of every object the readers accept: each JsonReader, once its keys are checked,
/// reports the object, its file and pointer, the keys it allows and the place in the parser's
/// source that made it (`file`:`line`, the call of the constructor, Child, OptionalChild or
/// Element). tests/schemas/ records these to check the published JSON Schemas against the
/// parsers' own key tables. Not installed, it costs one thread-local load per reader.
class JsonReaderObserver {
 public:
  virtual ~JsonReaderObserver() = default;
  virtual void OnReader(const nlohmann::json& node, const std::string& source,
                        const std::string& pointer, Keys allowed, const char* file, int line) = 0;
};

/// Installs `observer` for the calling thread's readers until the scope ends (restoring the one
/// it replaced). Test-only: nothing in the program installs one.
class ScopedJsonReaderObserver {
 public:
  explicit ScopedJsonReaderObserver(JsonReaderObserver* observer);
  ~ScopedJsonReaderObserver();
  ScopedJsonReaderObserver(const ScopedJsonReaderObserver&) = delete;
  ScopedJsonReaderObserver& operator=(const ScopedJsonReaderObserver&) = delete;

 private:
  JsonReaderObserver* previous_;
};

class JsonReader {
 public:
  /// Throws unless `node` is an object whose keys are all in `allowed` ("expected one of the
  /// keys: ...", with DidYouMean for a near miss). `file` and `line` are the caller's, for a
  /// JsonReaderObserver only.
  JsonReader(const nlohmann::json& node, std::string source, std::string pointer, Keys allowed,
             const char* file = __builtin_FILE(), int line = __builtin_LINE());

  const nlohmann::json& node() const { return *node_; }
  const std::string& source() const { return source_; }
  const std::string& pointer() const { return pointer_; }
  /// pointer() + "/" + key, the key escaped as RFC 6901 asks ("~" -> "~0", "/" -> "~1").
  std::string PathOf(std::string_view key) const;

  /// Throws the one-line InputError for `value` at PathOf(key) (or at pointer() for Here).
  [[noreturn]] void Fail(std::string_view key, const nlohmann::json& value,
                         const std::string& expected) const;
  [[noreturn]] void FailHere(const std::string& expected) const;
  /// Fail(key, ...) showing what the file holds at key: its value, "null", or "missing".
  [[noreturn]] void Refuse(std::string_view key, const std::string& expected) const;

  bool Has(std::string_view key) const;
  /// The raw value at key, or nullptr.
  const nlohmann::json* Find(std::string_view key) const;
  /// The raw value at key; refused when missing.
  const nlohmann::json& Required(std::string_view key) const;

  /// The object at key, read with its own allowed keys; refused when missing or not an object.
  JsonReader Child(std::string_view key, Keys allowed, const char* file = __builtin_FILE(),
                   int line = __builtin_LINE()) const;
  /// Child(key, allowed) if present.
  std::optional<JsonReader> OptionalChild(std::string_view key, Keys allowed,
                                          const char* file = __builtin_FILE(),
                                          int line = __builtin_LINE()) const;
  /// The size of the array at key, refused unless an array with min_size..max_size elements.
  std::size_t ArraySize(std::string_view key, std::size_t min_size = 0,
                        std::size_t max_size = std::numeric_limits<std::size_t>::max()) const;
  /// Element `index` of the array at key, itself an object with `allowed` keys.
  JsonReader Element(std::string_view key, std::size_t index, Keys allowed,
                     const char* file = __builtin_FILE(), int line = __builtin_LINE()) const;

  double Number(std::string_view key, const Range& range) const;
  double Number(std::string_view key, double fallback, const Range& range) const;
  std::int64_t Integer(std::string_view key, const IntegerRange& range) const;
  std::int64_t Integer(std::string_view key, std::int64_t fallback,
                       const IntegerRange& range) const;
  bool Boolean(std::string_view key) const;
  bool Boolean(std::string_view key, bool fallback) const;
  std::string String(std::string_view key) const;
  std::string String(std::string_view key, const std::string& fallback) const;
  /// A string among `choices` ("expected one of: a, b", with DidYouMean for a near miss).
  std::string Enum(std::string_view key, Keys choices) const;
  std::string Enum(std::string_view key, const std::string& fallback, Keys choices) const;

  /// An array of exactly N numbers, entry i in ranges[i].
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(std::string_view key,
                                     const std::array<Range, N>& ranges) const {
    const nlohmann::json& value = Required(key);
    CheckArray(key, value, N);
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = CheckedElement(key, value, i, ranges[i]);
    return out;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(std::string_view key, const Range& range) const {
    std::array<Range, N> ranges;
    ranges.fill(range);
    return Vector<N>(key, ranges);
  }
  template <int N, typename R>
  Eigen::Matrix<double, N, 1> Vector(std::string_view key,
                                     const Eigen::Matrix<double, N, 1>& fallback,
                                     const R& range) const {
    return Has(key) ? Vector<N>(key, range) : fallback;
  }

  /// One number standing for all N entries, or an array of exactly N numbers, all in range.
  template <int N>
  Eigen::Matrix<double, N, 1> OneOrN(std::string_view key, const Range& range,
                                     std::string_view order = "") const {
    const nlohmann::json& value = Required(key);
    if (value.is_number()) {
      return Eigen::Matrix<double, N, 1>::Constant(CheckedNumber(key, value, range));
    }
    CheckArray(key, value, N, order, /*one_allowed=*/true, range);
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = CheckedElement(key, value, i, range);
    return out;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> OneOrN(std::string_view key,
                                     const Eigen::Matrix<double, N, 1>& fallback,
                                     const Range& range, std::string_view order = "") const {
    return Has(key) ? OneOrN<N>(key, range, order) : fallback;
  }

  /// Runtime-sized forms of Vector and OneOrN for n <= MaxN entries (per-DOF values of a
  /// 6 + n plant, the n joints of an arm): the message names n as the expected length. The
  /// fallback form returns the fallback's type (a DofVector for a DofVector); the others a
  /// VectorUpTo<MaxN>, on the heap unless MaxN is given.
  template <int MaxN = Eigen::Dynamic>
  VectorUpTo<MaxN> Vector(std::string_view key, int n, const Range& range,
                          std::string_view order = "") const {
    const nlohmann::json& value = Required(key);
    CheckArray(key, value, n, order, /*one_allowed=*/false, range);
    VectorUpTo<MaxN> out(n);
    for (int i = 0; i < n; ++i) out[i] = CheckedElement(key, value, i, range);
    return out;
  }
  template <int MaxN = Eigen::Dynamic>
  VectorUpTo<MaxN> OneOrN(std::string_view key, int n, const Range& range,
                          std::string_view order = "") const {
    const nlohmann::json& value = Required(key);
    if (value.is_number()) {
      return VectorUpTo<MaxN>::Constant(n, CheckedNumber(key, value, range));
    }
    CheckArray(key, value, n, order, /*one_allowed=*/true, range);
    VectorUpTo<MaxN> out(n);
    for (int i = 0; i < n; ++i) out[i] = CheckedElement(key, value, i, range);
    return out;
  }
  template <int MaxN>
  VectorUpTo<MaxN> OneOrN(std::string_view key, int n, const VectorUpTo<MaxN>& fallback,
                          const Range& range, std::string_view order = "") const {
    return Has(key) ? OneOrN<MaxN>(key, n, range, order) : fallback;
  }

  /// The checks behind Number and Vector, for a value the caller already holds: `value` must be
  /// a number (not a boolean) inside range; refused at PathOf(key).
  double CheckedNumber(std::string_view key, const nlohmann::json& value, const Range& range) const;

 private:
  // Refuses `value` unless it is an array of n entries. The message says "an array of n
  // numbers" (or, with one_allowed, "one number or an array of n numbers") with the order and
  // the range's description.
  void CheckArray(std::string_view key, const nlohmann::json& value, int n,
                  std::string_view order = "", bool one_allowed = false,
                  const Range& range = Range{}) const;
  double CheckedElement(std::string_view key, const nlohmann::json& array, int index,
                        const Range& range) const;

  const nlohmann::json* node_;
  std::string source_;
  std::string pointer_;
};

/// The deepest nesting of arrays and objects any JSON input may have. The deepest input the
/// project ships nests 6 levels (a model's inertia matrix: the numbers of
/// /links/0/inertia/value/0 sit in 6 arrays and objects; a study, a tune file or a checkpoint
/// line holds at most 5), so 64 leaves every legitimate input ten times the room it needs. A
/// deeper document is refused before it is built: nlohmann's parser is iterative, but copying,
/// comparing and dumping a json recurse once per level, and 100,000 nested arrays overflow the
/// stack. 64 levels of those frames are a few kilobytes, safe on any thread's stack, under the
/// sanitizers too.
inline constexpr int kMaxJsonDepth = 64;

/// The deepest nesting of arrays and objects in `text` (0 for a scalar), found without building
/// a document: brackets count outside strings only. For a caller that must stay clear of deep
/// documents itself (the fuzzers' structure-aware mutator).
int JsonNestingDepth(std::string_view text);

/// Reads and parses one JSON file. Refuses an unreadable file ("FILE: /: unreadable (REASON):
/// expected `what`", REASON the system's, e.g. "No such file or directory", "Is a directory")
/// and malformed JSON with its line and column ("FILE: /: not JSON at line L, column
/// C: expected valid JSON (REASON)", columns in bytes), numbers out of double range included
/// (placed at their first character). A document nested deeper than kMaxJsonDepth is refused
/// ("FILE: /: 100000 levels of nested arrays/objects (level 65 at line L, column C): expected
/// at most 64 levels of nested arrays/objects").
nlohmann::json ReadJsonFile(const std::string& path, std::string_view what);

/// Parses JSON text given on the command line or in a string (`--set`, `--state`); `source`
/// names it in messages, which give only the column ("not JSON at column C") unless the text
/// spans lines.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);

/// ParseJsonText for a reader that handles text which is not JSON itself (a checkpoint's torn
/// last line): such text gives a discarded value (is_discarded()) instead of a refusal. Nesting
/// deeper than kMaxJsonDepth is still refused, as InputError.
nlohmann::json ParseJsonTextOrDiscarded(std::string_view text, const std::string& source);

/// Checks a value built in code against a range, with the same message as a JSON read:
/// "SOURCE: POINTER: VALUE: expected RANGE".
void CheckNumber(double value, const Range& range, const std::string& source,
                 const std::string& pointer);

}  // namespace uvms
