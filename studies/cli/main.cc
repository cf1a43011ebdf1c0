// uvmsbench: compare trajectory-tracking controllers on an underwater vehicle-manipulator
// system. One program, one subcommand per job. Exit codes: 0 success, 2 bad input (one line on
// stderr), 1 anything else.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "controllers/plugin.h"
#include "controllers/registry.h"
#include "studies/cli/commands.h"
#include "studies/scaleout/parallel.h"
#include "studies/simulation/interrupt.h"

namespace {

constexpr const char* kUsage =
    "usage: uvmsbench [--plugin LIB.so ...] COMMAND [options]\n"
    "       uvmsbench --version\n"
    "commands:\n"
    "  model [--model FILE] [--rigid] --state '{\"xi\":[8],\"zeta\":[8]}'\n"
    "        the mass matrix M, the bias and its restoring part g, in zeta coordinates\n"
    "  model [--model FILE] [--rigid] --urdf\n"
    "        the rigid-body tree as URDF\n"
    "  list [--json]\n"
    "        every controller with its parameters (name, unit, default, bounds)\n"
    "  simulate STUDY.json [--controller NAME] [--set key=value ...] [--trial I] [--trace F.csv]\n"
    "        one trial; its trace as CSV, a JSON summary of metrics and solver statistics\n"
    "  run STUDY.json --out FILE.json [--threads N] [--set key=value ...] [--resume]\n"
    "      [--checkpoint FILE] [--rows ROWS.jsonl]\n"
    "        every controller on every trial (Monte Carlo); the result table. Under mpirun the\n"
    "        trials are spread over the ranks and the table is the same. Finished trials go to\n"
    "        a checkpoint (FILE.json.checkpoint.jsonl) until the table is written; after an\n"
    "        interruption (Ctrl-C, SIGTERM, a crash) --resume continues from it. With --rows\n"
    "        the rows are streamed to ROWS.jsonl (JSON Lines) and the table names that file. On a\n"
    "        terminal, the summary of summarize follows\n"
    "  summarize TABLE.json\n"
    "        per controller, the mean [95 % CI] of rms_position_error_m, rms_attitude_error_deg\n"
    "        and rms_joint_error_deg over the trials that did not fail, and \"N of M failed\"\n"
    "        with the first failure's trial, time and reason; the rows file of a table written\n"
    "        with --rows; of an incomplete table, how many trials finished (continue: --resume)\n"
    "  bounds STUDY.json [--trials N] [--threads N] [--out FILE.json] [--set key=value ...]\n"
    "        the matched disturbance d = J Mhat^-1 (tau_true - tau_nominal) along the reference\n"
    "        (p50, p99, max of |d| per DOF) and the noise level of s: eps and phi design\n"
    "  tune TUNE.json --out FILE.json [--threads N] [--pareto] [--resume] [--checkpoint FILE]\n"
    "      [--quiet]\n"
    "        NLopt gain tuning over the registry's bounds; a progress line per evaluation on\n"
    "        stderr (its cost, and by how much it is infeasible), none with --quiet\n";

}  // namespace

int main(int argc, char** argv) {
  uvms::parallel::MpiSession mpi(&argc, &argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    uvms::Arguments arguments(args);
    if (arguments.Flag("--help") || arguments.Flag("-h") || args.empty()) {
      if (mpi.rank() == 0) std::cout << kUsage;
      return args.empty() ? 2 : 0;
    }
    if (arguments.Flag("--version")) {
      if (mpi.rank() == 0) std::cout << uvms::cli::VersionText();
      return 0;
    }
    uvms::ControllerRegistry registry = uvms::ControllerRegistry::BuiltIn();
    const std::vector<std::string> plugins = arguments.Repeated("--plugin");
    for (const std::string& plugin : plugins) uvms::LoadControllerPlugin(plugin, &registry);
    const uvms::cli::Program program{.registry = registry, .plugins = plugins};
    uvms::InstallInterruptHandlers();
    const std::optional<std::string> command = arguments.Positional();
    if (command == "model") return uvms::cli::RunModelCommand(arguments);
    if (command == "list") return uvms::cli::RunListCommand(arguments, registry);
    if (command == "simulate") return uvms::cli::RunSimulateCommand(arguments, program);
    if (command == "run") return uvms::cli::RunRunCommand(arguments, program);
    if (command == "summarize") return uvms::cli::RunSummarizeCommand(arguments);
    if (command == "bounds") return uvms::cli::RunBoundsCommand(arguments, registry);
    if (command == "tune") return uvms::cli::RunTuneCommand(arguments, program);
    throw uvms::InputError(
        uvms::FormatInputError("command line", "command", command.value_or(""),
                               "one of: model, list, simulate, run, summarize, bounds, tune"));
  } catch (const uvms::Interrupted& e) {
    // A stopped campaign: 128 + the signal, as a shell reports a process the signal ended.
    const int code = 128 + e.signal();
    if (mpi.size() > 1) uvms::parallel::AbortAllRanks(code, e.what());
    std::cerr << "uvmsbench: " << e.what() << "\n";
    return code;
  } catch (const uvms::InputError& e) {
    if (mpi.rank() == 0) std::cerr << "uvmsbench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uvmsbench: error: " << e.what() << "\n";
    return 1;
  }
}
