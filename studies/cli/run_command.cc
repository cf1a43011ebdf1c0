#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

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

nlohmann::json Timing(double wall, int threads, const TrialTable& table) {
  return {
      {"wall_time_s", wall},
      {"threads", threads},
      {"ranks", parallel::Ranks()},
      {"trials_run", table.size()},
      {"trials_per_s", table.size() / std::max(wall, 1e-9)},
      {"mean_trial_wall_time_s",
       table.total_wall_time_s() / static_cast<double>(std::max<std::size_t>(table.size(), 1))},
  };
}

// How the table names its rows file: relative to the table's folder.
std::string RowsFileReference(const std::string& table_path, const std::string& rows_path) {
  const std::filesystem::path folder =
      std::filesystem::absolute(table_path).lexically_normal().parent_path();
  return std::filesystem::absolute(rows_path).lexically_normal().lexically_relative(folder);
}

}  // namespace

int RunRunCommand(Arguments& args, const Program& program) {
  const std::optional<std::string> out = args.Option("--out");
  const int threads = args.Threads();
  const std::vector<std::string> overrides = args.Repeated("--set");
  const bool resume = args.Flag("--resume");
  const std::optional<std::string> checkpoint_option = args.Option("--checkpoint");
  const std::optional<std::string> rows_path = args.Option("--rows");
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
  if (rows_path) CheckWritable(*rows_path);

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
  // Rank 0 keeps the rows as typed numbers, and with --rows streams each to the rows file as it
  // arrives; the other ranks hold one round of results at a time (RunTrials).
  TrialTable table(study);
  std::optional<AtomicFile> rows;
  if (rows_path && parallel::Rank() == 0) {
    rows.emplace(*rows_path);
    WriteRowsHeader(rows->stream(), study);
  }
  try {
    RunTrials(
        study, program.registry, threads, progress,
        [&](TrialResult&& result) {
          table.Append(result);
          if (rows) rows->stream() << table.Row(table.size() - 1).dump() << "\n";
        },
        checkpoint.get());
  } catch (const Interrupted&) {
    // The rows finished so far, every rank's, are in the checkpoint: rank 0 writes them as a
    // valid table marked incomplete, and --resume finishes it.
    if (parallel::Rank() == 0) {
      TrialTable finished(study);
      for (const TrialResult& result : FinishedTrials(*checkpoint)) finished.Append(result);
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
      AtomicFile file(*out);
      WriteResultTable(file.stream(), head, finished, true, Timing(seconds(), threads, finished),
                       BuildProvenance());
      file.Commit();
      std::cerr << "\ninterrupted: wrote " << *out << " (" << finished.size() << " of " << total
                << " trials, incomplete); continue with --resume\n";
    }
    throw;
  }
  const double wall = seconds();
  if (parallel::Rank() != 0) return 0;

  nlohmann::json head = {
      {"schema", "uvmsbench.result/1"},
      {"study", ToJson(study)},
      {"controllers", SummarizeControllers(study, table)},
      {"paired_differences", PairedDifferences(study, table)},
  };
  if (rows) {
    head["trials_file"] = {{"path", RowsFileReference(*out, *rows_path)},
                           {"schema", "uvmsbench.rows/1"},
                           {"rows", table.size()}};
    rows->Commit();
  }
  AtomicFile file(*out);
  WriteResultTable(file.stream(), head, table, !rows, Timing(wall, threads, table),
                   BuildProvenance());
  file.Commit();
  checkpoint->Remove();
  std::cerr << "wrote " << *out << " (" << table.size() << " trials, " << wall << " s)\n";
  return 0;
}

}  // namespace uvms::cli
