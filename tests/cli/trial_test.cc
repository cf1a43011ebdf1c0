// The sampled-data trial loop: determinism, common random numbers, failure recording.
#include "studies/simulation/trial.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "studies/simulation/study.h"

namespace uvms {
namespace {

nlohmann::json BaseStudy() {
  nlohmann::json doc = ReadJsonFile(
      std::string(UVMS_SOURCE_DIR) + "/studies/compare_current_noise.json", "a study file");
  doc["model"] = std::string(UVMS_SOURCE_DIR) + "/plant/models/paper_uvms.json";
  doc["duration_s"] = 4.0;
  doc["metrics"] = {{"transient_s", 1.0}};
  doc["trials"] = 3;
  doc["controllers"] = {"smc_eal", "pid", "smc_sta"};
  return doc;
}

Study Parse(const nlohmann::json& doc, const ControllerRegistry& registry) {
  return ParseStudy(doc, std::string(UVMS_SOURCE_DIR) + "/studies/test.json", registry);
}

bool SameTrace(const TrialRecording& a, const TrialRecording& b) {
  if (a.trace.size() != b.trace.size()) return false;
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    // Bitwise: operator== on doubles, not a tolerance.
    if (a.trace.t[k] != b.trace.t[k] || a.trace.xi[k] != b.trace.xi[k] ||
        a.trace.tau[k] != b.trace.tau[k] || a.trace.zeta[k] != b.trace.zeta[k] ||
        a.current_E[k] != b.current_E[k]) {
      return false;
    }
  }
  return true;
}

TEST(TrialTest, SameSeedGivesABitwiseIdenticalTrace) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const Study study = Parse(BaseStudy(), registry);
  ASSERT_TRUE(study.current.enabled && study.realism.noise_enabled &&
              study.realism.mismatch_enabled && study.realism.saturation_enabled);
  const TrialRunner runner(study, registry);
  TrialRecording first, second;
  const TrialResult a = runner.Run(0, 1, &first);
  const TrialResult b = runner.Run(0, 1, &second);
  ASSERT_TRUE(a.ok) << a.failure_reason;
  EXPECT_TRUE(SameTrace(first, second));
  EXPECT_EQ(a.solver, b.solver);
  // A different trial index is a different realisation.
  TrialRecording other;
  runner.Run(0, 2, &other);
  EXPECT_FALSE(SameTrace(first, other));
}

TEST(TrialTest, EveryControllerSeesTheSameCurrentAndNominalModel) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const Study study = Parse(BaseStudy(), registry);
  const TrialRunner runner(study, registry);
  TrialRecording eal, pid;
  runner.Run(0, 1, &eal);
  runner.Run(1, 1, &pid);
  ASSERT_EQ(eal.current_E.size(), pid.current_E.size());
  for (std::size_t k = 0; k < eal.current_E.size(); ++k) {
    ASSERT_EQ(eal.current_E[k], pid.current_E[k]) << "sample " << k;
  }
  EXPECT_GT(eal.current_E.front().norm(), 0.1);  // the current is really there [m/s]
  EXPECT_EQ(runner.NominalParameters(1), runner.NominalParameters(1));
  EXPECT_NE(runner.NominalParameters(1), runner.NominalParameters(2));
  EXPECT_NE(runner.NominalParameters(1), study.plant);
  // +-20 % spread: every perturbed mass stays within the bound.
  const double ratio = runner.NominalParameters(1).vehicle.mass_kg / study.plant.vehicle.mass_kg;
  EXPECT_LE(std::abs(ratio - 1.0), 0.2);
}

TEST(TrialTest, SaturationBoundsTheAppliedInput) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const Study study = Parse(BaseStudy(), registry);
  const TrialRunner runner(study, registry);
  TrialRecording rec;
  runner.Run(0, 0, &rec);
  double peak = 0.0;
  for (const DofVector& tau : rec.trace.tau) {
    EXPECT_TRUE((tau.cwiseAbs().array() <= study.realism.tau_max.array()).all());
    peak = std::max(peak, tau[2] / study.realism.tau_max[2]);
  }
  EXPECT_GT(peak, 0.99);  // the paper's initial offset does drive heave into the limit
}

TEST(TrialTest, AnUnstableLoopIsAFailedTrialWithAReason) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  nlohmann::json doc = BaseStudy();
  doc["realism"] = nlohmann::json::object();
  doc["current"] = {{"enabled", false}};
  doc["control_rate_hz"] = 2.0;  // a tiny rate ...
  doc["duration_s"] = 20.0;
  doc["controllers"] = {
      {{"name", "ctc"}, {"params", {{"kp", 400.0}, {"kd", 100.0}}}}};  // ... huge gains
  const Study study = Parse(doc, registry);
  const TrialResult result = TrialRunner(study, registry).Run(0, 0);
  EXPECT_FALSE(result.ok);
  EXPECT_FALSE(result.failure_reason.empty());
  EXPECT_TRUE(std::isfinite(result.failure_time_s));
  EXPECT_TRUE(std::isnan(result.metrics.position_error.rms));
}

