// The one JSON reader: every read kind accepts its good value and refuses a bad one with the
// exact one-line message "FILE: POINTER: VALUE: expected WHAT", so that a changed message fails
// here before it reaches a user.

#include "common/json_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "common/input_error.h"
#include "plant/types.h"

namespace uvms {
namespace json_reader_test {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 3> kAbc = {"a", "b", "c"};
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the InputError `read` throws, or "no error" so that a read that should have
// been refused fails the comparison with a readable diff.
std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A reader over `doc` taking any of `keys`; `doc` must outlive it.
JsonReader Reader(const json& doc, Keys keys) { return JsonReader(doc, "f.json", "", keys); }

// A file under the test's temporary directory holding `text`; its path goes into messages.
std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(FormatNumberTest, ShortestRoundTripText) {
  EXPECT_EQ(FormatNumber(100.0), "100");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1e-6), "1e-06");
  EXPECT_EQ(FormatNumber(-2.5), "-2.5");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(1e6), "1e+06");
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
}

TEST(FormatNumberTest, NonFiniteSpelledOut) {
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatNumber(kInf), "inf");
  EXPECT_EQ(FormatNumber(-kInf), "-inf");
}

TEST(JoinNamesTest, CommaSeparated) {
  EXPECT_EQ(JoinNames(kAbc), "a, b, c");
  EXPECT_EQ(JoinNames(Keys{}), "");
}

TEST(ShowJsonTest, ScalarsAsTheReaderSeesThem) {
  // An explicit null is "null"; only a key that is not there is "missing".
  EXPECT_EQ(ShowJson(json()), "null");
  EXPECT_EQ(ShowJson(static_cast<const json*>(nullptr)), "missing");
  const json three = 3;
  EXPECT_EQ(ShowJson(&three), "3");
  EXPECT_EQ(ShowJson(json(3)), "3");
  EXPECT_EQ(ShowJson(json(-3)), "-3");
  EXPECT_EQ(ShowJson(json(2.5)), "2.5");
  EXPECT_EQ(ShowJson(json(1e-6)), "1e-06");
  // An integer keeps its exact decimal text, even past 2^53 and where a double would go
  // scientific.
  EXPECT_EQ(ShowJson(json(1000000)), "1000000");
  EXPECT_EQ(ShowJson(json::parse("9007199254740993")), "9007199254740993");
  EXPECT_EQ(ShowJson(json::parse("18446744073709551615")), "18446744073709551615");
  EXPECT_EQ(ShowJson(json(true)), "true");
  EXPECT_EQ(ShowJson(json("abc")), "\"abc\"");
  EXPECT_EQ(ShowJson(json::parse(R"({"a": [1, 2]})")), R"({"a":[1,2]})");
}

TEST(ShowJsonTest, CutsLongValuesToEightyCharacters) {
  const std::string eighty(78, 'x');  // dumped with its two quotes: exactly 80 characters
  EXPECT_EQ(ShowJson(json(eighty)), "\"" + eighty + "\"");
  const std::string eighty_one(79, 'x');
  const std::string shown = ShowJson(json(eighty_one));
  EXPECT_EQ(shown, "\"" + std::string(76, 'x') + "...");
  EXPECT_EQ(shown.size(), 80u);
}

TEST(RangeTest, DescribeEveryForm) {
  EXPECT_EQ(Range{}.Describe(), "a finite number");
  EXPECT_EQ(Range::Any("rad").Describe(), "a finite number [rad]");
  EXPECT_EQ(Range::NonNegative("s").Describe(), "a finite number >= 0 [s]");
  EXPECT_EQ(Range::Positive("m").Describe(), "a finite number > 0 [m]");
  EXPECT_EQ(Range::Closed(0.0, 1.0, "").Describe(), "a finite number in [0, 1]");
  EXPECT_EQ(Range::Closed(-0.5, 1e6, "N").Describe(), "a finite number in [-0.5, 1e+06] [N]");
  EXPECT_EQ((Range{.lower = 0, .upper = 1, .lower_open = true, .upper_open = true}.Describe()),
            "a finite number in (0, 1)");
  EXPECT_EQ((Range{.lower = 0, .upper = 1, .upper_open = true, .unit = "s"}.Describe()),
            "a finite number in [0, 1) [s]");
  EXPECT_EQ((Range{.lower = 0, .upper = 1, .lower_open = true}.Describe()),
            "a finite number in (0, 1]");
  EXPECT_EQ((Range{.upper = 5}.Describe()), "a finite number <= 5");
  EXPECT_EQ((Range{.upper = 5, .upper_open = true, .unit = "m/s"}.Describe()),
            "a finite number < 5 [m/s]");
}

