#pragma once
// The subcommands of `uvmsbench`. Each returns the process exit code and throws InputError for
// bad input (exit code 2, one line on stderr).

#include <string>
#include <vector>

#include "controllers/registry.h"
#include "studies/scaleout/arguments.h"

namespace uvms::cli {

/// The programs' one parser (studies/scaleout/arguments.h), under the name the commands use.
using uvms::Arguments;

/// What every command may need from the program: the registry, with the plugins loaded into it
/// (their files are part of a checkpoint's identity).
struct Program {
  const ControllerRegistry& registry;
  std::vector<std::string> plugins;
};

/// `uvmsbench --version`: the version (project() in CMakeLists.txt), the commit the build was
/// made from (12 hex digits, "-dirty" when tracked files differed from it; "unknown" outside a
/// git checkout) and the build type and compiler, one per line.
std::string VersionText();

/// `uvmsbench model [--model FILE] [--rigid] (--state JSON | --urdf)`
int RunModelCommand(Arguments& args);

/// `uvmsbench list [--json]`: every controller with its parameters.
int RunListCommand(Arguments& args, const ControllerRegistry& registry);

/// `uvmsbench simulate STUDY.json [--controller NAME] [--set key=value ...] [--trial I]
///  [--trace FILE.csv]`: one trial, its trace as CSV, a JSON summary on stdout.
int RunSimulateCommand(Arguments& args, const Program& program);

/// `uvmsbench run STUDY.json --out FILE.json [--threads N] [--set key=value ...] [--resume]
///  [--checkpoint FILE]`: every controller on trials 0..N-1, statistics, the result table; a
/// checkpoint of finished trials (FILE.json.checkpoint.jsonl) until the table is complete.
int RunRunCommand(Arguments& args, const Program& program);

/// `uvmsbench summarize TABLE.json`: the summary `run` prints on a terminal, from a written
/// table (SummaryText, studies/scaleout/campaign.h).
int RunSummarizeCommand(Arguments& args);

/// `uvmsbench bounds STUDY.json [--trials N] [--threads N] [--out FILE.json] [--set key=value
///  ...]`: the matched-disturbance bound |d| and the noise level of s along the reference.
int RunBoundsCommand(Arguments& args, const ControllerRegistry& registry);

/// `uvmsbench tune TUNE.json --out FILE.json [--threads N] [--pareto] [--resume]
///  [--checkpoint FILE]`: NLopt gain tuning, with a checkpoint of finished evaluations.
int RunTuneCommand(Arguments& args, const Program& program);

}  // namespace uvms::cli
