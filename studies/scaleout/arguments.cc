#include "studies/scaleout/arguments.h"

#include <charconv>

#include "common/input_error.h"
#include "studies/scaleout/parallel.h"

namespace uvms {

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
  ExpectNoneLeft(command, "one of the options that `uvmsbench " + command + " --help` lists");
}

void Arguments::ExpectNoneLeft(const std::string& program, const std::string& expected) const {
  if (!args_.empty()) {
    throw InputError(FormatInputError("command line", program, args_.front(), expected));
  }
}

}  // namespace uvms