TEST(RangeTest, ContainsHonoursOpenEndsAndRefusesNonFinite) {
  EXPECT_TRUE(Range::NonNegative("").Contains(0.0));
  EXPECT_FALSE(Range::Positive("").Contains(0.0));
  EXPECT_TRUE(Range::Positive("").Contains(1e-300));
  EXPECT_TRUE(Range::Closed(0, 1, "").Contains(1.0));
  EXPECT_FALSE((Range{.lower = 0, .upper = 1, .upper_open = true}.Contains(1.0)));
  EXPECT_FALSE(Range::Closed(0, 1, "").Contains(1.0000000000000002));
  EXPECT_FALSE(Range{}.Contains(std::nan("")));
  EXPECT_FALSE(Range{}.Contains(kInf));
  EXPECT_FALSE(Range{}.Contains(-kInf));
}

TEST(IntegerRangeTest, DescribeEveryForm) {
  EXPECT_EQ(IntegerRange{}.Describe(), "an integer");
  EXPECT_EQ((IntegerRange{.lower = 1, .upper = 100}.Describe()), "an integer in [1, 100]");
  EXPECT_EQ((IntegerRange{.lower = 1}.Describe()), "an integer >= 1");
  EXPECT_EQ((IntegerRange{.upper = -2}.Describe()), "an integer <= -2");
  EXPECT_EQ((IntegerRange{.lower = 0, .unit = "steps"}.Describe()), "an integer >= 0 [steps]");
  EXPECT_EQ((IntegerRange{.unit = "trials"}.Describe()), "an integer [trials]");
}

TEST(JsonReaderTest, RefusesANonObject) {
  const json doc = json::parse("[1, 2]");
  EXPECT_EQ(ErrorOf([&] { Reader(doc, kAbc); }), "f.json: /: [1,2]: expected an object");
  const json text = "x";
  EXPECT_EQ(ErrorOf([&] { JsonReader(text, "g.json", "/outer/0", kAbc); }),
            "g.json: /outer/0: \"x\": expected an object");
}

TEST(JsonReaderTest, RefusesAnUnknownKeyWithTheKnownOnes) {
  const json doc = json::parse(R"({"a": 1, "x": [3]})");
  EXPECT_EQ(ErrorOf([&] { Reader(doc, kAbc); }),
            "f.json: /x: [3]: expected one of the keys: a, b, c");
  EXPECT_EQ(ErrorOf([&] { JsonReader(doc, "f.json", "/p", kAbc); }),
            "f.json: /p/x: [3]: expected one of the keys: a, b, c");
  EXPECT_EQ(ErrorOf([&] { Reader(doc, Keys{}); }), "f.json: /a: 1: expected no keys");
  const json empty = json::object();
  EXPECT_EQ(ErrorOf([&] { Reader(empty, Keys{}); }), "no error");
}

TEST(JsonReaderTest, UnknownKeyNearAKnownOneGetsASuggestion) {
  constexpr std::array<std::string_view, 3> kKeys = {"duration_s", "control_rate_hz", "seed"};
  const auto error_for = [&](const char* text) {
    const json doc = json::parse(text);
    return ErrorOf([&] { Reader(doc, kKeys); });
  };
  const std::string keys = "expected one of the keys: duration_s, control_rate_hz, seed";
  EXPECT_EQ(error_for(R"({"duraton_s": 1})"),
            "f.json: /duraton_s: 1: " + keys + "; did you mean \"duration_s\"?");
  EXPECT_EQ(error_for(R"({"Duration_S": 1})"),
            "f.json: /Duration_S: 1: " + keys + "; did you mean \"duration_s\"?");
  // Five edits away: no suggestion (tests/cli pins this message).
  EXPECT_EQ(error_for(R"({"duration_s_typo": 1})"), "f.json: /duration_s_typo: 1: " + keys);
}

