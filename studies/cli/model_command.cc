#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "plant/input_error.h"
#include "plant/kinematics.h"
#include "plant/urdf_export.h"
#include "plant/uvms_model.h"
#include "studies/cli/commands.h"
#include "studies/analysis/json_input.h"

namespace uvms::cli {
namespace {

Vector8 ReadState8(const nlohmann::json& state, const char* key) {
  const std::string path = std::string("/") + key;
  if (!state.contains(key)) {
    throw InputError(FormatInputError("--state", path, "missing", "an array of 8 numbers"));
  }
  const nlohmann::json& value = state[key];
  if (!value.is_array() || value.size() != kNumDof) {
    throw InputError(FormatInputError("--state", path, value.dump(), "an array of 8 numbers"));
  }
  Vector8 x;
  for (int i = 0; i < kNumDof; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>())) {
      throw InputError(FormatInputError("--state", path + "/" + std::to_string(i), value[i].dump(),
                                        "a finite number"));
    }
    x[i] = value[i].get<double>();
  }
  return x;
}

}  // namespace

int RunModelCommand(Arguments& args) {
  const std::string model_path = args.Option("--model").value_or(DefaultModelPath());
  const bool rigid = args.Flag("--rigid");
  const bool urdf = args.Flag("--urdf");
  const std::optional<std::string> state_text = args.Option("--state");
  args.ExpectNoneLeft("model");

  ModelParameters parameters = LoadModelParameters(model_path);
  parameters.rigid = parameters.rigid || rigid;
  parameters = ApplyRigidSwitch(parameters);
  if (urdf) {
    std::cout << ExportUrdf(parameters);
    return 0;
  }
  if (!state_text) {
    throw InputError(FormatInputError("command line", "model", "no --state or --urdf",
                                      "--state '{\"xi\":[8 numbers],\"zeta\":[8 numbers]}' or "
                                      "--urdf"));
  }
  const nlohmann::json state = ParseJsonArgument("--state", *state_text);
  if (!state.is_object()) {
    throw InputError(FormatInputError("--state", "/", state.dump(), "an object {xi, zeta}"));
  }
  for (auto it = state.begin(); it != state.end(); ++it) {
    if (it.key() != "xi" && it.key() != "zeta") {
      throw InputError(FormatInputError("--state", "/" + it.key(), it.value().dump(),
                                        "no such key (known: xi, zeta)"));
    }
  }
  const Vector8 xi = ReadState8(state, "xi");
  const Vector8 zeta = ReadState8(state, "zeta");
  if (IsNearEulerSingularity(xi)) {
    throw InputError(FormatInputError("--state", "/xi/4", std::to_string(xi[4]),
                                      "a pitch angle away from +-pi/2 (ZYX Euler singularity)"));
  }
  const UvmsModel model(parameters);
  const Matrix8 M = model.MassMatrix(xi);
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < kNumDof; ++r) rows.push_back(ToJsonArray(M.row(r).transpose()));
  const nlohmann::json out = {
      {"model", parameters.name},
      {"rigid", parameters.rigid},
      {"M", rows},
      {"bias", ToJsonArray(model.Bias(xi, zeta))},
      {"g", ToJsonArray(model.Restoring(xi))},
  };
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace uvms::cli
