#include "studies/scaleout/provenance.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

namespace uvms {
namespace {

std::string CommandOutput(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "unknown";
  std::array<char, 256> buffer{};
  std::string out;
  while (std::fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) out += buffer.data();
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

}  // namespace

nlohmann::json BuildProvenance() {
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  std::array<char, 32> date{};
  const std::time_t now = std::time(nullptr);
  std::strftime(date.data(), date.size(), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string git = std::string("git -C '") + UVMS_SOURCE_DIR + "' ";
  return {
      {"commit", CommandOutput(git + "rev-parse HEAD 2>/dev/null")},
      {"tree_dirty", CommandOutput(git + "status --porcelain --untracked-files=no 2>/dev/null "
                                         "| head -c1 | wc -c") != "0"},
      {"compiler", UVMS_COMPILER},
      {"flags", UVMS_CXX_FLAGS},
      {"build_type", UVMS_BUILD_TYPE},
      {"date_utc", date.data()},
      {"host", host.data()},
  };
}

}  // namespace uvms
