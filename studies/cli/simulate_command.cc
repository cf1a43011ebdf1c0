#include <iostream>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/files.h"
#include "studies/scaleout/monte_carlo.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms::cli {

int RunSimulateCommand(Arguments& args, const Program& program) {
  const ControllerRegistry& registry = program.registry;
  const std::optional<std::string> controller = args.Option("--controller");
  const std::vector<std::string> overrides = args.Repeated("--set");
  const std::int64_t trial = args.Integer("--trial", {.lower = 0}).value_or(0);
  const std::optional<std::string> trace_path = args.Option("--trace");
  const std::optional<std::string> study_path = args.Positional();
  args.ExpectNoneLeft("simulate");
  if (!study_path) {
    throw InputError(FormatInputError("command line", "simulate", "no study file",
                                      "uvmsbench simulate STUDY.json"));
  }
  nlohmann::json document = ReadStudyDocument(*study_path);
  if (controller) SelectController(&document, *controller);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  const Study study = ParseStudy(document, *study_path, registry);
  if (trace_path) {
    std::vector<NamedPath> inputs = {{"the study", *study_path},
                                     {"the model file", study.resolved_model_path}};
    for (const std::string& plugin : program.plugins) inputs.push_back({"the plugin", plugin});
    CheckOutputsAreNotInputs(inputs, {{"--trace", *trace_path}});
    CheckWritable(*trace_path);
  }
  const std::size_t index = controller ? study.ControllerIndex(*controller) : 0;
  const TrialRunner runner(study, registry);
  TrialRecording recording;
  const TrialResult result = runner.Run(index, trial, &recording);
  const DofVocabulary dofs = study.Vocabulary();
  if (trace_path) WriteTraceCsv(*trace_path, recording, dofs);
  std::cout << TrialRow(study, dofs, result).dump(2) << "\n";
  return 0;
}

}  // namespace uvms::cli
