#include "studies/cli/command_line.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "plant/input_error.h"
#include "studies/scaleout/parallel.h"

namespace uvms::cli {

bool Arguments::Flag(const std::string& name) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (*it == name) {
      args_.erase(it);
      return true;
    }
  }
  return false;
}

std::optional<std::string> Arguments::Option(const std::string& name) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (it->rfind(name + "=", 0) == 0) {
      std::string value = it->substr(name.size() + 1);
      args_.erase(it);
      return value;
    }
    if (*it == name) {
      if (it + 1 == args_.end()) {
        throw InputError(
            FormatInputError("command line", name, "missing", "a value after " + name));
      }
      std::string value = *(it + 1);
      args_.erase(it, it + 2);
      return value;
    }
  }
  return std::nullopt;
}

std::optional<std::int64_t> Arguments::Integer(const std::string& name, const IntegerRange& range) {
  const std::optional<std::string> text = Option(name);
  if (!text) return std::nullopt;
  std::int64_t value = 0;
  const char* end = text->data() + text->size();
  const auto [stop, error] = std::from_chars(text->data(), end, value);
  if (text->empty() || error != std::errc() || stop != end || !range.Contains(value)) {
    throw InputError(FormatInputError("command line", name, *text, range.Describe()));
  }
  return value;
}

int Arguments::Threads() {
  const std::optional<std::int64_t> threads = Integer("--threads", {.lower = 1, .upper = 1024});
  return threads ? static_cast<int>(*threads) : parallel::DefaultThreads();
}

std::vector<std::string> Arguments::Repeated(const std::string& name) {
  std::vector<std::string> values;
  while (auto value = Option(name)) values.push_back(*value);
  return values;
}

std::optional<std::string> Arguments::Positional() {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (it->rfind("--", 0) != 0) {
      std::string value = *it;
      args_.erase(it);
      return value;
    }
  }
  return std::nullopt;
}

void Arguments::ExpectNoneLeft(const std::string& command) const {
  if (!args_.empty()) {
    throw InputError(
        FormatInputError("command line", command, args_.front(),
                         "one of the options that `uvmsbench " + command + " --help` lists"));
  }
}

namespace {

std::string TemporaryPath(const std::string& path) {
  return path + ".tmp." + std::to_string(getpid());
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

}  // namespace uvms::cli
