#include "common/json_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace uvms {
namespace {

using nlohmann::json;

constexpr std::size_t kShownLength = 80;

// RFC 6901: a key holding '~' or '/' is escaped so that the pointer names it unambiguously.
std::string EscapePointerToken(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// Where json::parse stopped, and why. json::parse throws out_of_range.406 for a number that
// overflows a double without saying where it is (only parse_error carries a byte offset), so a
// failed parse is run again through this SAX handler, whose parse_error receives the offset of
// every error kind alike.
class ErrorLocator : public json::json_sax_t {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    found_ = true;
    // A syntax error's position is the 1-based offset of the offending character, which is the
    // last one read. An overflowing number is reported after its last digit; pointing at its
    // first digit instead names the token the reader has to fix.
    offset_ = position == 0 ? 0 : position - 1;
    if (ex.id == 406) offset_ = position >= last_token.size() ? position - last_token.size() : 0;
    reason_ = ex.what();
    return false;
  }

  bool found() const { return found_; }
  std::size_t offset() const { return offset_; }
  const std::string& reason() const { return reason_; }

 private:
  bool found_ = false;
  std::size_t offset_ = 0;
  std::string reason_;
};

// The library's message without its "[json.exception.parse_error.101] " tag and without its
// own "parse error at line L, column C: " lead, which would repeat the place we already name.
std::string ShortReason(std::string reason) {
  if (!reason.empty() && reason.front() == '[') {
    const std::size_t close = reason.find("] ");
    if (close != std::string::npos) reason.erase(0, close + 2);
  }
  if (reason.starts_with("parse error")) {
    const std::size_t colon = reason.find(": ");
    if (colon != std::string::npos) reason.erase(0, colon + 2);
  }
  return reason;
}

// "line L, column C" of byte `offset` of `text` (1-based, columns in bytes), or only "column C"
// when `with_line` is false.
std::string PlaceOf(std::string_view text, std::size_t offset, bool with_line) {
  offset = std::min(offset, text.size());
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
  const std::size_t line_start = offset == 0 ? 0 : text.rfind('\n', offset - 1);
  const std::size_t column =
      line_start == std::string_view::npos || offset == 0 ? offset + 1 : offset - line_start;
  return with_line ? "line " + std::to_string(line) + ", column " + std::to_string(column)
                   : "column " + std::to_string(column);
}

// How deep `text` nests, in one pass over its bytes: brackets count outside strings only, a
// string runs to its first unescaped quote. `first_too_deep` is the offset of the bracket that
// opens level kMaxJsonDepth + 1, npos when none does.
struct Nesting {
  int deepest = 0;
  std::size_t first_too_deep = std::string_view::npos;
};

Nesting ScanNesting(std::string_view text) {
  Nesting out;
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      ++depth;
      if (depth > kMaxJsonDepth && out.first_too_deep == std::string_view::npos) {
        out.first_too_deep = i;
      }
      out.deepest = std::max(out.deepest, depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return out;
}

// Refuses text whose arrays and objects nest deeper than kMaxJsonDepth, before any json is
// built from it, naming the deepest level and the place where the limit was first passed: the
// character a reader has to look at.
void CheckDepth(std::string_view text, const std::string& source, bool with_line) {
  const Nesting nesting = ScanNesting(text);
  if (nesting.first_too_deep == std::string_view::npos) return;
  throw InputError(FormatInputError(
      source, "",
      std::to_string(nesting.deepest) + " levels of nested arrays/objects (level " +
          std::to_string(kMaxJsonDepth + 1) + " at " +
          PlaceOf(text, nesting.first_too_deep, with_line) + ")",
      "at most " + std::to_string(kMaxJsonDepth) + " levels of nested arrays/objects"));
}

// Parses `text`, refusing nesting deeper than kMaxJsonDepth and malformed JSON with one
// InputError naming the place (PlaceOf).
json Parse(const std::string& text, const std::string& source, bool with_line) {
  CheckDepth(text, source, with_line);
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    // Falls through to locate the error below, outside the handler.
  }
  ErrorLocator locator;
  json::sax_parse(text, &locator);
  if (!locator.found()) {
    // json::parse refused what its own SAX pass accepts: never seen, but the refusal stands.
    throw InputError(FormatInputError(source, "", "not JSON", "valid JSON"));
  }
  const std::string place = PlaceOf(text, locator.offset(), with_line);
  throw InputError(FormatInputError(source, "", "not JSON at " + place,
                                    "valid JSON (" + ShortReason(locator.reason()) + ")"));
}

}  // namespace

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // The shortest form that reads back exactly: 0.1 stays "0.1" where printf's %g would need 17
  // digits to be exact and 6 digits to be short.
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string JoinNames(Keys names) {
  std::string out;
  for (const std::string_view name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::string ShowJson(const json& value) {
  // An integer keeps its exact decimal text (a double would round it past 2^53 and write
  // 1000000 as "1e+06"); a float is shown as the reader compares it.
  if (value.is_number_float()) return FormatNumber(value.get<double>());
  std::string shown = value.dump();
  if (shown.size() > kShownLength) shown = shown.substr(0, kShownLength - 3) + "...";
  return shown;
}

std::string ShowJson(const json* value) { return value == nullptr ? "missing" : ShowJson(*value); }

namespace {

// Edit distance with adjacent swaps (optimal string alignment), so that "druation" is one edit
// from "duration" as a typist sees it.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

bool EqualIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::string NearMiss(std::string_view wrong, Keys names) {
  // Two edits at most, and at most a third of the word: "rk5" -> "rk4", never "x" -> "a"; a word
  // of one or two letters is only matched ignoring case.
  const std::size_t allowed = std::min<std::size_t>(2, wrong.size() / 3);
  std::string_view best;
  std::size_t best_distance = allowed + 1;
  for (const std::string_view name : names) {
    if (name == wrong) continue;
    const std::size_t distance = EqualIgnoringCase(name, wrong) ? 0 : EditDistance(wrong, name);
    if (distance < best_distance) {
      best = name;
      best_distance = distance;
    }
  }
  return std::string(best);
}

std::string DidYouMean(std::string_view wrong, Keys names) {
  // With one name to choose from, the list already is the suggestion.
  if (names.size() < 2) return "";
  const std::string near = NearMiss(wrong, names);
  return near.empty() ? "" : "; did you mean \"" + near + "\"?";
}

bool Range::Contains(double x) const {
  return std::isfinite(x) && (lower_open ? x > lower : x >= lower) &&
         (upper_open ? x < upper : x <= upper);
}

std::string Range::Describe() const {
  std::string out = "a finite number";
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (has_lower && has_upper) {
    out += std::string(" in ") + (lower_open ? "(" : "[") + FormatNumber(lower) + ", " +
           FormatNumber(upper) + (upper_open ? ")" : "]");
  } else if (has_lower) {
    out += (lower_open ? " > " : " >= ") + FormatNumber(lower);
  } else if (has_upper) {
    out += (upper_open ? " < " : " <= ") + FormatNumber(upper);
  }
  if (!unit.empty()) out += " [" + std::string(unit) + "]";
  return out;
}

std::string IntegerRange::Describe() const {
  std::string out = "an integer";
  const bool has_lower = lower != std::numeric_limits<std::int64_t>::min();
  const bool has_upper = upper != std::numeric_limits<std::int64_t>::max();
  if (has_lower && has_upper) {
    out += " in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
  } else if (has_lower) {
    out += " >= " + std::to_string(lower);
  } else if (has_upper) {
    out += " <= " + std::to_string(upper);
  }
  if (!unit.empty()) out += " [" + std::string(unit) + "]";
  return out;
}

namespace {

// The calling thread's JsonReaderObserver, if a test installed one.
thread_local JsonReaderObserver* reader_observer = nullptr;

}  // namespace

ScopedJsonReaderObserver::ScopedJsonReaderObserver(JsonReaderObserver* observer)
    : previous_(reader_observer) {
  reader_observer = observer;
}

ScopedJsonReaderObserver::~ScopedJsonReaderObserver() { reader_observer = previous_; }

JsonReader::JsonReader(const json& node, std::string source, std::string pointer, Keys allowed,
                       const char* file, int line)
    : node_(&node), source_(std::move(source)), pointer_(std::move(pointer)) {
  if (!node.is_object()) FailHere("an object");
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
      Fail(it.key(), it.value(),
           allowed.empty()
               ? "no keys"
               : "one of the keys: " + JoinNames(allowed) + DidYouMean(it.key(), allowed));
    }
  }
  if (reader_observer != nullptr) {
    reader_observer->OnReader(node, source_, pointer_, allowed, file, line);
  }
}

std::string JsonReader::PathOf(std::string_view key) const {
  return pointer_ + "/" + EscapePointerToken(key);
}

void JsonReader::Fail(std::string_view key, const json& value, const std::string& expected) const {
  throw InputError(FormatInputError(source_, PathOf(key), ShowJson(value), expected));
}

void JsonReader::FailHere(const std::string& expected) const {
  throw InputError(FormatInputError(source_, pointer_, ShowJson(*node_), expected));
}

void JsonReader::Refuse(std::string_view key, const std::string& expected) const {
  throw InputError(FormatInputError(source_, PathOf(key), ShowJson(Find(key)), expected));
}

bool JsonReader::Has(std::string_view key) const { return Find(key) != nullptr; }

const json* JsonReader::Find(std::string_view key) const {
  const auto it = node_->find(key);
  return it == node_->end() ? nullptr : &*it;
}

const json& JsonReader::Required(std::string_view key) const {
  const json* value = Find(key);
  if (value == nullptr) Refuse(key, "a value (the key is required)");
  return *value;
}

JsonReader JsonReader::Child(std::string_view key, Keys allowed, const char* file, int line) const {
  return JsonReader(Required(key), source_, PathOf(key), allowed, file, line);
}

std::optional<JsonReader> JsonReader::OptionalChild(std::string_view key, Keys allowed,
                                                    const char* file, int line) const {
  if (!Has(key)) return std::nullopt;
  return Child(key, allowed, file, line);
}

std::size_t JsonReader::ArraySize(std::string_view key, std::size_t min_size,
                                  std::size_t max_size) const {
  const json& value = Required(key);
  if (value.is_array() && value.size() >= min_size && value.size() <= max_size) {
    return value.size();
  }
  const bool bounded_above = max_size != std::numeric_limits<std::size_t>::max();
  std::string expected = "an array";
  if (min_size == max_size) {
    expected += " of " + std::to_string(min_size) + " elements";
  } else if (!bounded_above && min_size > 0) {
    expected += " of at least " + std::to_string(min_size) + " elements";
  } else if (bounded_above) {
    expected += " of " + std::to_string(min_size) + " to " + std::to_string(max_size) + " elements";
  }
  Fail(key, value, expected);
}

JsonReader JsonReader::Element(std::string_view key, std::size_t index, Keys allowed,
                               const char* file, int line) const {
  const json& value = Required(key);
  if (!value.is_array() || index >= value.size()) {
    Fail(key, value, "an array of at least " + std::to_string(index + 1) + " elements");
  }
  return JsonReader(value[index], source_, PathOf(key) + "/" + std::to_string(index), allowed, file,
                    line);
}

double JsonReader::Number(std::string_view key, const Range& range) const {
  return CheckedNumber(key, Required(key), range);
}

double JsonReader::Number(std::string_view key, double fallback, const Range& range) const {
  const json* value = Find(key);
  return value == nullptr ? fallback : CheckedNumber(key, *value, range);
}

std::int64_t JsonReader::Integer(std::string_view key, const IntegerRange& range) const {
  const json& value = Required(key);
  // An unsigned value above INT64_MAX is an integer, just not one we can hold: refused with the
  // same message as any other out-of-range integer.
  const bool fits = value.is_number_integer() &&
                    (!value.is_number_unsigned() ||
                     value.get<std::uint64_t>() <=
                         static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
  if (!fits || !range.Contains(value.get<std::int64_t>())) Fail(key, value, range.Describe());
  return value.get<std::int64_t>();
}

std::int64_t JsonReader::Integer(std::string_view key, std::int64_t fallback,
                                 const IntegerRange& range) const {
  return Has(key) ? Integer(key, range) : fallback;
}

bool JsonReader::Boolean(std::string_view key) const {
  const json& value = Required(key);
  if (!value.is_boolean()) Fail(key, value, "true or false");
  return value.get<bool>();
}

bool JsonReader::Boolean(std::string_view key, bool fallback) const {
  return Has(key) ? Boolean(key) : fallback;
}

std::string JsonReader::String(std::string_view key) const {
  const json& value = Required(key);
  if (!value.is_string()) Fail(key, value, "a string");
  return value.get<std::string>();
}

std::string JsonReader::String(std::string_view key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::string JsonReader::Enum(std::string_view key, Keys choices) const {
  const json& value = Required(key);
  if (!value.is_string()) Fail(key, value, "one of: " + JoinNames(choices));
  const std::string& name = value.get_ref<const std::string&>();
  if (std::find(choices.begin(), choices.end(), name) == choices.end()) {
    Fail(key, value, "one of: " + JoinNames(choices) + DidYouMean(name, choices));
  }
  return value.get<std::string>();
}

std::string JsonReader::Enum(std::string_view key, const std::string& fallback,
                             Keys choices) const {
  return Has(key) ? Enum(key, choices) : fallback;
}

double JsonReader::CheckedNumber(std::string_view key, const json& value,
                                 const Range& range) const {
  // is_number() is false for a boolean, which get<double>() would otherwise turn into 0 or 1.
  if (!value.is_number() || !range.Contains(value.get<double>())) {
    Fail(key, value, range.Describe());
  }
  return value.get<double>();
}

void JsonReader::CheckArray(std::string_view key, const json& value, int n, std::string_view order,
                            bool one_allowed, const Range& range) const {
  if (value.is_array() && value.size() == static_cast<std::size_t>(n)) return;
  std::string expected = one_allowed ? "one number or an array of " : "an array of ";
  expected += std::to_string(n) + " numbers";
  if (!order.empty()) expected += " ordered like " + std::string(order);
  expected += ", each " + range.Describe();
  Fail(key, value, expected);
}

double JsonReader::CheckedElement(std::string_view key, const json& array, int index,
                                  const Range& range) const {
  const json& element = array[static_cast<std::size_t>(index)];
  if (!element.is_number() || !range.Contains(element.get<double>())) {
    throw InputError(FormatInputError(source_, PathOf(key) + "/" + std::to_string(index),
                                      ShowJson(element), range.Describe()));
  }
  return element.get<double>();
}

json ReadJsonFile(const std::string& path, std::string_view what) {
  const auto unreadable = [&](int error) {
    return InputError(FormatInputError(
        path, "", "unreadable (" + std::string(std::strerror(error)) + ")", std::string(what)));
  };
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) throw unreadable(errno);
  // A directory opens on Linux and fails only at its first read; naming it is clearer.
  struct stat status {};
  if (fstat(fileno(file.get()), &status) == 0 && S_ISDIR(status.st_mode)) throw unreadable(EISDIR);
  std::string text;
  std::array<char, 65536> buffer;
  while (const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get())) {
    text.append(buffer.data(), n);
  }
  if (std::ferror(file.get())) throw unreadable(errno);
  return Parse(text, path, /*with_line=*/true);
}

json ParseJsonText(const std::string& text, const std::string& source) {
  // A one-line text (the usual `--set` value) needs only the column.
  return Parse(text, source, /*with_line=*/text.find('\n') != std::string::npos);
}

int JsonNestingDepth(std::string_view text) { return ScanNesting(text).deepest; }

json ParseJsonTextOrDiscarded(std::string_view text, const std::string& source) {
  CheckDepth(text, source, /*with_line=*/text.find('\n') != std::string_view::npos);
  return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

void CheckNumber(double value, const Range& range, const std::string& source,
                 const std::string& pointer) {
  if (!range.Contains(value)) {
    throw InputError(FormatInputError(source, pointer, FormatNumber(value), range.Describe()));
  }
}

}  // namespace uvms
