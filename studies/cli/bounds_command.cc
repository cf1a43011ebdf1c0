// `uvmsbench bounds`: the matched-disturbance bound and the noise level of s along a study's
// reference (studies/bounds.h, docs/bounds.md).

#include <iostream>
#include <limits>
#include <stdexcept>

#include "common/input_error.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/disturbance_trials.h"
#include "studies/scaleout/files.h"
#include "studies/scaleout/parallel.h"
#include "studies/simulation/bounds.h"
#include "studies/simulation/study.h"

namespace uvms::cli {

int RunBoundsCommand(Arguments& args, const ControllerRegistry& registry) {
  const std::optional<std::int64_t> trials =
      args.Integer("--trials", {.lower = 1, .upper = std::numeric_limits<std::uint32_t>::max()});
  const int threads = args.Threads();
  const std::optional<std::string> out = args.Option("--out");
  const std::vector<std::string> overrides = args.Repeated("--set");
  const std::optional<std::string> study_path = args.Positional();
  args.ExpectNoneLeft("bounds");
  if (!study_path) {
    throw InputError(
        FormatInputError("command line", "bounds", "no study file", "uvmsbench bounds STUDY.json"));
  }

  nlohmann::json document = ReadStudyDocument(*study_path);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  const Study study = ParseStudy(document, *study_path, registry);
  if (out) CheckWritable(*out);

  DisturbanceBounds bounds;
  try {
    bounds = ComputeDisturbanceBounds(study, registry, trials.value_or(study.trials), threads);
  } catch (const std::domain_error& e) {
    throw InputError(FormatInputError(study.source, "/trajectory", e.what(),
                                      "a reference away from theta = +-90 deg"));
  }
  if (parallel::Rank() != 0) return 0;
  std::cout << FormatDisturbanceBounds(bounds);
  if (out) {
    WriteFileAtomically(*out, ToJson(bounds).dump(2) + "\n");
    std::cerr << "wrote " << *out << "\n";
  }
  return 0;
}

}  // namespace uvms::cli
