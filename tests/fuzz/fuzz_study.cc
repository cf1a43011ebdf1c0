// libFuzzer target: the bytes of a study file through the project's reader (ParseJsonText, the
// parser behind ReadJsonFile) and uvms::ParseStudy with the built-in registry, as if the file
// were studies/fuzz_input.json, so that the default and the repository's relative model paths
// resolve and the fuzzer gets past the model into the rest of the study.
//
// A study the parser accepts then goes through the set-up every trial does before its first
// step (studies/simulation/trial.cc): the plant and the nominal model, each controller, the
// ocean current, the integrator and the reference at the start and the end.
// Each must take the accepted study, or refuse it with InputError: the user's study is checked
// before any work starts, so nothing may fail later for a reason the parser let through.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "common/json_reader.h"
#include "controllers/registry.h"
#include "integrators/plant_integrator.h"
#include "plant/ocean_current.h"
#include "plant/random.h"
#include "plant/uvms_model.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

void TrialSetUp(const uvms::Study& study, const uvms::ControllerRegistry& registry) {
  const uvms::TrialRunner runner(study, registry);  // builds the plant model
  const std::int64_t trial = study.first_trial;
  const auto nominal = std::make_shared<const uvms::UvmsModel>(runner.NominalParameters(trial));
  for (std::size_t i = 0; i < study.controllers.size(); ++i) {
    const auto controller = study.controllers[i].law.Make(nominal);
    (void)controller->QuasiSlidingBand(study.sample_period_s());
  }
  // At most 2,000 grid steps of the current (the published studies have 1,000): a node costs
  // some 30 us under the sanitizers, so the 10^7 that the parser allows (kMaxCurrentNodes)
  // would take minutes, which the fuzzer would report as a hang.
  const double current_duration_s = std::min(study.duration_s, 2e3 * study.current.grid_step_s);
  const uvms::OceanCurrent current(study.current, current_duration_s,
                                   uvms::RandomStream(study.seed, static_cast<std::uint64_t>(trial),
                                                      uvms::RandomPurpose::kOceanCurrent));
  const auto integrator = uvms::MakePlantIntegrator(study.integrator, runner.plant(), &current);
  integrator->Reset(0.0, study.initial_state);
  (void)study.realism.ForModel(runner.plant().num_dof(), study.source);
  (void)study.trajectory.Evaluate(0.0);
  (void)study.trajectory.Evaluate(study.duration_s);
  (void)current.Sample(current_duration_s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const uvms::ControllerRegistry registry = uvms::ControllerRegistry::BuiltIn();
  static const std::string source = uvms::fuzz::SourceRoot() + "/studies/fuzz_input.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  uvms::fuzz::ExpectOnlyInputError("study", [&] {
    nlohmann::json document = uvms::ParseJsonText(text, source);
    uvms::fuzz::ConfineFilePath(&document, "model", source);
    const uvms::Study study = uvms::ParseStudy(document, source, registry);
    (void)uvms::ToJson(study);  // the echo every result table carries
    TrialSetUp(study, registry);
  });
  return 0;
}
