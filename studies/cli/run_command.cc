#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "plant/input_error.h"
#include "studies/cli/commands.h"
#include "studies/cli/provenance.h"
#include "studies/scaleout/checkpoint.h"
#include "studies/scaleout/monte_carlo.h"
#include "studies/scaleout/parallel.h"
#include "studies/simulation/interrupt.h"
#include "studies/simulation/study.h"

namespace uvms::cli {
namespace {

nlohmann::json Timing(double wall, int threads, const std::vector<TrialResult>& results) {
  double trial_seconds = 0.0;
  for (const TrialResult& result : results) trial_seconds += result.wall_time_s;
  return {
      {"wall_time_s", wall},
      {"threads", threads},
      {"ranks", parallel::Ranks()},
      {"trials_run", results.size()},
      {"trials_per_s", results.size() / std::max(wall, 1e-9)},
      {"mean_trial_wall_time_s", trial_seconds / std::max<std::size_t>(results.size(), 1)},
  };
}

}  // namespace

int RunRunCommand(Arguments& args, const Program& program) {
  const std::optional<std::string> out = args.Option("--out");
  const int threads = args.Threads();
  const std::vector<std::string> overrides = args.Repeated("--set");
  const bool resume = args.Flag("--resume");
  const std::optional<std::string> checkpoint_option = args.Option("--checkpoint");
  const std::optional<std::string> study_path = args.Positional();
  args.ExpectNoneLeft("run");
  if (!study_path || !out) {
    throw InputError(FormatInputError("command line", "run", "missing arguments",
                                      "uvmsbench run STUDY.json --out FILE.json"));
  }
  nlohmann::json document = ReadStudyDocument(*study_path);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  const Study study = ParseStudy(document, *study_path, program.registry);
  CheckWritable(*out);

  const std::string checkpoint_path = checkpoint_option.value_or(*out + ".checkpoint.jsonl");
  const std::unique_ptr<Checkpoint> checkpoint = Checkpoint::Open(
      checkpoint_path,
      CheckpointIdentity{
          .command = "run",
          .name = study.name,
          .input = HashText(ToJson(study).dump() + "\n" + ReadTextFile(study.resolved_model_path)),
          .code = CodeHash(program.plugins)},
      resume);
  if (checkpoint->resumed_items() > 0 && parallel::Rank() == 0) {
    std::cerr << "resuming from " << checkpoint_path << ": " << checkpoint->resumed_items()
              << " trials done\n";
  }

  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const bool progress = parallel::Rank() == 0 && isatty(STDERR_FILENO);
  std::vector<TrialResult> results;
  try {
    results = RunTrials(study, program.registry, threads, progress, checkpoint.get());
  } catch (const Interrupted&) {
    // The rows finished so far, every rank's, are in the checkpoint: rank 0 writes them as a
    // valid table marked incomplete, and --resume finishes it.
    if (parallel::Rank() == 0) {
      const std::vector<TrialResult> finished = FinishedTrials(*checkpoint);
      const std::int64_t total = static_cast<std::int64_t>(study.controllers.size()) * study.trials;
      const nlohmann::json head = {
          {"schema", "uvmsbench.result/1"},
          {"complete", false},
          {"progress",
           {{"trials_finished", finished.size()},
            {"trials_total", total},
            {"checkpoint", checkpoint_path}}},
          {"study", ToJson(study)},
      };
      WriteFileAtomically(
          *out, FormatResultTable(head, study, finished, Timing(seconds(), threads, finished),
                                  BuildProvenance()));
      std::cerr << "\ninterrupted: wrote " << *out << " (" << finished.size() << " of " << total
                << " trials, incomplete); continue with --resume\n";
    }
    throw;
  }
  const double wall = seconds();
  if (parallel::Rank() != 0) return 0;

  const nlohmann::json head = {
      {"schema", "uvmsbench.result/1"},
      {"study", ToJson(study)},
      {"controllers", SummarizeControllers(study, results)},
      {"paired_differences", PairedDifferences(study, results)},
  };
  cli::WriteFileAtomically(
      *out,
      FormatResultTable(head, study, results, Timing(wall, threads, results), BuildProvenance()));
  checkpoint->Remove();
  std::cerr << "wrote " << *out << " (" << results.size() << " trials, " << wall << " s)\n";
  return 0;
}

}  // namespace uvms::cli
