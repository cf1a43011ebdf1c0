#include <iostream>
#include <nlohmann/json.hpp>

#include "controllers/registry.h"
#include "plant/model_parameters.h"
#include "studies/cli/commands.h"
#include "studies/simulation/study.h"

namespace uvms::cli {

int RunListCommand(Arguments& args, const ControllerRegistry& registry) {
  const bool json = args.Flag("--json");
  // Per-DOF defaults are listed as they apply to this model's 6 + n DOFs.
  const std::optional<std::string> model_option = args.Option("--model");
  // The default model from the data folders (UVMS_DATA_DIR, the install, the source tree).
  const std::string model_path =
      model_option ? *model_option : FindDefaultModel("command line", "--model");
  args.ExpectNoneLeft("list");
  const int num_dof = LoadModelParameters(model_path).num_dof();
  if (json) {
    std::cout << DescribeRegistry(registry, num_dof).dump(2) << "\n";
  } else {
    std::cout << DescribeRegistryText(registry, num_dof);
  }
  return 0;
}

}  // namespace uvms::cli
