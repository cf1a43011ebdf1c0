// Faults inside one trial, in process: the trial loop (studies/simulation/trial.cc) ends the
// trial at the sample where a controller linked into the program throws or returns a non-finite
// torque, records why, and integrates nothing past it. faults_test.py checks the same faults
// end to end, from plugins loaded with dlopen, in result tables.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/json_reader.h"
#include "plant/dof_vocabulary.h"
#include "studies/analysis/metric_names.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"
#include "tests/plugins/fault_controller.h"

namespace uvms {
namespace {

using fault_plugins::Fault;
using fault_plugins::MakeFaultEntry;

constexpr double kRateHz = 100.0;                // paper_helix's control rate [Hz]
constexpr double kDurationS = 2.0;               // [s]
constexpr double kFaultFromS = 0.5;              // a control instant [s]
constexpr std::size_t kSamplesBeforeFault = 50;  // kFaultFromS * kRateHz

// The built-in laws plus the fault controllers, compiled into this test rather than loaded.
ControllerRegistry RegistryWithFaults() {
  ControllerRegistry registry = ControllerRegistry::BuiltIn();
  registry.Add(MakeFaultEntry<Fault::kThrow>("fault_throw", "throws from fault_from_s on"));
  registry.Add(MakeFaultEntry<Fault::kThrowNonStd>("fault_throw_non_std",
                                                   "throws a const char* from fault_from_s on"));
  registry.Add(
      MakeFaultEntry<Fault::kNonFiniteTorque>("fault_nan", "NaN tau from fault_from_s on"));
  registry.Add(MakeFaultEntry<Fault::kThrowInConstructor>("fault_throw_construct",
                                                          "the constructor throws"));
  return registry;
}

// paper_helix cut to 2 s on RK4, with one controller `name` whose fault starts at kFaultFromS.
Study FaultStudy(const std::string& name, const ControllerRegistry& registry,
                 double fault_from_s = kFaultFromS) {
  nlohmann::json doc =
      ReadJsonFile(std::string(UVMS_SOURCE_DIR) + "/studies/paper_helix.json", "a study file");
  doc["model"] = std::string(UVMS_SOURCE_DIR) + "/plant/models/paper_uvms.json";
  doc["duration_s"] = kDurationS;
  doc["metrics"] = {{"transient_s", 0.5}};
  doc["integrator"] = {{"kind", "rk4"}};
  doc["controllers"] = {{{"name", name}, {"params", {{"fault_from_s", fault_from_s}}}}};
  return ParseStudy(doc, std::string(UVMS_SOURCE_DIR) + "/studies/faults.json", registry);
}

struct FaultRun {
  TrialResult result;
  TrialRecording recording;
  DofVocabulary dofs;
};

FaultRun RunFault(const std::string& name) {
  const ControllerRegistry registry = RegistryWithFaults();
  const Study study = FaultStudy(name, registry);
  EXPECT_EQ(study.control_rate_hz, kRateHz);
  FaultRun run{.result = {}, .recording = {}, .dofs = DofVocabulary::Of(study.plant)};
  run.result = TrialRunner(study, registry).Run(0, 0, &run.recording);
  return run;
}

// What every fault must leave: a failed result at the fault's sample, the samples before it
// recorded and integrated, nothing after, and no metrics.
void ExpectEndedAtTheFault(const FaultRun& run) {
  EXPECT_FALSE(run.result.ok);
  EXPECT_EQ(run.result.failure_time_s, kFaultFromS);
  EXPECT_EQ(run.recording.trace.size(), kSamplesBeforeFault);
  EXPECT_EQ(run.result.solver.advances, static_cast<long long>(kSamplesBeforeFault));
  for (const auto& [name, value] : ScalarMetrics(run.result.metrics, run.dofs)) {
    EXPECT_TRUE(std::isnan(value))
        << "a failed trial computes no metric, but " << name << " = " << value;
  }
}

TEST(TrialFaultTest, TheSameStudyWithoutTheFaultRunsToTheEnd) {
  // The law before its fault holds the helix: the faults below are the only cause of failure.
  const ControllerRegistry registry = RegistryWithFaults();
  const Study study = FaultStudy("fault_throw", registry, 1e5);
  TrialRecording recording;
  const TrialResult result = TrialRunner(study, registry).Run(0, 0, &recording);
  ASSERT_TRUE(result.ok) << result.failure_reason;
  EXPECT_EQ(recording.trace.size(), static_cast<std::size_t>(kDurationS * kRateHz) + 1);
}

TEST(TrialFaultTest, AControllerExceptionFailsTheTrialWithItsMessage) {
  const FaultRun run = RunFault("fault_throw");
  EXPECT_EQ(run.result.failure_reason, std::string("controller: ") + fault_plugins::kThrowMessage);
  ExpectEndedAtTheFault(run);
}

TEST(TrialFaultTest, ANonFiniteTorqueFailsTheTrialAndIsNeverIntegrated) {
  const FaultRun run = RunFault("fault_nan");
  // Controller::Step refuses any law's non-finite tau (controllers/controller.cc).
  EXPECT_EQ(run.result.failure_reason,
            "controller: Controller::Step: the control law produced a non-finite tau at t = "
            "0.5 s");
  ExpectEndedAtTheFault(run);
  for (std::size_t k = 0; k < run.recording.trace.size(); ++k) {
    EXPECT_TRUE(run.recording.trace.tau[k].allFinite()) << "recorded tau at sample " << k;
  }
}

// FINDING (issue 11, faults inside trials): the trial loop catches only std::exception around
// Controller::Step (studies/simulation/trial.cc, `catch (const std::exception& e)` in
// TrialRunner::Run), so a law that throws anything else escapes Run(); in `uvmsbench run` it
// ends the whole campaign in std::terminate. Expected: a failed trial like any other exception.
TEST(TrialFaultTest, AnExceptionOfAnyTypeFailsTheTrial) {
  FaultRun run;
  ASSERT_NO_THROW(run = RunFault("fault_throw_non_std"));
  EXPECT_TRUE(run.result.failure_reason.starts_with("controller: ")) << run.result.failure_reason;
  EXPECT_NE(run.result.failure_reason.find("exception"), std::string::npos)
      << run.result.failure_reason;
  ExpectEndedAtTheFault(run);
}

// Issue 28: a law whose constructor throws failed the whole campaign (the exception left
// Run()), where a Python factory that raises fails only its own trials. The factory's failure is
// the trial's, before its first sample: nothing recorded, nothing integrated.
TEST(TrialFaultTest, AConstructorExceptionFailsTheTrialBeforeItsFirstSample) {
  FaultRun run;
  ASSERT_NO_THROW(run = RunFault("fault_throw_construct"));
  EXPECT_FALSE(run.result.ok);
  EXPECT_EQ(run.result.failure_reason,
            std::string("controller: the factory of 'fault_throw_construct' threw: ") +
                fault_plugins::kConstructorThrowMessage);
  EXPECT_EQ(run.result.failure_time_s, 0.0);
  EXPECT_EQ(run.result.trial, 0);
  EXPECT_EQ(run.result.controller, 0u);
  EXPECT_EQ(run.recording.trace.size(), 0u);
  EXPECT_EQ(run.result.solver.advances, 0);
  for (const auto& [name, value] : ScalarMetrics(run.result.metrics, run.dofs)) {
    EXPECT_TRUE(std::isnan(value)) << name << " = " << value;
  }
}

// Bad parameters stay bad input, refused before any trial (when the study is read, or when a
// law is bound again), never a failed trial: the trial loop no longer checks them.
TEST(TrialFaultTest, BadParametersAreInputErrorsBeforeAnyTrial) {
  const ControllerRegistry registry = RegistryWithFaults();
  EXPECT_THROW(FaultStudy("fault_throw", registry, -1.0), InputError);
  const Study study = FaultStudy("fault_throw", registry);
  EXPECT_THROW(registry.Bind("fault_throw", {{"fault_from_s", -1.0}}, study.Vocabulary()),
               InputError);
}

}  // namespace
}  // namespace uvms
