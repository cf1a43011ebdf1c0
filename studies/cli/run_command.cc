#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "plant/input_error.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/monte_carlo.h"
#include "studies/scaleout/parallel.h"
#include "studies/cli/provenance.h"
#include "studies/simulation/study.h"

namespace uvms::cli {

int RunRunCommand(Arguments& args, const ControllerRegistry& registry) {
  const std::optional<std::string> out = args.Option("--out");
  const int threads = args.Threads();
  const std::vector<std::string> overrides = args.Repeated("--set");
  const std::optional<std::string> study_path = args.Positional();
  args.ExpectNoneLeft("run");
  if (!study_path || !out) {
    throw InputError(FormatInputError("command line", "run", "missing arguments",
                                      "uvmsbench run STUDY.json --out FILE.json"));
  }
  nlohmann::json document = ReadStudyDocument(*study_path);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  const Study study = ParseStudy(document, *study_path, registry);

  const auto start = std::chrono::steady_clock::now();
  const bool progress = parallel::Rank() == 0 && isatty(STDERR_FILENO);
  const std::vector<TrialResult> results = RunTrials(study, registry, threads, progress);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (parallel::Rank() != 0) return 0;

  double trial_seconds = 0.0;
  for (const TrialResult& result : results) trial_seconds += result.wall_time_s;
  const nlohmann::json head = {
      {"schema", "uvmsbench.result/1"},
      {"study", ToJson(study)},
      {"controllers", SummarizeControllers(study, results)},
      {"paired_differences", PairedDifferences(study, results)},
  };
  const nlohmann::json timing = {
      {"wall_time_s", wall},
      {"threads", threads},
      {"ranks", parallel::Ranks()},
      {"trials_run", results.size()},
      {"trials_per_s", results.size() / std::max(wall, 1e-9)},
      {"mean_trial_wall_time_s", trial_seconds / std::max<std::size_t>(results.size(), 1)},
  };
  cli::WriteFileAtomically(*out, FormatResultTable(head, study, results, timing, BuildProvenance()));
  std::cerr << "wrote " << *out << " (" << results.size() << " trials, " << wall << " s)\n";
  return 0;
}

}  // namespace uvms::cli
