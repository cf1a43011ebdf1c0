#pragma once
// The one command-line parser of the programs: `uvmsbench` (studies/cli) and the benchmark
// programs (benchmarks/work_precision*.cc). It lives below the command line so that a program
// which is not `uvmsbench` can parse the same way without linking the command line.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/json_reader.h"

namespace uvms {

/// Arguments after the subcommand, consumed as they are recognised, so that whatever is left
/// over can be refused by name.
class Arguments {
 public:
  Arguments(std::vector<std::string> args) : args_(std::move(args)) {}
  /// argv[1..argc-1] of a program.
  Arguments(int argc, char** argv) : args_(argv + 1, argv + argc) {}

  /// Removes `--name` and reports whether it was there.
  bool Flag(const std::string& name);
  /// Removes `--name VALUE` (or `--name=VALUE`) and returns VALUE; throws InputError when the
  /// value is missing.
  std::optional<std::string> Option(const std::string& name);
  /// Removes `--name N` and returns N, which must be a whole decimal integer in `range`
  /// ("4x", "1e3", "" and " 4" are refused); the one integer parser of every command.
  std::optional<std::int64_t> Integer(const std::string& name, const IntegerRange& range);
  /// `--threads N` in [1, 1024], or parallel::DefaultThreads() when absent.
  int Threads();
  /// Every occurrence of a repeatable option, in order.
  std::vector<std::string> Repeated(const std::string& name);
  /// Removes and returns the next positional argument.
  std::optional<std::string> Positional();
  /// Throws InputError naming the first argument nobody consumed, for `uvmsbench COMMAND`.
  void ExpectNoneLeft(const std::string& command) const;
  /// The same for another program: `expected` says what it takes (its usage line).
  void ExpectNoneLeft(const std::string& program, const std::string& expected) const;

 private:
  std::vector<std::string> args_;
};

}  // namespace uvms
