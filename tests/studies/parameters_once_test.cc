// A controller's parameters are resolved and checked once per study entry, when the study is
// read (ControllerRegistry::Bind), and once per candidate point of a tuning, never per trial
// (issue 28): the trial loop only calls the bound factory. A law whose parameter table counts
// every read of it shows where the parameter work happens.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <span>
#include <string>
#include <utility>

#include "common/json_reader.h"
#include "controllers/registry.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"
#include "studies/tuning/tuner.h"

namespace uvms {
namespace parameters_once_test {
namespace {

using ::testing::HasSubstr;

// Every read of the parameter table: resolving into the aggregate, expanding and checking it.
std::atomic<int> g_table_reads{0};
std::atomic<int> g_binds{0};
std::atomic<int> g_constructions{0};

struct CountingParameters {
  DofVector gain = PerDof(1.0);  ///< [-]
  double offset = 0.0;           ///< [-]

  static std::span<const ParameterField<CountingParameters>> Fields() {
    ++g_table_reads;
    using P = CountingParameters;
    static const ParameterField<P> kFields[] = {{.name = "gain",
                                                 .unit = "-",
                                                 .meaning = "a gain",
                                                 .lower = 0.0,
                                                 .upper = 10.0,
                                                 .member = &P::gain},
                                                {.name = "offset",
                                                 .unit = "-",
                                                 .meaning = "an offset",
                                                 .lower = -1.0,
                                                 .upper = 1.0,
                                                 .member = &P::offset}};
    return kFields;
  }
  bool operator==(const CountingParameters&) const = default;
};

// tau = 0: the law does not matter, only when it is built and from what.
class CountingController final : public Controller {
 public:
  CountingController(const Checked<CountingParameters>& parameters,
                     std::shared_ptr<const UvmsModel> nominal)
      : Controller(std::move(nominal)), parameters_(*parameters) {
    ++g_constructions;
  }
  const CountingParameters& parameters() const { return parameters_; }

