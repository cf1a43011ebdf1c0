// plant/parameter_fields.h: one table per struct drives reading, writing, checking and the list
// of allowed keys, with the reader's messages.

#include "plant/parameter_fields.h"

#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>

#include "tests/support/input_error_message.h"

namespace uvms {
namespace parameter_fields_test {
namespace {

struct Toy {
  double length_m = 1.0;
  double later_s = 0.0;
  int count = 3;
  bool operator==(const Toy&) const = default;
};

constexpr std::array<NumberField<Toy>, 2> kNumbers{{
    {"length_m", &Toy::length_m, Range::Positive("m")},
    {"later_s", &Toy::later_s, Range::NonNegative("s"), "later", /*omitted_when_zero=*/true},
}};
constexpr std::array<IntegerField<Toy>, 1> kIntegers{{
    {"count", &Toy::count, IntegerRange{1, 9, "-"}},
}};
constexpr std::string_view kFlagKey = "flag";
constexpr auto kKeys = JoinKeys(std::array{kFlagKey}, KeysOf(kNumbers), KeysOf(kIntegers));

static_assert(kKeys.size() == 4);
static_assert(kKeys[0] == "flag" && kKeys[1] == "length_m" && kKeys[2] == "later_s" &&
              kKeys[3] == "count");

Toy Read(const nlohmann::json& j) {
  const JsonReader in(j, "toy.json", "/toy", kKeys);
  Toy toy;
  ReadNumbers(in, kNumbers, &toy);
  ReadIntegers(in, kIntegers, &toy);
  return toy;
}

std::string MessageOf(const nlohmann::json& j) {
  return InputErrorMessage([&] { Read(j); }, "no error");
}

TEST(ParameterFields, ReadsThePresentKeysAndKeepsTheDefaults) {
  EXPECT_EQ(Read(nlohmann::json::object()), Toy{});
  EXPECT_EQ(Read({{"length_m", 2.5}, {"count", 7}}), (Toy{2.5, 0.0, 7}));
  EXPECT_EQ(Read({{"later_s", 4.0}, {"flag", true}}), (Toy{1.0, 4.0, 3}));
}

TEST(ParameterFields, RefusesAValueOutOfItsBoundWithTheKeysPath) {
  EXPECT_EQ(MessageOf({{"length_m", 0.0}}),
            "toy.json: /toy/length_m: 0: expected a finite number > 0 [m]");
  EXPECT_EQ(MessageOf({{"count", 10}}),
            "toy.json: /toy/count: 10: expected an integer in [1, 9] [-]");
  EXPECT_NE(MessageOf({{"lenght_m", 1.0}}).find("lenght_m"), std::string::npos);
}

TEST(ParameterFields, ChecksAStructBuiltInCodeWithTheParsersMessages) {
  Toy toy;
  EXPECT_NO_THROW(CheckNumbers(kNumbers, toy, "toy.json", "/toy"));
  EXPECT_NO_THROW(CheckIntegers(kIntegers, toy, "toy.json", "/toy"));
  toy.length_m = 0.0;
  toy.count = 10;
  for (const auto& [check, json] :
       {std::pair{std::function<void()>([&] { CheckNumbers(kNumbers, toy, "toy.json", "/toy"); }),
                  nlohmann::json{{"length_m", 0.0}}},
        std::pair{std::function<void()>([&] { CheckIntegers(kIntegers, toy, "toy.json", "/toy"); }),
                  nlohmann::json{{"count", 10}}}}) {
    std::string message = "no error";
    try {
      check();
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_EQ(message, MessageOf(json));
  }
}

TEST(ParameterFields, WritesEveryKeyButAZeroThatIsOmittedWhenZero) {
  nlohmann::json j = nlohmann::json::object();
  WriteNumbers(kNumbers, Toy{}, j);
  WriteIntegers(kIntegers, Toy{}, j);
  EXPECT_EQ(j, (nlohmann::json{{"length_m", 1.0}, {"count", 3}}));
  j = nlohmann::json::object();
  WriteNumbers(kNumbers, Toy{2.0, 5.0, 4}, j);
  WriteIntegers(kIntegers, Toy{2.0, 5.0, 4}, j);
  EXPECT_EQ(j, (nlohmann::json{{"length_m", 2.0}, {"later_s", 5.0}, {"count", 4}}));
  EXPECT_EQ(Read(j), (Toy{2.0, 5.0, 4}));
}

}  // namespace
}  // namespace parameter_fields_test
}  // namespace uvms
