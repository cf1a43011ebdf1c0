// The search space (unit box <-> parameter values) and the tune file: every refusal happens at
// parse time, before any trial, as an InputError naming the file and the JSON path.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "plant/input_error.h"
#include "studies/tuning/tuning.h"

namespace uvms::tuning {
namespace {

using nlohmann::json;

const std::string kSource = std::string(UVMS_SOURCE_DIR) + "/studies/tune_under_test.json";

const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

SearchSpace Space(const std::string& controller, std::vector<ParameterChoice> choices,
                  DofGrouping grouping = DofGrouping::kAll) {
  return SearchSpace(Registry().Find(controller), Registry().ResolveParameters(controller, json()),
                     choices, grouping, kSource, "/parameters");
}

TEST(SearchSpace, PositiveGainsAreSearchedOnALogScale) {
  const SearchSpace space = Space("smc_eal", {{"eps", {}, {}}, {"k", {}, {}}});
  ASSERT_EQ(space.dimension(), 2u);
  const SearchVariable& eps = space.variables()[0];
  EXPECT_TRUE(eps.log_scale);
  EXPECT_EQ(eps.lower, 1e-4);
  EXPECT_EQ(eps.upper, 100.0);
  // The box's centre is the geometric mean of the bounds.
  EXPECT_NEAR(space.FromUnit({0.5, 0.5})[0], 0.1, 1e-12);
  const std::vector<double> base = space.BaselineValues();
  EXPECT_EQ(base, (std::vector<double>{0.05, 20.0}));
  const std::vector<double> back = space.FromUnit(space.ToUnit(base));
  EXPECT_NEAR(back[0], 0.05, 1e-14);
  EXPECT_NEAR(back[1], 20.0, 1e-12);
}

TEST(SearchSpace, ParametersAreCompleteAndAcceptedByTheRegistry) {
  const SearchSpace space = Space("smc_eal", {{"eps", 0.01, 1.0}});
  const json params = space.Parameters({0.3});
  EXPECT_EQ(params["k"], 20.0);  // untouched parameters keep the baseline
  for (int i = 0; i < 8; ++i) EXPECT_EQ(params["eps"][i], 0.3);
  EXPECT_NO_THROW(Registry().ResolveParameters("smc_eal", params));
}

TEST(SearchSpace, OneVariableScalesAPerDofDefaultAndKeepsItsProportions) {
  // PID's default gains differ per DOF; "per_dof": false scales them together.
  const SearchSpace space = Space("pid", {{"kp", {}, {}}});
  ASSERT_EQ(space.dimension(), 1u);
  const json base = Registry().ResolveParameters("pid", json());
  const double lead = base["kp"][0].get<double>();
  EXPECT_EQ(space.BaselineValues()[0], lead);
  const json params = space.Parameters({2.0 * lead});
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(params["kp"][i].get<double>(), 2.0 * base["kp"][i].get<double>(),
                1e-12 * base["kp"][i].get<double>());
  }
  // The box keeps every DOF within the registry's bounds [1e-3, 1e5].
  const SearchVariable& v = space.variables()[0];
  for (int i = 0; i < 8; ++i) {
    EXPECT_GE(v.lower * v.ratio[i], 1e-3 * (1 - 1e-12));
    EXPECT_LE(v.upper * v.ratio[i], 1e5 * (1 + 1e-12));
  }
}

TEST(SearchSpace, GroupsAndSingleDofs) {
  EXPECT_EQ(Space("smc_eal", {{"c", {}, {}}}, DofGrouping::kGroups).dimension(), 3u);
  const SearchSpace each = Space("smc_eal", {{"c", {}, {}}, {"k", {}, {}}}, DofGrouping::kEach);
  ASSERT_EQ(each.dimension(), 9u);  // 8 slopes and the scalar k
  EXPECT_EQ(each.variables()[2].name, "c[z]");
  std::vector<double> values = each.BaselineValues();
  values[2] = 4.0;
  const json params = each.Parameters(values);
  EXPECT_EQ(params["c"][2], 4.0);
  EXPECT_EQ(params["c"][1], 1.0);
}

TEST(SearchSpace, Refusals) {
  EXPECT_THROW(Space("smc_eal", {}), InputError);                                  // empty set
  EXPECT_THROW(Space("smc_eal", {{"gain", {}, {}}}), InputError);                  // unknown
  EXPECT_THROW(Space("pid", {{"integral_limit", {}, {}}}), InputError);            // not tunable
  EXPECT_THROW(Space("smc_eal", {{"eps", 1e-5, {}}}), InputError);                 // below registry
  EXPECT_THROW(Space("smc_eal", {{"eps", {}, 1e3}}), InputError);                  // above registry
  EXPECT_THROW(Space("smc_eal", {{"eps", 0.5, 0.1}}), InputError);                 // empty interval
  EXPECT_THROW(Space("smc_eal", {{"eps", {}, {}}, {"eps", {}, {}}}), InputError);  // twice
  try {
    Space("smc_eal", {{"eps", {}, 1e3}});
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tune_under_test.json"), std::string::npos) << what;
    EXPECT_NE(what.find("/parameters/0/upper"), std::string::npos) << what;
    EXPECT_NE(what.find("registry's bounds [0.0001, 100]"), std::string::npos) << what;
  }
}

// --- The tune file ----------------------------------------------------------------------------

json ValidTune() {
  return {{"schema", "uvmsbench.tune/1"},
          {"study", "compare_current.json"},
          {"study_overrides", {{"duration_s", 20}, {"metrics.transient_s", 5}}},
          {"controller", "smc_eal"},
          {"parameters", {"eps", "c", "k"}},
          {"training_trials", {0, 8}},
          {"validation_trials", {1000, 1016}},
          {"algorithm", {{"global", "GN_DIRECT_L"}, {"local", "LN_SBPLX"}}}};
}

TuneSpec Parse(const json& document) { return ParseTuneFile(document, kSource, Registry()); }

std::string Refusal(const json& document) {
  try {
    Parse(document);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TuneFile, AValidFileParsesWithItsDefaults) {
  const TuneSpec spec = Parse(ValidTune());
  EXPECT_EQ(spec.controllers, std::vector<std::string>{"smc_eal"});
  EXPECT_EQ(spec.parameters.at("smc_eal").size(), 3u);
  EXPECT_EQ(spec.study_document["duration_s"], 20);
  EXPECT_EQ(spec.training, (TrialRange{0, 8}));
  EXPECT_EQ(spec.cost.weights.at("effort_N2_s"), 0.5);
  EXPECT_EQ(spec.cost.failure_penalty, 1e3);
  const json echoed = ToJson(spec);
  EXPECT_EQ(echoed["algorithm"]["global"], "GN_DIRECT_L");
  EXPECT_EQ(echoed["validation_trials"], json({1000, 1016}));
}

TEST(TuneFile, EveryTunableParameterWhenNoneAreNamed) {
  json doc = ValidTune();
  doc.erase("parameters");
  doc["controller"] = "pid";
  const TuneSpec spec = Parse(doc);
  std::vector<std::string> names;
  for (const ParameterChoice& c : spec.parameters.at("pid")) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"kp", "ki", "kd"}));
}

