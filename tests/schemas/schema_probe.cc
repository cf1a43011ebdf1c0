// schema_probe: parses study, tune and model files with the program's own parsers while a
// JsonReaderObserver records every object they accept, and prints what it saw as one JSON
// document for check_schemas.py, which holds it against schemas/*.schema.json.
//
//   schema_probe FILE...   each FILE read as its "schema" field says (uvmsbench.study/1,
//                          uvmsbench.tune/1 or uvmsbench.model/1)
//
// Output: {"readers": [...], "documents": [the JSON each parse was given, in order],
// "controllers": the registry's description, "echoes": [{source, echo}] what each study and tune
// file parsed to, as result tables echo it, "objects": every input object's key table
// (common/input_keys.h), from which schemas/make_schemas.py writes the schemas and the docs' key
// tables}; with no FILE, readers and documents are empty. A reader entry is {source, document, pointer,
// allowed, file, line, open, in_document}: `document` the index of its file's document (a study
// read again by a tune file, with its study_overrides, is a document of its own), `allowed` the keys the parser permits there, `file`:`line` the parser's
// call that made the reader (relative to the source tree), `open` true when the allowed keys are
// the object's own keys (a reader that accepts whatever the object holds: a map, or a peek at a
// type field), `in_document` false for an object the parser built itself, unequal to the file's
// value at the pointer (a bare controller name
// read as {"name": ...}, matrix rows read as keys "0", "1", "2", an absent section read as {}).

#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "common/input_keys.h"
#include "common/json_reader.h"
#include "controllers/registry.h"
#include "integrators/plant_integrator.h"
#include "plant/actuation.h"
#include "plant/model_parameters.h"
#include "plant/ocean_current.h"
#include "plant/waves.h"
#include "studies/analysis/metrics.h"
#include "studies/reference/trajectory.h"
#include "studies/simulation/study.h"
#include "studies/tuning/tune_file.h"

namespace uvms {
namespace {

using nlohmann::json;

// Every input object's key table (common/input_keys.h), by parser: the study's own objects and
// those of the parsers it calls, the tune file's, the model file's.
json InputObjects() {
  std::vector<InputObject> objects = StudyInputObjects();
  for (std::vector<InputObject> more :
       {TrajectoryInputObjects(), IntegratorInputObjects(),
        std::vector<InputObject>{OceanCurrentInputObject(), WaveInputObject(),
                                 AllocationInputObject(), MetricsInputObject()},
        tuning::TuneInputObjects(), ModelInputObjects()}) {
    objects.insert(objects.end(), more.begin(), more.end());
  }
  json out = json::array();
  for (const InputObject& object : objects) out.push_back(ToJson(object));
  return out;
}

class Recorder : public JsonReaderObserver {
 public:
  void OnReader(const json& node, const std::string& source, const std::string& pointer,
                Keys allowed, const char* file, int line) override {
    // The first reader of a file is its root, made on the document the parser was given.
    if (pointer.empty() && !roots_.contains(source)) {
      roots_[source] = {&node, documents_.size()};
      documents_.push_back(node);
    }
    const auto root = roots_.find(source);
    bool in_document = false;
    json document;  // null for a reader of no file's document
    if (root != roots_.end()) {
      const json::json_pointer at(pointer);
      const json& file = *root->second.first;
      // The file's own object, or a copy of it (a controller's params reach their reader by
      // value); matrix rows, bare names and absent sections are not.
      in_document = file.contains(at) && (&file.at(at) == &node || file.at(at) == node);
      document = root->second.second;
    }
    // Keys taken from the object itself point into its own key strings.
    bool open = allowed.size() == node.size();
    std::size_t i = 0;
    for (auto it = node.begin(); open && it != node.end(); ++it, ++i) {
      open = allowed[i].data() == it.key().data();
    }
    json keys = json::array();
    for (const std::string_view key : allowed) keys.push_back(std::string(key));
    readers_.push_back({{"source", source},
                        {"document", document},
                        {"pointer", pointer},
                        {"allowed", keys},
                        {"file", RelativeToSourceTree(file)},
                        {"line", line},
                        {"open", open},
                        {"in_document", in_document}});
  }

  // What the parser made of a study or tune file, as the result tables echo it (every default
  // filled in): check_schemas.py holds the key tables' defaults against it.
  void Echo(const std::string& source, json echo) {
    echoes_.push_back({{"source", source}, {"echo", std::move(echo)}});
  }

  // A new top-level file: its model and study are read afresh, as documents of their own.
  void StartFile() { roots_.clear(); }

  json Result(const ControllerRegistry& registry) const {
    return {{"readers", readers_},
            {"documents", documents_},
            {"controllers", DescribeRegistry(registry, 8)},
            {"echoes", echoes_},
            {"objects", InputObjects()}};
  }

 private:
  static std::string RelativeToSourceTree(std::string_view file) {
    const std::string_view root = UVMS_SOURCE_DIR;
    if (file.starts_with(root)) file.remove_prefix(root.size());
    while (file.starts_with("/")) file.remove_prefix(1);
    // ccache with base_dir set gives the compiler relative names ("../plant/x.cc", from the
    // build folder it ran in): what follows the leading "../" is the path in the source tree.
    while (file.starts_with("../")) file.remove_prefix(3);
    return std::string(file);
  }

  // Each file's root object and the index of its copy in documents_.
  std::map<std::string, std::pair<const json*, std::size_t>> roots_;
  json documents_ = json::array();
  json readers_ = json::array();
  json echoes_ = json::array();
};

int Probe(int argc, char** argv) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  Recorder recorder;
  const ScopedJsonReaderObserver scope(&recorder);
  for (int i = 1; i < argc; ++i) {
    const std::string path = argv[i];
    recorder.StartFile();
    const json document = ReadJsonFile(path, "a study, tune or model file");
    const std::string schema = document.value("schema", "");
    if (schema == "uvmsbench.study/1") {
      recorder.Echo(path, ToJson(ParseStudy(document, path, registry)));
    } else if (schema == "uvmsbench.tune/1") {
      recorder.Echo(path, ToJson(tuning::ParseTuneFile(document, path, registry)));
    } else if (schema == "uvmsbench.model/1") {
      (void)ParseModelParameters(document, path);
    } else {
      std::cerr << path << ": /schema: " << ShowJson(document.value("schema", json()))
                << ": expected uvmsbench.study/1, uvmsbench.tune/1 or uvmsbench.model/1\n";
      return 2;
    }
  }
  std::cout << recorder.Result(registry).dump(1) << "\n";
  return 0;
}

}  // namespace
}  // namespace uvms

int main(int argc, char** argv) {
  try {
    return uvms::Probe(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