TEST(NearMissTest, CaseEditsAndShortWords) {
  constexpr std::array<std::string_view, 4> kNames = {"rk4", "cvode", "helix", "smc_eal"};
  EXPECT_EQ(NearMiss("rk5", kNames), "rk4");
  EXPECT_EQ(NearMiss("CVODE", kNames), "cvode");
  EXPECT_EQ(NearMiss("hleix", kNames), "helix");  // a swap of neighbours is one edit
  EXPECT_EQ(NearMiss("smc_eall", kNames), "smc_eal");
  EXPECT_EQ(NearMiss("smc_e", kNames), "");  // two edits, more than a third of 5 letters
  EXPECT_EQ(NearMiss("xy", kNames), "");
  EXPECT_EQ(NearMiss("x", kAbc), "");  // one letter is matched only ignoring case
  EXPECT_EQ(NearMiss("B", kAbc), "b");
  EXPECT_EQ(NearMiss("euler", kNames), "");
  EXPECT_EQ(NearMiss("rk4", kNames), "");  // a known name is no miss
  EXPECT_EQ(DidYouMean("rk5", kNames), "; did you mean \"rk4\"?");
  EXPECT_EQ(DidYouMean("euler", kNames), "");
  // One name to choose from: the list itself is the suggestion.
  constexpr std::array<std::string_view, 1> kOne = {"uvmsbench.study/1"};
  EXPECT_EQ(DidYouMean("uvmsbench.study/2", kOne), "");
}

