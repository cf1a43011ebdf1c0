// libFuzzer target: the bytes of a tune file through the project's reader (ParseJsonText) and
// uvms::tuning::ParseTuneFile with the built-in registry, as if the file were
// studies/fuzz_input.tune.json, so that "study": "compare_current.json" and the other studies
// of the repository resolve. The parse covers the study it names with its study_overrides
// applied (ApplyOverride, the `--set` path), and every controller's search space; a spec it
// accepts is then echoed (ToJson, TrackedMetrics) as the tuning output does.

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/json_reader.h"
#include "controllers/registry.h"
#include "studies/tuning/tune_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const uvms::ControllerRegistry registry = uvms::ControllerRegistry::BuiltIn();
  static const std::string source = uvms::fuzz::SourceRoot() + "/studies/fuzz_input.tune.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  uvms::fuzz::ExpectOnlyInputError("tune", [&] {
    nlohmann::json document = uvms::ParseJsonText(text, source);
    uvms::fuzz::ConfineFilePath(&document, "study", source);
    const uvms::tuning::TuneSpec spec = uvms::tuning::ParseTuneFile(document, source, registry);
    (void)uvms::tuning::ToJson(spec);
    (void)uvms::tuning::TrackedMetrics(spec);
  });
  return 0;
}