// The one-line message of Parse(doc), or "accepted".
std::string ParseError(const nlohmann::json& doc, const ControllerRegistry& registry) {
  try {
    Parse(doc, registry);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TrialTest, UnknownKeysAndBadValuesAreRefusedWithThePath) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const std::string source = std::string(UVMS_SOURCE_DIR) + "/studies/test.json";
  nlohmann::json doc = BaseStudy();
  doc["realism"]["saturation"]["tau_maximum"] = 3;
  EXPECT_EQ(ParseError(doc, registry),
            source +
                ": /realism/saturation/tau_maximum: 3: expected one of the keys: enabled, "
                "tau_max");
  doc = BaseStudy();
  doc["control_rate_hz"] = -5;
  EXPECT_EQ(ParseError(doc, registry),
            source + ": /control_rate_hz: -5: expected a finite number in [0.1, 1e+05] [Hz]");
  doc = BaseStudy();
  doc["metrics"]["transient_s"] = 10.0;  // beyond the 4 s duration
  EXPECT_EQ(ParseError(doc, registry),
            source + ": /metrics/transient_s: 10: expected a finite number in [0, 4) [s]");
  doc = BaseStudy();
  doc["realism"]["measurement_noise"]["xi_std"] = {0.01, 0.01};
  EXPECT_EQ(ParseError(doc, registry),
            source +
                ": /realism/measurement_noise/xi_std: [0.01,0.01]: expected one number or an "
                "array of 8 numbers ordered like xi (x y z phi theta psi q1 q2) of a model with 2 "
                "joints, each a finite "
                "number in [0, 10] [m | rad]");
  doc = BaseStudy();
  doc["controllers"] = {"smc_eal", {{"name", "smc_eal"}}};
  EXPECT_EQ(ParseError(doc, registry),
            source +
                ": /controllers/1/label: \"smc_eal\": expected a label not used by another "
                "controller");
  doc = BaseStudy();
  doc["controllers"] = {"smc_eel"};
  const std::string names = [&] {
    std::string out;
    for (const std::string& name : registry.Names()) out += (out.empty() ? "" : ", ") + name;
    return out;
  }();
  EXPECT_EQ(ParseError(doc, registry),
            source + ": /controllers/0/name: \"smc_eel\": expected one of: " + names +
                "; did you mean \"smc_eal\"?");
  doc = BaseStudy();
  doc["initial_state"] = {{"xi", {0, 0, 0, 0, 1.5707963267948966, 0, 0, 0}}};
  EXPECT_EQ(ParseError(doc, registry),
            source +
                ": /initial_state/xi: [0,0,0,0,1.5707963267948966,0,0,0]: expected a pose "
                "whose theta (entry 4) is away from +-pi/2 (ZYX Euler singularity)");
  doc = BaseStudy();
  doc["model"] = source + ".missing";
  EXPECT_EQ(ParseError(doc, registry),
            source +
                ".missing: /: unreadable (No such file or directory): expected a readable "
                "model file");
  // A null "realism" is all off, as it always was, with the defaults expanded to the model's
  // 8 DOFs; other objects must be objects.
  doc = BaseStudy();
  doc["realism"] = nullptr;
  EXPECT_EQ(Parse(doc, registry).realism, RealismOptions{}.ForModel(8, source));
}

TEST(TrialTest, OverridesParseJsonOrTakeAString) {
  nlohmann::json doc = BaseStudy();
  ApplyOverride(&doc, "duration_s=2.5");
  ApplyOverride(&doc, "name=run1");
  ApplyOverride(&doc, "metrics={\"transient_s\": 0.5}");
  // Text that starts like JSON must be JSON; a quoted string may hold anything.
  EXPECT_THROW(ApplyOverride(&doc, "description={\"a\":"), InputError);
  ApplyOverride(&doc, "description=\"{\\\"a\\\":\"");
  EXPECT_EQ(doc["duration_s"], 2.5);
  EXPECT_EQ(doc["name"], "run1");
  EXPECT_EQ(doc["metrics"], nlohmann::json({{"transient_s", 0.5}}));
  EXPECT_EQ(doc["description"], "{\"a\":");
}

}  // namespace
}  // namespace uvms