TEST(JsonReaderTest, RefuseTellsMissingFromNull) {
  const json doc = json::parse(R"({"a": null, "b": [1]})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_EQ(ErrorOf([&] { r.Refuse("a", "a string"); }), "f.json: /a: null: expected a string");
  EXPECT_EQ(ErrorOf([&] { r.Refuse("b", "a string"); }), "f.json: /b: [1]: expected a string");
  EXPECT_EQ(ErrorOf([&] { r.Refuse("c", "a string"); }), "f.json: /c: missing: expected a string");
  EXPECT_EQ(ErrorOf([&] { r.String("a"); }), "f.json: /a: null: expected a string");
}

TEST(JsonReaderTest, PointerEscapesTildeAndSlash) {
  const json doc = json::parse(R"({"a/b~c": 1})");
  EXPECT_EQ(ErrorOf([&] { Reader(doc, kAbc); }),
            "f.json: /a~1b~0c: 1: expected one of the keys: a, b, c");
}

TEST(JsonReaderTest, AccessorsAndFind) {
  const json doc = json::parse(R"({"a": 1})");
  const JsonReader r = JsonReader(doc, "f.json", "/top", kAbc);
  EXPECT_EQ(&r.node(), &doc);
  EXPECT_EQ(r.source(), "f.json");
  EXPECT_EQ(r.pointer(), "/top");
  EXPECT_EQ(r.PathOf("b"), "/top/b");
  EXPECT_TRUE(r.Has("a"));
  EXPECT_FALSE(r.Has("b"));
  ASSERT_NE(r.Find("a"), nullptr);
  EXPECT_EQ(*r.Find("a"), json(1));
  EXPECT_EQ(r.Find("b"), nullptr);
  EXPECT_EQ(&r.Required("a"), &doc.at("a"));
  EXPECT_EQ(ErrorOf([&] { r.Required("b"); }),
            "f.json: /top/b: missing: expected a value (the key is required)");
  EXPECT_EQ(ErrorOf([&] { r.FailHere("something else"); }),
            "f.json: /top: {\"a\":1}: expected something else");
  EXPECT_EQ(ErrorOf([&] { r.Fail("c", json(2.5), "a smaller value"); }),
            "f.json: /top/c: 2.5: expected a smaller value");
}

TEST(JsonReaderTest, Number) {
  const json doc = json::parse(R"({"a": 2.5, "b": "2.5", "c": true})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_EQ(r.Number("a", Range::Positive("s")), 2.5);
  EXPECT_EQ(r.Number("a", 7.0, Range::Positive("s")), 2.5);
  EXPECT_EQ(ErrorOf([&] { r.Number("b", Range::Any("m")); }),
            "f.json: /b: \"2.5\": expected a finite number [m]");
  // nlohmann would convert true to 1: a boolean is refused as a number.
  EXPECT_EQ(ErrorOf([&] { r.Number("c", Range::Any("")); }),
            "f.json: /c: true: expected a finite number");
  EXPECT_EQ(ErrorOf([&] { r.Number("a", Range::Closed(0, 1, "s")); }),
            "f.json: /a: 2.5: expected a finite number in [0, 1] [s]");
  EXPECT_EQ(ErrorOf([&] { r.Number("a", Range{.upper = 2.5, .upper_open = true}); }),
            "f.json: /a: 2.5: expected a finite number < 2.5");
  EXPECT_EQ(ErrorOf([&] { r.Number("a", Range{.lower = 2.5, .lower_open = true}); }),
            "f.json: /a: 2.5: expected a finite number > 2.5");
  EXPECT_EQ(r.Number("a", Range{.lower = 2.5}), 2.5);
  EXPECT_EQ(ErrorOf([&] { r.Number("x", Range::Any("")); }),
            "f.json: /x: missing: expected a value (the key is required)");
}

TEST(JsonReaderTest, NumberFallbackIsUsedOnlyWhenMissingAndNotChecked) {
  const json doc = json::parse(R"({"a": -1})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_EQ(r.Number("b", -7.0, Range::Positive("")), -7.0);
  EXPECT_EQ(ErrorOf([&] { r.Number("a", 1.0, Range::Positive("kg")); }),
            "f.json: /a: -1: expected a finite number > 0 [kg]");
}

TEST(JsonReaderTest, IntegerIsWholeAndInRange) {
  const json doc =
      json::parse(R"({"a": 7, "b": 3.5, "c": true, "d": 3.0, "e": 18446744073709551615, "f": -4})");
  const std::array<std::string_view, 6> keys = {"a", "b", "c", "d", "e", "f"};
  const JsonReader r = Reader(doc, keys);
  const IntegerRange one_to_ten{.lower = 1, .upper = 10};
  EXPECT_EQ(r.Integer("a", one_to_ten), 7);
  EXPECT_EQ(r.Integer("f", IntegerRange{}), -4);
  EXPECT_EQ(r.Integer("x", 42, one_to_ten), 42);
  EXPECT_EQ(r.Integer("a", 42, one_to_ten), 7);
  EXPECT_EQ(ErrorOf([&] { r.Integer("b", one_to_ten); }),
            "f.json: /b: 3.5: expected an integer in [1, 10]");
  EXPECT_EQ(ErrorOf([&] { r.Integer("c", one_to_ten); }),
            "f.json: /c: true: expected an integer in [1, 10]");
  EXPECT_EQ(ErrorOf([&] { r.Integer("d", IntegerRange{.lower = 1, .unit = "trials"}); }),
            "f.json: /d: 3: expected an integer >= 1 [trials]");
  EXPECT_EQ(ErrorOf([&] { r.Integer("e", IntegerRange{}); }),
            "f.json: /e: 18446744073709551615: expected an integer");
  EXPECT_EQ(ErrorOf([&] { r.Integer("f", IntegerRange{.lower = 0}); }),
            "f.json: /f: -4: expected an integer >= 0");
  EXPECT_EQ(ErrorOf([&] { r.Integer("x", one_to_ten); }),
            "f.json: /x: missing: expected a value (the key is required)");
}

TEST(JsonReaderTest, BooleanAndString) {
  const json doc = json::parse(R"({"a": true, "b": 1, "c": "text"})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_TRUE(r.Boolean("a"));
  EXPECT_FALSE(r.Boolean("x", false));
  EXPECT_EQ(ErrorOf([&] { r.Boolean("b"); }), "f.json: /b: 1: expected true or false");
  EXPECT_EQ(ErrorOf([&] { r.Boolean("c", true); }), "f.json: /c: \"text\": expected true or false");
  EXPECT_EQ(r.String("c"), "text");
  EXPECT_EQ(r.String("x", "dflt"), "dflt");
  EXPECT_EQ(ErrorOf([&] { r.String("a"); }), "f.json: /a: true: expected a string");
  EXPECT_EQ(ErrorOf([&] { r.String("b", "dflt"); }), "f.json: /b: 1: expected a string");
}

TEST(JsonReaderTest, Enum) {
  const json doc = json::parse(R"({"a": "rk4", "b": "euler", "c": 4})");
  const JsonReader r = Reader(doc, kAbc);
  constexpr std::array<std::string_view, 2> kMethods = {"rk4", "cvode"};
  EXPECT_EQ(r.Enum("a", kMethods), "rk4");
  EXPECT_EQ(r.Enum("x", "cvode", kMethods), "cvode");
  EXPECT_EQ(ErrorOf([&] { r.Enum("b", kMethods); }),
            "f.json: /b: \"euler\": expected one of: rk4, cvode");
  EXPECT_EQ(ErrorOf([&] { r.Enum("c", "rk4", kMethods); }),
            "f.json: /c: 4: expected one of: rk4, cvode");
  const json near = json::parse(R"({"a": "rk5", "b": "CVode"})");
  const JsonReader n = Reader(near, kAbc);
  EXPECT_EQ(ErrorOf([&] { n.Enum("a", kMethods); }),
            "f.json: /a: \"rk5\": expected one of: rk4, cvode; did you mean \"rk4\"?");
  EXPECT_EQ(ErrorOf([&] { n.Enum("b", kMethods); }),
            "f.json: /b: \"CVode\": expected one of: rk4, cvode; did you mean \"cvode\"?");
}

TEST(JsonReaderTest, NestedChildAndElementPointers) {
  const json doc = json::parse(R"({"a": {"b": [{"c": 1}, {"c": "x"}, 5]}})");
  constexpr std::array<std::string_view, 1> kA = {"a"};
  constexpr std::array<std::string_view, 1> kB = {"b"};
  constexpr std::array<std::string_view, 1> kC = {"c"};
  const JsonReader top = Reader(doc, kA);
  const JsonReader a = top.Child("a", kB);
  EXPECT_EQ(a.pointer(), "/a");
  EXPECT_EQ(a.Element("b", 0, kC).Number("c", Range{}), 1.0);
  EXPECT_EQ(a.Element("b", 0, kC).pointer(), "/a/b/0");
  EXPECT_EQ(ErrorOf([&] { a.Element("b", 1, kC).Number("c", Range::Any("m")); }),
            "f.json: /a/b/1/c: \"x\": expected a finite number [m]");
  EXPECT_EQ(ErrorOf([&] { a.Element("b", 2, kC); }), "f.json: /a/b/2: 5: expected an object");
  EXPECT_EQ(ErrorOf([&] { a.Element("b", 3, kC); }),
            "f.json: /a/b: [{\"c\":1},{\"c\":\"x\"},5]: expected an array of at least 4 elements");
  EXPECT_EQ(ErrorOf([&] { a.Element("b", 0, kA); }),
            "f.json: /a/b/0/c: 1: expected one of the keys: a");
  EXPECT_EQ(ErrorOf([&] { top.Child("a", kA); }),
            "f.json: /a/b: [{\"c\":1},{\"c\":\"x\"},5]: expected one of the keys: a");
  EXPECT_EQ(ErrorOf([&] { top.Child("z", kA); }),
            "f.json: /z: missing: expected a value (the key is required)");
}

TEST(JsonReaderTest, ChildAndElementRefuseTheWrongKind) {
  const json doc = json::parse(R"({"a": 3, "b": {"c": 1}})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_EQ(ErrorOf([&] { r.Child("a", kAbc); }), "f.json: /a: 3: expected an object");
  EXPECT_EQ(ErrorOf([&] { r.Element("b", 0, kAbc); }),
            "f.json: /b: {\"c\":1}: expected an array of at least 1 elements");
  EXPECT_FALSE(r.OptionalChild("c", kAbc).has_value());
  const std::optional<JsonReader> b = r.OptionalChild("b", kAbc);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->Number("c", Range{}), 1.0);
  EXPECT_EQ(ErrorOf([&] { r.OptionalChild("a", kAbc); }), "f.json: /a: 3: expected an object");
}

TEST(JsonReaderTest, ArraySizeEveryBound) {
  const json doc = json::parse(R"({"a": [1, 2, 3], "b": {"x": 1}})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_EQ(r.ArraySize("a"), 3u);
  EXPECT_EQ(r.ArraySize("a", 3, 3), 3u);
  EXPECT_EQ(r.ArraySize("a", 1, 5), 3u);
  EXPECT_EQ(ErrorOf([&] { r.ArraySize("b"); }), "f.json: /b: {\"x\":1}: expected an array");
  EXPECT_EQ(ErrorOf([&] { r.ArraySize("a", 2, 2); }),
            "f.json: /a: [1,2,3]: expected an array of 2 elements");
  EXPECT_EQ(ErrorOf([&] { r.ArraySize("a", 4); }),
            "f.json: /a: [1,2,3]: expected an array of at least 4 elements");
  EXPECT_EQ(ErrorOf([&] { r.ArraySize("a", 1, 2); }),
            "f.json: /a: [1,2,3]: expected an array of 1 to 2 elements");
  EXPECT_EQ(ErrorOf([&] { r.ArraySize("a", 0, 2); }),
            "f.json: /a: [1,2,3]: expected an array of 0 to 2 elements");
  EXPECT_EQ(ErrorOf([&] { r.ArraySize("c"); }),
            "f.json: /c: missing: expected a value (the key is required)");
}

TEST(JsonReaderTest, VectorOfExactlyN) {
  const json doc = json::parse(R"({"a": [1, -2, 3], "b": [1, 2], "c": [1, true, 3]})");
  const JsonReader r = Reader(doc, kAbc);
  EXPECT_EQ(r.Vector<3>("a", Range{}), Vector3(1, -2, 3));
  EXPECT_EQ(r.Vector<3>("x", Vector3(4, 5, 6), Range{}), Vector3(4, 5, 6));
  const std::array<Range, 3> per_entry = {Range::Any(""), Range::NonNegative("m"), Range::Any("")};
  EXPECT_EQ(ErrorOf([&] { r.Vector<3>("a", per_entry); }),
            "f.json: /a/1: -2: expected a finite number >= 0 [m]");
  EXPECT_EQ(ErrorOf([&] { r.Vector<3>("b", Range{}); }),
            "f.json: /b: [1,2]: expected an array of 3 numbers, each a finite number");
  EXPECT_EQ(ErrorOf([&] { r.Vector<3>("c", Vector3::Zero(), Range{}); }),
            "f.json: /c/1: true: expected a finite number");
}

TEST(JsonReaderTest, OneOrNTakesAScalarOrAnArray) {
  const json doc =
      json::parse(R"({"a": 0.5, "b": [1, 2, 3], "c": [1, 2], "d": [1, -2, 3], "e": -1, "f": "x"})");
  const std::array<std::string_view, 6> keys = {"a", "b", "c", "d", "e", "f"};
  const JsonReader r = Reader(doc, keys);
  const Range range = Range::NonNegative("m");
  EXPECT_EQ(r.OneOrN<3>("a", range), Vector3::Constant(0.5));
  EXPECT_EQ(r.OneOrN<3>("b", range, "[x, y, z]"), Vector3(1, 2, 3));
  EXPECT_EQ(r.OneOrN<3>("x", Vector3(7, 8, 9), range), Vector3(7, 8, 9));
  EXPECT_EQ(ErrorOf([&] { r.OneOrN<3>("c", range, "[x, y, z]"); }),
            "f.json: /c: [1,2]: expected one number or an array of 3 numbers ordered like "
            "[x, y, z], each a finite number >= 0 [m]");
  EXPECT_EQ(ErrorOf([&] { r.OneOrN<3>("f", range); }),
            "f.json: /f: \"x\": expected one number or an array of 3 numbers, each a finite "
            "number >= 0 [m]");
  EXPECT_EQ(ErrorOf([&] { r.OneOrN<3>("d", Vector3::Zero(), range); }),
            "f.json: /d/1: -2: expected a finite number >= 0 [m]");
  EXPECT_EQ(ErrorOf([&] { r.OneOrN<3>("e", range); }),
            "f.json: /e: -1: expected a finite number >= 0 [m]");
}

TEST(JsonReaderTest, CheckedNumberOnAHeldValue) {
  const json doc = json::object();
  const JsonReader r = JsonReader(doc, "f.json", "/p", Keys{});
  EXPECT_EQ(r.CheckedNumber("k", json(3), Range{}), 3.0);
  EXPECT_EQ(ErrorOf([&] { r.CheckedNumber("k", json(false), Range{}); }),
            "f.json: /p/k: false: expected a finite number");
}

TEST(CheckNumberTest, SameMessageAsARead) {
  EXPECT_EQ(ErrorOf([] { CheckNumber(0.5, Range::Positive("s"), "code", "/dt"); }), "no error");
  EXPECT_EQ(ErrorOf([] { CheckNumber(0.0, Range::Positive("s"), "code", "/dt"); }),
            "code: /dt: 0: expected a finite number > 0 [s]");
  EXPECT_EQ(ErrorOf([] { CheckNumber(std::nan(""), Range{}, "code", ""); }),
            "code: /: nan: expected a finite number");
  EXPECT_EQ(ErrorOf([] { CheckNumber(-kInf, Range{}, "code", "/x"); }),
            "code: /x: -inf: expected a finite number");
}

TEST(ReadJsonFileTest, ReadsAValidFile) {
  const std::string path = WriteTempFile("valid.json", "{\n  \"a\": [1, 2.5]\n}\n");
  EXPECT_EQ(ReadJsonFile(path, "a model file"), json::parse(R"({"a": [1, 2.5]})"));
}

TEST(ReadJsonFileTest, RefusesAMissingFileOrADirectory) {
  const std::string missing = ::testing::TempDir() + "/no_such_file.json";
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(missing, "a model file"); }),
            missing + ": /: unreadable (No such file or directory): expected a model file");
  const std::string directory = ::testing::TempDir();
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(directory, "a study file"); }),
            directory + ": /: unreadable (Is a directory): expected a study file");
}

