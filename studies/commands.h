#pragma once
// The subcommands of `uvmsbench`. Each returns the process exit code and throws InputError for
// bad input (exit code 2, one line on stderr).

#include "studies/command_line.h"

namespace uvms::cli {

/// `uvmsbench model [--model FILE] [--rigid] (--state JSON | --urdf)`
int RunModelCommand(Arguments& args);

}  // namespace uvms::cli
