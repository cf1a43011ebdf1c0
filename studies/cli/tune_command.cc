// `uvmsbench tune TUNE.json --out FILE.json [--threads N] [--pareto] [--quiet] [--resume]
// [--checkpoint FILE]`: the arguments of a tuning campaign (studies/tuning/tune_campaign.h,
// docs/tuning.md).

#include <iostream>
#include <optional>
#include <string>

#include "common/input_error.h"
#include "studies/cli/commands.h"
#include "studies/tuning/tune_campaign.h"

namespace uvms::cli {

int RunTuneCommand(Arguments& args, const Program& program) {
  tuning::TuneCampaignOptions options;
  const std::optional<std::string> out_path = args.Option("--out");
  options.threads = args.Threads();
  options.pareto = args.Flag("--pareto");
  const bool quiet = args.Flag("--quiet");
  options.resume = args.Flag("--resume");
  options.checkpoint_path = args.Option("--checkpoint");
  const std::optional<std::string> tune_path = args.Positional();
  args.ExpectNoneLeft("tune");
  if (!tune_path) {
    throw InputError(FormatInputError("command line", "tune", "no tune file",
                                      "uvmsbench tune TUNE.json --out FILE.json"));
  }
  if (!out_path || out_path->empty()) {
    throw InputError(
        FormatInputError("command line", "--out", "missing", "--out FILE.json for the result"));
  }
  options.tune_path = *tune_path;
  options.out_path = *out_path;
  options.progress = quiet ? nullptr : &std::cerr;
  options.messages = &std::cerr;
  options.plugins = program.plugins;
  tuning::RunTuneCampaign(options, program.registry);
  return 0;
}

}  // namespace uvms::cli
