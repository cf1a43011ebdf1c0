#pragma once
// The subcommands of `uvmsbench`. Each returns the process exit code and throws InputError for
// bad input (exit code 2, one line on stderr).

#include "controllers/registry.h"
#include "studies/cli/command_line.h"

namespace uvms::cli {

/// `uvmsbench model [--model FILE] [--rigid] (--state JSON | --urdf)`
int RunModelCommand(Arguments& args);

/// `uvmsbench list [--json]`: every controller with its parameters.
int RunListCommand(Arguments& args, const ControllerRegistry& registry);

/// `uvmsbench simulate STUDY.json [--controller NAME] [--set key=value ...] [--trial I]
///  [--trace FILE.csv]`: one trial, its trace as CSV, a JSON summary on stdout.
int RunSimulateCommand(Arguments& args, const ControllerRegistry& registry);

/// `uvmsbench run STUDY.json --out FILE.json [--threads N] [--set key=value ...]`: every
/// controller on trials 0..N-1, statistics, the result table.
int RunRunCommand(Arguments& args, const ControllerRegistry& registry);

/// `uvmsbench bounds STUDY.json [--trials N] [--threads N] [--out FILE.json] [--set key=value
///  ...]`: the matched-disturbance bound |d| and the noise level of s along the reference.
int RunBoundsCommand(Arguments& args, const ControllerRegistry& registry);

/// `uvmsbench tune TUNE.json --out FILE.json [--threads N] [--pareto]`: NLopt gain tuning.
int RunTuneCommand(Arguments& args, const ControllerRegistry& registry);

}  // namespace uvms::cli
