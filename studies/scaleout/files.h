#pragma once
// The files a campaign reads and writes: whole-file reads, writes that never leave a truncated
// file, and the checks made before any work (the output's folder is writable; no output is one
// of the inputs).

#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace uvms {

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

/// A file a command reads or writes, with what it is for messages ("the study", "--out").
struct NamedPath {
  std::string role;
  std::string path;
};

/// Refuses (InputError, before any work) an output that is the same file as an input (the same
/// device and inode, so a second name, a hard link or a symbolic link counts), or as another
/// output: "command line: --out: S.json: expected a file other than the study S.json (an output
/// never overwrites an input)". An output that does not exist yet is no input; two outputs that
/// do not exist yet are compared by their absolute, normalised paths.
void CheckOutputsAreNotInputs(const std::vector<NamedPath>& inputs,
                              const std::vector<NamedPath>& outputs);

}  // namespace uvms
