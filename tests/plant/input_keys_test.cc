// The key tables of common/input_keys.h: a table is the reader's list of allowed keys (the same
// refusal, in the table's order), the Read* helpers take its bound and its default, a key with no
// default is the parser's mistake, and ToJson spells the entry as schemas/make_schemas.py reads
// it (JSON Schema's bound names, the unit, a default as JSON or in words).

#include "common/input_keys.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "tests/support/input_error_message.h"

namespace uvms {
namespace input_keys_test {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 2> kModes{"fast", "slow"};
constexpr KeyTable<5> kToy{
    "toy",
    "a toy object",
    {{
        input::Number("length_m", Range::Positive("m"), 2.0, "length"),
        input::Integer("count", {.lower = 1, .upper = 9}, 3, "count").InUnit("-"),
        input::Boolean("on", "true", "switch"),
        input::Enum("mode", kModes, "slow", "mode"),
        input::String("label", "the file's stem", "label").Required(),
    }}};

TEST(InputKeysTest, TheTableIsTheReadersListOfAllowedKeysInItsOrder) {
  static_assert(kToy.names()[0] == "length_m" && kToy.names()[4] == "label");
  const json j = {{"lenght_m", 1.0}};
  EXPECT_EQ(InputErrorMessage([&] { JsonReader(j, "toy.json", "/toy", kToy); }),
            "toy.json: /toy/lenght_m: 1: expected one of the keys: length_m, count, on, mode, "
            "label; did you mean \"length_m\"?");
}

TEST(InputKeysTest, ReadsTakeTheTablesDefaultAndBound) {
  const json empty = json::object();
  const JsonReader none(empty, "toy.json", "/toy", kToy);
  EXPECT_EQ(ReadNumber(none, kToy["length_m"]), 2.0);
  EXPECT_EQ(ReadNumber(none, kToy["length_m"], 5.0), 5.0);
  EXPECT_EQ(ReadInteger(none, kToy["count"]), 3);
  EXPECT_TRUE(ReadBoolean(none, kToy["on"]));
  EXPECT_EQ(ReadEnum(none, kToy["mode"]), "slow");

  const json bad = {{"length_m", 0.0}, {"count", 10}};
  const JsonReader in(bad, "toy.json", "/toy", kToy);
  EXPECT_EQ(InputErrorMessage([&] { ReadNumber(in, kToy["length_m"]); }),
            "toy.json: /toy/length_m: 0: expected a finite number > 0 [m]");
  EXPECT_EQ(InputErrorMessage([&] { ReadInteger(in, kToy["count"]); }),
            "toy.json: /toy/count: 10: expected an integer in [1, 9]");
}

TEST(InputKeysTest, AKeyWithoutADefaultIsTheParsersMistake) {
  const json empty = json::object();
  const JsonReader in(empty, "toy.json", "/toy", kToy);
  constexpr InputKey kNoDefault = input::Number("x", Range::Any("m"), std::nullopt, "x");
  EXPECT_THROW(ReadNumber(in, kNoDefault), std::logic_error);
  constexpr InputKey kWords = input::Boolean("b", "as the model says", "b");
  EXPECT_THROW(ReadBoolean(in, kWords), std::logic_error);
  constexpr InputKey kNotAChoice = input::Enum("m", kModes, "medium", "m");
  EXPECT_THROW(ReadEnum(in, kNotAChoice), std::logic_error);
}

TEST(InputKeysTest, ToJsonSpellsEachEntryAsTheSchemaGeneratorReadsIt) {
  const json out = ToJson(kToy.Object());
  EXPECT_EQ(out["id"], "toy");
  EXPECT_EQ(out["description"], "a toy object");
  const json& keys = out["keys"];
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_EQ(keys[0], json({{"name", "length_m"},
                           {"type", "number"},
                           {"description", "length"},
                           {"unit", "m"},
                           {"exclusiveMinimum", 0.0},
                           {"default", 2.0},
                           {"required", false}}));
  EXPECT_EQ(keys[1]["minimum"], 1);
  EXPECT_EQ(keys[1]["maximum"], 9);
  EXPECT_EQ(keys[1]["unit"], "-");
  EXPECT_EQ(keys[1]["default"], 3);
  EXPECT_EQ(keys[2]["default"], true);
  EXPECT_FALSE(keys[2].contains("unit"));
  EXPECT_EQ(keys[3]["enum"], json({"fast", "slow"}));
  EXPECT_EQ(keys[3]["default"], "slow");
  EXPECT_EQ(keys[4]["default_text"], "the file's stem");
  EXPECT_FALSE(keys[4].contains("default"));
  EXPECT_EQ(keys[4]["required"], true);
}

}  // namespace
}  // namespace input_keys_test
}  // namespace uvms