 private:
  DofVector DoStep(double, double, const PlantState& measured, const Reference&) override {
    return DofVector::Zero(measured.zeta.size());
  }
  CountingParameters parameters_;
};

ControllerRegistry CountingRegistry() {
  ControllerRegistry registry = ControllerRegistry::BuiltIn();
  ControllerEntry entry =
      MakeControllerEntry<CountingController, CountingParameters>("counting", "tau = 0");
  entry.factory = [bind = entry.factory](const ResolvedParameters& resolved) {
    ++g_binds;
    return bind(resolved);
  };
  registry.Add(std::move(entry));
  return registry;
}

void ResetCounts() {
  g_table_reads = 0;
  g_binds = 0;
  g_constructions = 0;
}

constexpr int kTrials = 4;

// paper_helix cut to 1 s on RK4, with two entries of the counting law.
nlohmann::json CountingStudyDocument() {
  nlohmann::json doc =
      ReadJsonFile(std::string(UVMS_SOURCE_DIR) + "/studies/paper_helix.json", "a study file");
  doc["model"] = std::string(UVMS_SOURCE_DIR) + "/plant/models/paper_uvms.json";
  doc["duration_s"] = 1.0;
  doc["metrics"] = {{"transient_s", 0.5}};
  doc["integrator"] = {{"kind", "rk4"}};
  doc["trials"] = kTrials;
  doc["controllers"] = {{{"name", "counting"}, {"label", "a"}, {"params", {{"gain", 2.0}}}},
                        {{"name", "counting"}, {"label", "b"}, {"params", {{"offset", 0.5}}}}};
  return doc;
}

Study ParseCountingStudy(const ControllerRegistry& registry, const nlohmann::json& doc) {
  return ParseStudy(doc, std::string(UVMS_SOURCE_DIR) + "/studies/counting.json", registry);
}

TEST(ParametersOnceTest, AStudyChecksEachControllerEntryOnceAndNoTrialChecksAgain) {
  const ControllerRegistry registry = CountingRegistry();
  ResetCounts();
  const Study study = ParseCountingStudy(registry, CountingStudyDocument());
  // Reading the study resolved, checked and typed each of the two entries once.
  EXPECT_EQ(g_binds, 2);
  EXPECT_EQ(g_table_reads, 2);
  EXPECT_EQ(g_constructions, 0);

  const TrialRunner runner(study, registry);
  for (std::size_t c = 0; c < study.controllers.size(); ++c) {
    for (std::int64_t trial = 0; trial < study.trials; ++trial) (void)runner.Run(c, trial);
  }
  // 2 x kTrials laws built, and not one more read of the parameters.
  EXPECT_EQ(g_constructions, 2 * kTrials);
  EXPECT_EQ(g_binds, 2);
  EXPECT_EQ(g_table_reads, 2);
  // The echo is the resolved object: every key, per-DOF values at 6 + n = 8.
  EXPECT_EQ(study.controllers[0].params(),
            nlohmann::json({{"gain", std::vector<double>(8, 2.0)}, {"offset", 0.0}}));
  EXPECT_EQ(study.controllers[1].params(),
            nlohmann::json({{"gain", std::vector<double>(8, 1.0)}, {"offset", 0.5}}));
}

TEST(ParametersOnceTest, BadParametersAreRefusedWhenTheStudyIsRead) {
  const ControllerRegistry registry = CountingRegistry();
  nlohmann::json doc = CountingStudyDocument();
  doc["controllers"][1]["params"]["offset"] = 2.0;
  ResetCounts();
  std::string message;
  try {
    (void)ParseCountingStudy(registry, doc);
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr("/controllers/1/params/offset: 2: expected a finite number in "
                                 "[-1, 1] [-]"));
  // Refused by the check itself: no factory saw the bad value.
  EXPECT_EQ(g_binds, 1);
}

TEST(ParametersOnceTest, ATuningChecksEachCandidatePointOnceForAllItsTrials) {
  const ControllerRegistry registry = CountingRegistry();
  const Study study = ParseCountingStudy(registry, CountingStudyDocument());
  const tuning::TrialSetRunner run =
      tuning::SimulationRunner(study, registry, "counting", {}, /*threads=*/1);
  ResetCounts();
  (void)run({{"gain", 3.0}}, tuning::TrialRange{.begin = 0, .end = kTrials});
  EXPECT_EQ(g_binds, 1);
  EXPECT_EQ(g_table_reads, 1);
  EXPECT_EQ(g_constructions, kTrials);
  (void)run({{"gain", 4.0}}, tuning::TrialRange{.begin = 0, .end = kTrials});
  EXPECT_EQ(g_binds, 2);
  EXPECT_EQ(g_table_reads, 2);
  EXPECT_EQ(g_constructions, 2 * kTrials);
}

// A factory that throws while binding fails that law's trials, with its message, and the study
// is still read: the same as a constructor that throws.
TEST(ParametersOnceTest, AFactoryThatThrowsWhileBindingFailsOnlyItsTrials) {
  ControllerRegistry registry = CountingRegistry();
  ControllerEntry entry =
      MakeControllerEntry<CountingController, CountingParameters>("bind_throws", "tau = 0");
  entry.factory = [](const ResolvedParameters&) -> ControllerEntry::Maker {
    throw std::runtime_error("no hardware");
  };
  registry.Add(std::move(entry));
  nlohmann::json doc = CountingStudyDocument();
  doc["controllers"][1] = "bind_throws";
  const Study study = ParseCountingStudy(registry, doc);
  const TrialRunner runner(study, registry);
  const TrialResult failed = runner.Run(1, 0);
  EXPECT_FALSE(failed.ok);
  EXPECT_EQ(failed.failure_reason, "controller: the factory of 'bind_throws' threw: no hardware");
  EXPECT_EQ(failed.failure_time_s, 0.0);
  EXPECT_TRUE(runner.Run(0, 0).ok) << runner.Run(0, 0).failure_reason;
}

// Make() refuses a model of other DOFs than the parameters were checked for: the per-DOF
// vectors would not fit it.
TEST(ParametersOnceTest, ABoundLawRefusesAModelOfOtherDofs) {
  const ControllerRegistry registry = CountingRegistry();
  const Study study = ParseCountingStudy(registry, CountingStudyDocument());
  ModelParameters one_joint = study.plant;
  one_joint.links.resize(1);
  one_joint.joints.resize(1);
  one_joint.joint_actuators.clear();  // the paper's are for its two joints
  EXPECT_THROW((void)study.controllers[0].law.Make(std::make_shared<const UvmsModel>(one_joint)),
               std::invalid_argument);
  EXPECT_THROW((void)BoundController().Make(std::make_shared<const UvmsModel>(study.plant)),
               std::logic_error);
}

}  // namespace
}  // namespace parameters_once_test
}  // namespace uvms
