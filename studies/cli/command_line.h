#pragma once
// Small helpers shared by the subcommands of `uvmsbench`.

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "plant/json_reader.h"

namespace uvms::cli {

/// Arguments after the subcommand, consumed as they are recognised, so that whatever is left
/// over can be refused by name.
class Arguments {
 public:
  Arguments(std::vector<std::string> args) : args_(std::move(args)) {}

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
  /// Throws InputError naming the first argument nobody consumed.
  void ExpectNoneLeft(const std::string& command) const;

 private:
  std::vector<std::string> args_;
};

/// Writes text to `path` through a temporary file renamed into place, so that a crash never
/// leaves a truncated file. Throws std::runtime_error on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// A file written through a temporary one (PATH.tmp.PID) that Commit() renames into place, for
/// text too large to hold whole: stream() is open for writing until then. Without Commit() the
/// destructor removes the temporary file. Throws std::runtime_error on failure.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ostream& stream() { return out_; }
  void Commit();

 private:
  std::string path_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Refuses (InputError, before any work) an output path WriteFileAtomically could not write:
/// "PATH: /: not writable (REASON): expected a path in an existing, writable directory". It
/// creates and removes the temporary file the write would use.
void CheckWritable(const std::string& path);

/// The bytes of a file; std::runtime_error when it cannot be read.
std::string ReadTextFile(const std::string& path);

}  // namespace uvms::cli