TEST(ReadJsonFileTest, MalformedJsonNamesLineAndColumn) {
  // The missing ':' is found at the '2', line 3, column 7.
  const std::string path = WriteTempFile("malformed.json", "{\n  \"a\": 1,\n  \"b\" 2}\n");
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(path, "a model file"); }),
            path +
                ": /: not JSON at line 3, column 7: expected valid JSON (syntax error while "
                "parsing object separator - unexpected number literal; expected ':')");
}

TEST(ReadJsonFileTest, TruncatedJsonNamesTheEnd) {
  const std::string path = WriteTempFile("truncated.json", "{\n  \"a\": [1,\n");
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(path, "a model file"); }),
            path +
                ": /: not JSON at line 3, column 1: expected valid JSON (syntax error while "
                "parsing value - unexpected end of input; expected '[', '{', or a literal)");
}

TEST(ReadJsonFileTest, EmptyFileIsNotJson) {
  const std::string path = WriteTempFile("empty.json", "");
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(path, "a model file"); }),
            path +
                ": /: not JSON at line 1, column 1: expected valid JSON (syntax error while "
                "parsing value - unexpected end of input; expected '[', '{', or a literal)");
}

TEST(ReadJsonFileTest, NumberOverflowNamesItsFirstDigit) {
  const std::string path = WriteTempFile("overflow.json", "{\n  \"a\": [1,\n    1e999]\n}\n");
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(path, "a model file"); }),
            path +
                ": /: not JSON at line 3, column 5: expected valid JSON (number overflow "
                "parsing '1e999')");
}

