#pragma once
#include <stdexcept>
#include <string>

namespace uvms {

/// Bad user input (a model file, a study file, a command-line value). The message is one line
/// naming the file, the JSON path, the value and what was expected; the command line maps it to
/// exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "FILE: PATH: VALUE: EXPECTED" — the one shape every input error takes.
std::string FormatInputError(const std::string& file, const std::string& json_path,
                             const std::string& value, const std::string& expected);

}  // namespace uvms
