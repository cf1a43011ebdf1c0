#include "studies/scaleout/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include "common/input_error.h"

namespace uvms {
namespace {

std::string TemporaryPath(const std::string& path) {
  return path + ".tmp." + std::to_string(getpid());
}

// Whether a and b name one file: the same device and inode when both exist, else the same
// absolute, normalised path (two outputs neither of which is written yet).
bool SameFile(const std::string& a, const std::string& b) {
  std::error_code error;
  if (std::filesystem::exists(a, error) && std::filesystem::exists(b, error)) {
    return std::filesystem::equivalent(a, b, error);
  }
  return std::filesystem::absolute(a, error).lexically_normal() ==
         std::filesystem::absolute(b, error).lexically_normal();
}

}  // namespace

void CheckWritable(const std::string& path) {
  const auto refuse = [&](const std::string& reason) {
    throw InputError(FormatInputError(path, "/", "not writable (" + reason + ")",
                                      "a path in an existing, writable directory"));
  };
  if (path.empty()) refuse("empty path");
  if (std::filesystem::is_directory(path)) refuse("a directory");
  const std::string temporary = TemporaryPath(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) refuse(std::strerror(errno));
  ::close(fd);
  ::unlink(temporary.c_str());
}

void CheckOutputsAreNotInputs(const std::vector<NamedPath>& inputs,
                              const std::vector<NamedPath>& outputs) {
  const auto refuse = [](const NamedPath& output, const NamedPath& other) {
    throw InputError(FormatInputError("command line", output.role, output.path,
                                      "a file other than " + other.role + " " + other.path +
                                          " (an output never overwrites an input)"));
  };
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    std::error_code error;
    if (outputs[k].path.empty()) continue;
    for (const NamedPath& input : inputs) {
      if (!input.path.empty() && std::filesystem::exists(outputs[k].path, error) &&
          std::filesystem::exists(input.path, error) &&
          std::filesystem::equivalent(outputs[k].path, input.path, error)) {
        refuse(outputs[k], input);
      }
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (!outputs[j].path.empty() && SameFile(outputs[k].path, outputs[j].path)) {
        refuse(outputs[k], outputs[j]);
      }
    }
  }
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.Commit();
}

AtomicFile::AtomicFile(const std::string& path)
    : path_(path),
      temporary_(TemporaryPath(path)),
      out_(temporary_, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot write " + temporary_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temporary_.c_str());
  }
}

void AtomicFile::Commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("write failed: " + temporary_);
  out_.close();
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    std::remove(temporary_.c_str());
    throw std::runtime_error("cannot rename " + temporary_ + " to " + path_);
  }
  committed_ = true;
}

}  // namespace uvms