TEST(ParseJsonTextTest, OneLineTextNamesOnlyTheColumn) {
  EXPECT_EQ(ParseJsonText(R"({"kp": [1, 2]})", "--set"), json::parse(R"({"kp": [1, 2]})"));
  EXPECT_EQ(ErrorOf([] { ParseJsonText("[1, 2,]", "--set"); }),
            "--set: /: not JSON at column 7: expected valid JSON (syntax error while parsing "
            "value - unexpected ']'; expected '[', '{', or a literal)");
  EXPECT_EQ(ErrorOf([] { ParseJsonText("-1e400", "--set kp"); }),
            "--set kp: /: not JSON at column 1: expected valid JSON (number overflow parsing "
            "'-1e400')");
}

TEST(ParseJsonTextTest, MultiLineTextNamesTheLineToo) {
  EXPECT_EQ(ErrorOf([] { ParseJsonText("{\"a\": 1,\n \"b\": tru}", "--state"); }),
            "--state: /: not JSON at line 2, column 10: expected valid JSON (syntax error while "
            "parsing value - invalid literal; last read: '\"b\": tru}')");
}

TEST(ParseJsonTextTest, RawNewlineInAStringIsPlacedAtTheNewline) {
  // nlohmann's own message says "line 2, column 0" here; the newline is the last byte of line 1.
  EXPECT_EQ(ErrorOf([] { ParseJsonText("\"ab\ncd\"", "--state"); }),
            "--state: /: not JSON at line 1, column 4: expected valid JSON (syntax error while "
            "parsing value - invalid string: control character U+000A (LF) must be escaped to "
            "\\u000A or \\n; last read: '\"ab<U+000A>')");
}

