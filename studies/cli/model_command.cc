#include <array>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "plant/dof_vocabulary.h"
#include "plant/input_error.h"
#include "plant/json_reader.h"
#include "plant/kinematics.h"
#include "plant/urdf_export.h"
#include "plant/uvms_model.h"
#include "studies/analysis/json_output.h"
#include "studies/cli/commands.h"

namespace uvms::cli {
namespace {

constexpr std::array<std::string_view, 2> kStateKeys{"xi", "zeta"};

// Any finite number, in the unit of each entry: xi's (plant/dof_vocabulary.h) and its rate's.
constexpr std::array<Range, kNumDof> kXiRanges = [] {
  std::array<Range, kNumDof> ranges;
  for (int i = 0; i < kNumDof; ++i) ranges[i] = Range::Any(kDofUnits[i]);
  return ranges;
}();
constexpr std::array<Range, kNumDof> kZetaRanges = [] {
  std::array<Range, kNumDof> ranges;
  for (int i = 0; i < kNumDof; ++i) ranges[i] = Range::Any(IsAngle(i) ? "rad/s" : "m/s");
  return ranges;
}();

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
  const nlohmann::json state = ParseJsonText(*state_text, "--state");
  const JsonReader in(state, "--state", "", kStateKeys);
  const Vector8 xi = in.Vector<kNumDof>("xi", kXiRanges);
  const Vector8 zeta = in.Vector<kNumDof>("zeta", kZetaRanges);
  if (IsNearEulerSingularity(xi)) {
    in.Fail("xi", in.Required("xi"),
            "a pose whose theta (entry 4) is away from +-pi/2 (ZYX Euler singularity)");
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
