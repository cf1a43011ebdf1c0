// uvmsbench: compare trajectory-tracking controllers on an underwater vehicle-manipulator
// system. One program, one subcommand per job. Exit codes: 0 success, 2 bad input (one line on
// stderr), 1 anything else.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "controllers/plugin.h"
#include "controllers/registry.h"
#include "plant/input_error.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/parallel.h"

namespace {

constexpr const char* kUsage =
    "usage: uvmsbench [--plugin LIB.so ...] COMMAND [options]\n"
    "commands:\n"
    "  model [--model FILE] [--rigid] --state '{\"xi\":[8],\"zeta\":[8]}'\n"
    "        the mass matrix M, the bias and its restoring part g, in zeta coordinates\n"
    "  model [--model FILE] [--rigid] --urdf\n"
    "        the rigid-body tree as URDF\n"
    "  list [--json]\n"
    "        every controller with its parameters (name, unit, default, bounds)\n"
    "  simulate STUDY.json [--controller NAME] [--set key=value ...] [--trial I] [--trace F.csv]\n"
    "        one trial; its trace as CSV, a JSON summary of metrics and solver statistics\n"
    "  run STUDY.json --out FILE.json [--threads N] [--set key=value ...]\n"
    "        every controller on every trial (Monte Carlo); the result table. Under mpirun the\n"
    "        trials are spread over the ranks and the table is the same\n"
    "  bounds STUDY.json [--trials N] [--threads N] [--out FILE.json] [--set key=value ...]\n"
    "        the matched disturbance d = J Mhat^-1 (tau_true - tau_nominal) along the reference\n"
    "        (p50, p99, max of |d| per DOF) and the noise level of s: eps and phi design\n"
    "  tune TUNE.json --out FILE.json [--threads N] [--pareto]\n"
    "        NLopt gain tuning over the registry's bounds\n";

}  // namespace

int main(int argc, char** argv) {
  uvms::parallel::MpiSession mpi(&argc, &argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    uvms::cli::Arguments arguments(args);
    if (arguments.Flag("--help") || arguments.Flag("-h") || args.empty()) {
      if (mpi.rank() == 0) std::cout << kUsage;
      return args.empty() ? 2 : 0;
    }
    uvms::ControllerRegistry registry = uvms::ControllerRegistry::BuiltIn();
    for (const std::string& plugin : arguments.Repeated("--plugin")) {
      uvms::LoadControllerPlugin(plugin, &registry);
    }
    const std::optional<std::string> command = arguments.Positional();
    if (command == "model") return uvms::cli::RunModelCommand(arguments);
    if (command == "list") return uvms::cli::RunListCommand(arguments, registry);
    if (command == "simulate") return uvms::cli::RunSimulateCommand(arguments, registry);
    if (command == "run") return uvms::cli::RunRunCommand(arguments, registry);
    if (command == "bounds") return uvms::cli::RunBoundsCommand(arguments, registry);
    if (command == "tune") return uvms::cli::RunTuneCommand(arguments, registry);
    throw uvms::InputError(
        uvms::FormatInputError("command line", "command", command.value_or(""),
                               "one of: model, list, simulate, run, bounds, tune"));
  } catch (const uvms::InputError& e) {
    if (mpi.rank() == 0) std::cerr << "uvmsbench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uvmsbench: error: " << e.what() << "\n";
    return 1;
  }
}
