#include <string>

#include "studies/cli/commands.h"
#include "uvms_git_commit.h"  // generated at build time: UVMS_GIT_COMMIT

namespace uvms::cli {

std::string VersionText() {
  const std::string build_type = UVMS_BUILD_TYPE;
  return std::string("uvmsbench ") + UVMS_VERSION + "\ncommit " + UVMS_GIT_COMMIT + "\nbuild " +
         (build_type.empty() ? "(no CMAKE_BUILD_TYPE)" : build_type) + ", " + UVMS_COMPILER + "\n";
}

}  // namespace uvms::cli
