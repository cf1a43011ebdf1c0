#include <array>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "common/input_error.h"
#include "common/json_output.h"
#include "common/json_reader.h"
#include "plant/dof_vocabulary.h"
#include "plant/kinematics.h"
#include "plant/urdf_export.h"
#include "plant/uvms_model.h"
#include "studies/cli/commands.h"
#include "studies/simulation/study.h"

namespace uvms::cli {
namespace {

constexpr std::array<std::string_view, 2> kStateKeys{"xi", "zeta"};

}  // namespace

int RunModelCommand(Arguments& args) {
  const std::optional<std::string> model_option = args.Option("--model");
  // The default model from the data folders (UVMS_DATA_DIR, the install, the source tree).
  const std::string model_path =
      model_option ? *model_option : FindDefaultModel("command line", "--model");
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
                                      "--state '{\"xi\":[6 + n numbers],\"zeta\":[6 + n "
                                      "numbers]}' or --urdf"));
  }
  const nlohmann::json state = ParseJsonText(*state_text, "--state");
  const JsonReader in(state, "--state", "", kStateKeys);
  // Any finite number: translations and rotations alike, hence the two units.
  const int n = parameters.num_dof();
  const std::string order = DofVocabulary::Of(parameters).XiOrder();
  const DofVector xi = in.Vector("xi", n, Range::Any("m | rad"), order);
  const DofVector zeta = in.Vector("zeta", n, Range::Any("m/s | rad/s"), order);
  if (IsNearEulerSingularity(xi)) {
    in.Fail("xi", in.Required("xi"),
            "a pose whose theta (entry 4) is away from +-pi/2 (ZYX Euler singularity)");
  }
  const UvmsModel model(parameters);
  const DofMatrix M = model.MassMatrix(xi);
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < n; ++r) rows.push_back(ToJsonArray(M.row(r).transpose()));
  Matrix3 R_end;
  Vector3 p_end;
  model.EndEffectorPose(xi, &R_end, &p_end);
  const nlohmann::json out = {
      {"model", parameters.name},
      {"rigid", parameters.rigid},
      {"end_effector_E_m", {p_end.x(), p_end.y(), p_end.z()}},
      {"M", rows},
      {"bias", ToJsonArray(model.Bias(xi, zeta))},
      {"g", ToJsonArray(model.Restoring(xi))},
  };
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace uvms::cli
