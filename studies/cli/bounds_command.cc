// `uvmsbench bounds`: the matched-disturbance bound and the noise level of s along a study's
// reference (studies/bounds.h, docs/bounds.md).

#include <iostream>
#include <limits>
#include <stdexcept>

#include "plant/input_error.h"
#include "studies/scaleout/bounds.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/parallel.h"
#include "studies/simulation/study.h"

namespace uvms::cli {
namespace {

/// An integer in [lower, upper] given to `option`; InputError otherwise.
std::int64_t ParseInteger(const std::string& option, const std::string& text, std::int64_t lower,
                          std::int64_t upper) {
  std::int64_t value = 0;
  try {
    std::size_t used = 0;
    value = std::stoll(text, &used);
    if (used != text.size()) throw std::invalid_argument(option);
  } catch (const std::exception&) {
    value = lower - 1;
  }
  if (value < lower || value > upper) {
    throw InputError(FormatInputError(
        "command line", option, text,
        "an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]"));
  }
  return value;
}

}  // namespace

int RunBoundsCommand(Arguments& args, const ControllerRegistry& registry) {
  const std::optional<std::string> trials_text = args.Option("--trials");
  const std::optional<std::string> threads_text = args.Option("--threads");
  const std::optional<std::string> out = args.Option("--out");
  const std::vector<std::string> overrides = args.Repeated("--set");
  const std::optional<std::string> study_path = args.Positional();
  args.ExpectNoneLeft("bounds");
  if (!study_path) {
    throw InputError(
        FormatInputError("command line", "bounds", "no study file", "uvmsbench bounds STUDY.json"));
  }
  const std::int64_t max_trials = std::numeric_limits<std::uint32_t>::max();
  const int threads = threads_text
                          ? static_cast<int>(ParseInteger("--threads", *threads_text, 1, 1024))
                          : parallel::DefaultThreads();
  std::optional<std::int64_t> trials;
  if (trials_text) trials = ParseInteger("--trials", *trials_text, 1, max_trials);

  nlohmann::json document = ReadJsonFile(*study_path);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  const Study study = ParseStudy(document, *study_path, registry);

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
