#include <iostream>
#include <nlohmann/json.hpp>

#include "controllers/registry.h"
#include "studies/cli/commands.h"

namespace uvms::cli {

int RunListCommand(Arguments& args, const ControllerRegistry& registry) {
  const bool json = args.Flag("--json");
  args.ExpectNoneLeft("list");
  if (json) {
    std::cout << DescribeRegistry(registry).dump(2) << "\n";
  } else {
    std::cout << DescribeRegistryText(registry);
  }
  return 0;
}

}  // namespace uvms::cli
