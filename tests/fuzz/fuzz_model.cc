// libFuzzer target: the bytes of a model file through the project's reader (ParseJsonText) and
// uvms::ParseModelParameters, as if the file were plant/models/fuzz_input.json. A model the
// parser accepts must then build the plant (UvmsModel, which throws std::invalid_argument for
// parameters it cannot simulate: the parser must have refused those with a path) and give a
// finite, symmetric mass matrix and finite bias and restoring forces at a generic state.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/json_reader.h"
#include "plant/model_parameters.h"
#include "plant/uvms_model.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "fuzz_model: an accepted model gives %s\n", what);
  std::abort();
}

void CheckDynamics(const uvms::ModelParameters& parameters) {
  for (const bool rigid : {false, true}) {
    uvms::ModelParameters p = parameters;
    p.rigid = rigid;
    const uvms::UvmsModel model(p);
    const int n = model.num_dof();
    // A pose and velocity away from zero, below the Euler singularity, within the joints' range.
    uvms::DofVector xi = uvms::DofVector::Constant(n, 0.3);
    uvms::DofVector zeta = uvms::DofVector::Constant(n, 0.2);
    const uvms::DofMatrix M = model.MassMatrix(xi);
    if (!M.allFinite()) Finding("a non-finite mass matrix");
    if (!M.isApprox(M.transpose())) Finding("an asymmetric mass matrix");
    if (!model.Bias(xi, zeta).allFinite()) Finding("a non-finite bias");
    if (!model.Restoring(xi).allFinite()) Finding("a non-finite restoring force");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string source = uvms::fuzz::SourceRoot() + "/plant/models/fuzz_input.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  uvms::fuzz::ExpectOnlyInputError("model", [&] {
    const nlohmann::json document = uvms::ParseJsonText(text, source);
    const uvms::ModelParameters parameters = uvms::ParseModelParameters(document, source);
    CheckDynamics(parameters);
  });
  return 0;
}