// Issue 28: a study whose "controllers" was 100,000 nested arrays crashed the program (a stack
// overflow: the parser is iterative, but copying, comparing and dumping a json recurse).

std::string Nested(int levels, std::string_view inner = "1") {
  return std::string(static_cast<std::size_t>(levels), '[') + std::string(inner) +
         std::string(static_cast<std::size_t>(levels), ']');
}

TEST(JsonDepthTest, TheLimitIsFarAboveEveryShippedInput) {
  // The deepest shipped input nests 6 levels (a model's inertia matrix).
  EXPECT_GE(kMaxJsonDepth, 10 * 6);
}

TEST(JsonDepthTest, UpToTheLimitIsRead) {
  const json doc = ParseJsonText(Nested(kMaxJsonDepth), "--set");
  const json* node = &doc;
  int levels = 0;
  while (node->is_array()) {
    node = &(*node)[0];
    ++levels;
  }
  EXPECT_EQ(levels, kMaxJsonDepth);
  // Objects count as arrays do.
  std::string objects;
  for (int i = 0; i < kMaxJsonDepth; ++i) objects += "{\"a\":";
  objects += "1" + std::string(kMaxJsonDepth, '}');
  EXPECT_NO_THROW(ParseJsonText(objects, "--set"));
}

TEST(JsonDepthTest, OneLevelMoreIsRefusedWithThePlace) {
  EXPECT_EQ(ErrorOf([] { ParseJsonText(Nested(kMaxJsonDepth + 1), "--set controllers"); }),
            "--set controllers: /: 65 levels of nested arrays/objects (level 65 at column 65): "
            "expected at most 64 levels of nested arrays/objects");
  // Arrays and objects mixed, on the second line of a file: the deepest level is counted
  // through the whole text, the place is where the limit was first passed.
  std::string text = "{\"controllers\":\n  ";
  for (int i = 0; i < 50; ++i) text += "[{\"x\": ";
  text += "1";
  for (int i = 0; i < 50; ++i) text += "}]";
  text += "}\n";
  const std::string path = WriteTempFile("deep.json", text);
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(path, "a study file"); }),
            path + ": /: 101 levels of nested arrays/objects (level 65 at line 2, column " +
                std::to_string(4 + 7 * 31) +
                "): expected at most 64 levels of nested arrays/objects");
}