TEST(TuneFile, BoundsAndPerControllerLists) {
  json doc = ValidTune();
  doc.erase("controller");
  doc["controllers"] = {"smc_eal", "smc_bl"};
  doc["parameters"] = {{"smc_eal", {json{{"name", "eps"}, {"lower", 0.01}, {"upper", 1}}}},
                       {"smc_bl", {"phi"}}};
  doc["per_dof"] = "groups";
  const TuneSpec spec = Parse(doc);
  EXPECT_EQ(spec.parameters.at("smc_eal")[0].lower, 0.01);
  EXPECT_EQ(spec.parameters.at("smc_bl")[0].name, "phi");
  EXPECT_EQ(spec.grouping, DofGrouping::kGroups);
}

TEST(TuneFile, RefusesBadInputBeforeAnyTrial) {
  struct Case {
    const char* what;
    std::function<void(json&)> change;
    const char* path;  // expected in the message
  };
  const std::vector<Case> cases = {
      {"unknown global algorithm", [](json& d) { d["algorithm"]["global"] = "GN_MAGIC"; },
       "/algorithm/global"},
      {"unknown local algorithm", [](json& d) { d["algorithm"]["local"] = "LN_NOPE"; },
       "/algorithm/local"},
      {"a local algorithm as global", [](json& d) { d["algorithm"]["global"] = "LN_SBPLX"; },
       "/algorithm/global"},
      {"nothing to run",
       [](json& d) {
         d["algorithm"] = {{"global", "none"}, {"local", "none"}};
       },
       "/algorithm"},
      {"bounds outside the registry's",
       [](json& d) {
         d["parameters"] = {json{{"name", "eps"}, {"upper", 1e4}}};
       },
       "/parameters/0/upper"},
      {"empty parameter set", [](json& d) { d["parameters"] = json::array(); }, "/parameters"},
      {"unknown parameter",
       [](json& d) {
         d["parameters"] = {"eps", "gain"};
       },
       "/parameters/1"},
      {"non-tunable parameter",
       [](json& d) {
         d["controller"] = "pid";
         d["parameters"] = {"kp", "integral_limit"};
       },
       "/parameters/1"},
      {"overlapping trial sets",
       [](json& d) {
         d["validation_trials"] = {4, 20};
       },
       "/validation_trials"},
      {"a one-trial set",
       [](json& d) {
         d["training_trials"] = {0, 1};
       },
       "/training_trials"},
      {"unknown controller", [](json& d) { d["controller"] = "lqr"; }, "/controller"},
      {"unknown metric",
       [](json& d) {
         d["cost"] = {{"weights", {{"rms_error_m", 1}}}};
       },
       "/cost/weights/rms_error_m"},
      {"no positive weight",
       [](json& d) {
         d["cost"] = {{"weights", {{"tv_tau_per_s", 0}}}};
       },
       "/cost/weights"},
      {"a constraint without a bound",
       [](json& d) {
         d["cost"] = {{"constraints", {{{"metric", "tv_tau_per_s"}}}}};
       },
       "/cost/constraints/0/max"},
      {"unknown key", [](json& d) { d["budget"] = 3; }, "/budget"},
      {"wrong schema", [](json& d) { d["schema"] = "uvmsbench.study/1"; }, "/schema"},
      {"bad study override",
       [](json& d) {
         d["study_overrides"] = {{"duration_s", -5}};
       },
       "duration_s"},
      {"bad per_dof", [](json& d) { d["per_dof"] = "some"; }, "/per_dof"},
      {"pareto with weights and bounds",
       [](json& d) {
         d["pareto"] = {{"weights", {1}}, {"bounds", {1}}};
       },
       "/pareto/bounds"},
  };
  for (const Case& c : cases) {
    json doc = ValidTune();
    c.change(doc);
    const std::string message = Refusal(doc);
    EXPECT_NE(message, "") << c.what << ": accepted";
    EXPECT_NE(message.find(c.path), std::string::npos) << c.what << ": " << message;
  }
}

TEST(TuneFile, ThePublishedTuneFilesParse) {
  for (const char* name : {"tune_smc_eal.json", "tune_smc_bl.json", "tune_pid.json"}) {
    const std::string path = std::string(UVMS_SOURCE_DIR) + "/studies/" + name;
    EXPECT_NO_THROW(LoadTuneFile(path, Registry())) << path;
  }
}

}  // namespace
}  // namespace uvms::tuning
