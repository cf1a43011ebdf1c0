// `uvmsbench run` and `uvmsbench summarize`: the arguments of a campaign
// (studies/scaleout/campaign.h), and the summary a person reads of its table.

#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/input_error.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/campaign.h"
#include "studies/scaleout/parallel.h"

namespace uvms::cli {

int RunRunCommand(Arguments& args, const Program& program) {
  CampaignOptions options;
  const std::optional<std::string> out = args.Option("--out");
  options.threads = args.Threads();
  options.overrides = args.Repeated("--set");
  options.resume = args.Flag("--resume");
  options.checkpoint_path = args.Option("--checkpoint");
  options.rows_path = args.Option("--rows");
  const std::optional<std::string> study_path = args.Positional();
  args.ExpectNoneLeft("run");
  if (!study_path || !out) {
    throw InputError(FormatInputError("command line", "run", "missing arguments",
                                      "uvmsbench run STUDY.json --out FILE.json"));
  }
  options.study_path = *study_path;
  options.out_path = *out;
  options.progress = isatty(STDERR_FILENO) != 0;
  options.messages = &std::cerr;
  options.plugins = program.plugins;
  const CampaignResult result = RunCampaign(options, program.registry);
  if (parallel::Rank() == 0 && isatty(STDOUT_FILENO)) std::cout << SummaryText(result.controllers);
  return 0;
}

int RunSummarizeCommand(Arguments& args) {
  const std::optional<std::string> path = args.Positional();
  args.ExpectNoneLeft("summarize");
  if (!path) {
    throw InputError(FormatInputError("command line", "summarize", "no table",
                                      "uvmsbench summarize TABLE.json"));
  }
  const nlohmann::json table = ReadJsonFile(*path, "a result table (uvmsbench run --out)");
  const nlohmann::json* schema =
      table.is_object() && table.contains("schema") ? &table["schema"] : nullptr;
  if (schema == nullptr || *schema != "uvmsbench.result/1") {
    throw InputError(FormatInputError(*path, "/schema", ShowJson(schema),
                                      "\"uvmsbench.result/1\" (a table of uvmsbench run)"));
  }
  if (table.value("complete", true) == false) {
    const nlohmann::json& p = table.value("progress", nlohmann::json::object());
    std::cout << *path << ": incomplete, " << p.value("trials_finished", 0) << " of "
              << p.value("trials_total", 0) << " trials finished; continue the run with --resume\n";
    return 0;
  }
  if (!table.contains("controllers") || !table["controllers"].is_array()) {
    throw InputError(FormatInputError(*path, "/controllers", "missing",
                                      "the per-controller statistics of a complete table"));
  }
  std::cout << SummaryText(table);
  if (table.contains("trials_file")) {
    std::cout << "rows in " << table["trials_file"].value("path", std::string("?")) << " ("
              << table["trials_file"].value("rows", 0) << " rows)\n";
  }
  return 0;
}

}  // namespace uvms::cli
