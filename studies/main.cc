// uvmsbench: compare trajectory-tracking controllers on an underwater vehicle-manipulator
// system. One program, one subcommand per job. Exit codes: 0 success, 2 bad input (one line on
// stderr), 1 anything else.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "plant/input_error.h"
#include "studies/commands.h"

namespace {

constexpr const char* kUsage =
    "usage: uvmsbench [--plugin LIB.so ...] COMMAND [options]\n"
    "commands:\n"
    "  model [--model FILE] [--rigid] --state '{\"xi\":[8],\"zeta\":[8]}'   M, bias and g\n"
    "  model [--model FILE] [--rigid] --urdf                             the rigid tree as URDF\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    uvms::cli::Arguments arguments(args);
    if (arguments.Flag("--help") || arguments.Flag("-h") || args.empty()) {
      std::cout << kUsage;
      return args.empty() ? 2 : 0;
    }
    const std::optional<std::string> command = arguments.Positional();
    if (command == "model") return uvms::cli::RunModelCommand(arguments);
    throw uvms::InputError(uvms::FormatInputError("command line", "command", command.value_or(""),
                                                  "one of: model"));
  } catch (const uvms::InputError& e) {
    std::cerr << "uvmsbench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uvmsbench: error: " << e.what() << "\n";
    return 1;
  }
}