TEST(JsonDepthTest, TheCrashingInputIsRefusedBeforeItIsBuilt) {
  const std::string path =
      WriteTempFile("very_deep.json", "{\"controllers\": " + Nested(100000) + "}");
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(path, "a study file"); }),
            path + ": /: 100001 levels of nested arrays/objects (level 65 at line 1, column " +
                std::to_string(17 + 63) + "): expected at most 64 levels of nested arrays/objects");
}

TEST(JsonDepthTest, BracketsInsideStringsDoNotCount) {
  const std::string brackets(200, '[');
  const json doc = ParseJsonText(R"({"a": ")" + brackets + R"(\"[{", "b": [1]})", "--state");
  EXPECT_EQ(doc["a"], brackets + "\"[{");
  EXPECT_EQ(JsonNestingDepth(R"({"a": ")" + brackets + R"("})"), 1);
  EXPECT_EQ(JsonNestingDepth("3"), 0);
  EXPECT_EQ(JsonNestingDepth(Nested(1000)), 1000);
}

TEST(JsonDepthTest, TheLenientParseStillRefusesDepth) {
  EXPECT_TRUE(ParseJsonTextOrDiscarded("{\"a\": tru", "checkpoint").is_discarded());
  EXPECT_EQ(ParseJsonTextOrDiscarded("{\"a\": [1]}", "checkpoint"), json::parse(R"({"a": [1]})"));
  EXPECT_EQ(ErrorOf([] { ParseJsonTextOrDiscarded(Nested(70), "ckpt.jsonl: line 2"); }),
            "ckpt.jsonl: line 2: /: 70 levels of nested arrays/objects (level 65 at column 65): "
            "expected at most 64 levels of nested arrays/objects");
}

}  // namespace
}  // namespace json_reader_test
}  // namespace uvms
