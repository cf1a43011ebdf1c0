#include "studies/simulation/study.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "plant/input_error.h"
#include "plant/kinematics.h"
#include "studies/analysis/json_input.h"

namespace uvms {
namespace {

RealismOptions ParseRealism(const JsonInput& in, const nlohmann::json& node,
                            const std::string& path) {
  RealismOptions r;
  if (node.is_null()) return r;
  in.Object(node, path,
            {"saturation", "measurement_noise", "measurement_delay_samples", "model_mismatch"});
  if (node.contains("saturation")) {
    const std::string p = JoinPath(path, "saturation");
    const nlohmann::json& n = node["saturation"];
    in.Object(n, p, {"enabled", "tau_max"});
    r.saturation_enabled = in.Boolean(n, p, "enabled", true);
    r.tau_max = in.Vector8Or(n, p, "tau_max", r.tau_max, 1e-9, 1e9);
  }
  if (node.contains("measurement_noise")) {
    const std::string p = JoinPath(path, "measurement_noise");
    const nlohmann::json& n = node["measurement_noise"];
    in.Object(n, p, {"enabled", "xi_std", "zeta_std"});
    r.noise_enabled = in.Boolean(n, p, "enabled", true);
    r.xi_noise_std = in.Vector8Or(n, p, "xi_std", r.xi_noise_std, 0.0, 10.0);
    r.zeta_noise_std = in.Vector8Or(n, p, "zeta_std", r.zeta_noise_std, 0.0, 10.0);
  }
  r.measurement_delay_samples =
      static_cast<int>(in.Integer(node, path, "measurement_delay_samples", 0, 0, 1));
  if (node.contains("model_mismatch")) {
    const std::string p = JoinPath(path, "model_mismatch");
    const nlohmann::json& n = node["model_mismatch"];
    in.Object(n, p, {"enabled", "spread"});
    r.mismatch_enabled = in.Boolean(n, p, "enabled", true);
    r.mismatch_spread = in.Number(n, p, "spread", r.mismatch_spread, 0.0, 0.9);
  }
  return r;
}

nlohmann::json ToJson(const RealismOptions& r) {
  return {
      {"saturation", {{"enabled", r.saturation_enabled}, {"tau_max", ToJsonArray(r.tau_max)}}},
      {"measurement_noise",
       {{"enabled", r.noise_enabled},
        {"xi_std", ToJsonArray(r.xi_noise_std)},
        {"zeta_std", ToJsonArray(r.zeta_noise_std)}}},
      {"measurement_delay_samples", r.measurement_delay_samples},
      {"model_mismatch", {{"enabled", r.mismatch_enabled}, {"spread", r.mismatch_spread}}},
  };
}

std::string ResolveModelPath(const std::string& model, const std::string& source) {
  namespace fs = std::filesystem;
  const fs::path path(model);
  if (path.is_absolute()) return model;
  return (fs::path(source).parent_path() / path).lexically_normal().string();
}

}  // namespace

std::int64_t Study::num_samples() const {
  return static_cast<std::int64_t>(std::llround(duration_s * control_rate_hz)) + 1;
}

std::size_t Study::ControllerIndex(const std::string& label_or_name) const {
  std::string known;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    if (controllers[i].label == label_or_name) return i;
    known += (known.empty() ? "" : ", ") + controllers[i].label;
  }
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    if (controllers[i].name == label_or_name) return i;
  }
  throw InputError(FormatInputError(source, "/controllers", "'" + label_or_name + "'",
                                    "a controller of the study (" + known + ")"));
}

Study ParseStudy(const nlohmann::json& document, const std::string& source,
                 const ControllerRegistry& registry) {
  const JsonInput in(source);
  in.Object(document, "",
            {"schema", "name", "description", "model", "duration_s", "control_rate_hz",
             "initial_state", "trajectory", "integrator", "current", "realism", "sanity", "metrics",
             "controllers", "trials", "first_trial", "seed"});
  Study study;
  study.source = source;
  const std::string schema = in.String(document, "", "schema", "uvmsbench.study/1");
  if (schema != "uvmsbench.study/1") {
    in.Fail("/schema", document["schema"], "\"uvmsbench.study/1\"");
  }
  study.name = in.String(document, "", "name", std::filesystem::path(source).stem().string());
  study.description = in.String(document, "", "description", "");
  study.model_path = in.String(document, "", "model", "../plant/models/paper_uvms.json");
  study.resolved_model_path = ResolveModelPath(study.model_path, source);
  try {
    study.plant = LoadModelParameters(study.resolved_model_path);
  } catch (const InputError& e) {
    throw InputError(source + ": /model: " + e.what());
  }
  study.duration_s = in.Number(document, "", "duration_s", study.duration_s, 1e-3, 1e5);
  study.control_rate_hz =
      in.Number(document, "", "control_rate_hz", study.control_rate_hz, 0.1, 1e5);

  // The paper's initial pose, xi0 = [2 2 0 10deg 20deg 0 0 0], at rest.
  study.initial_state.xi << 2.0, 2.0, 0.0, 10.0 * M_PI / 180.0, 20.0 * M_PI / 180.0, 0.0, 0.0, 0.0;
  if (document.contains("initial_state")) {
    const nlohmann::json& n = document["initial_state"];
    in.Object(n, "/initial_state", {"xi", "zeta"});
    study.initial_state.xi =
        in.Vector8Or(n, "/initial_state", "xi", study.initial_state.xi, -1e6, 1e6);
    study.initial_state.zeta =
        in.Vector8Or(n, "/initial_state", "zeta", study.initial_state.zeta, -1e3, 1e3);
    if (IsNearEulerSingularity(study.initial_state.xi)) {
      in.Fail("/initial_state/xi/4", study.initial_state.xi[4],
              "a pitch angle away from +-pi/2 (ZYX Euler singularity)");
    }
  }
  study.trajectory = Trajectory::FromJson(document.value("trajectory", nlohmann::json::object()),
                                          source, "/trajectory");
  study.integrator = ParseIntegratorOptions(document.value("integrator", nlohmann::json::object()),
                                            source, "/integrator");
  study.current = ParseOceanCurrentParameters(document.value("current", nlohmann::json::object()),
                                              source, "/current");
  study.realism = ParseRealism(in, document.value("realism", nlohmann::json()), "/realism");
  if (document.contains("sanity")) {
    const nlohmann::json& n = document["sanity"];
    in.Object(n, "/sanity", {"max_position_error_m", "max_speed_mps", "max_angular_rate_radps"});
    SanityBounds& s = study.sanity;
    s.max_position_error_m =
        in.Number(n, "/sanity", "max_position_error_m", s.max_position_error_m, 1e-6, 1e9);
    s.max_speed_mps = in.Number(n, "/sanity", "max_speed_mps", s.max_speed_mps, 1e-6, 1e9);
    s.max_angular_rate_radps =
        in.Number(n, "/sanity", "max_angular_rate_radps", s.max_angular_rate_radps, 1e-6, 1e9);
  }
  study.metrics = MetricsOptionsFromJson(document.value("metrics", nlohmann::json::object()),
                                         source, "/metrics");
  if (study.metrics.transient_s >= study.duration_s) {
    in.Fail("/metrics/transient_s", study.metrics.transient_s,
            "less than duration_s = " + std::to_string(study.duration_s));
  }

  if (!document.contains("controllers")) {
    in.Fail("/controllers", nlohmann::json(), "a non-empty array of {name, label, params}");
  }
  const nlohmann::json& controllers = document["controllers"];
  if (!controllers.is_array() || controllers.empty()) {
    in.Fail("/controllers", controllers, "a non-empty array of {name, label, params}");
  }
  std::set<std::string> labels;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const std::string path = "/controllers/" + std::to_string(i);
    const nlohmann::json& c = controllers[i];
    ControllerSpec spec;
    if (c.is_string()) {
      spec.name = c.get<std::string>();
    } else {
      in.Object(c, path, {"name", "label", "params"});
      if (!c.contains("name")) in.Fail(path + "/name", nlohmann::json(), "a controller name");
      spec.name = in.String(c, path, "name", "");
      spec.label = in.String(c, path, "label", "");
    }
    if (!registry.Contains(spec.name)) {
      std::string known;
      for (const std::string& n : registry.Names()) known += (known.empty() ? "" : ", ") + n;
      in.Fail(path + "/name", spec.name, "a registered controller (" + known + ")");
    }
    if (spec.label.empty()) spec.label = spec.name;
    if (!labels.insert(spec.label).second) {
      in.Fail(path + "/label", spec.label, "a label not used by another controller");
    }
    const nlohmann::json params =
        c.is_object() ? c.value("params", nlohmann::json()) : nlohmann::json();
    spec.params = registry.ResolveParameters(spec.name, params, source, path + "/params");
    study.controllers.push_back(std::move(spec));
  }
  study.trials = in.Integer(document, "", "trials", study.trials, 1, 1000000);
  study.first_trial =
      in.Integer(document, "", "first_trial", study.first_trial, 0, 1000000000000LL);
  study.seed = static_cast<std::uint64_t>(in.Integer(document, "", "seed",
                                                     static_cast<std::int64_t>(study.seed), 0,
                                                     std::numeric_limits<std::int64_t>::max()));
  return study;
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(FormatInputError(path, "", "unreadable", "a readable JSON file"));
  try {
    return nlohmann::json::parse(file);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(
        FormatInputError(path, "", "not JSON", std::string("valid JSON (") + e.what() + ")"));
  }
}

Study LoadStudy(const std::string& path, const ControllerRegistry& registry) {
  return ParseStudy(ReadJsonFile(path), path, registry);
}

void ApplyOverride(nlohmann::json* document, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(FormatInputError("command line", "--set", "'" + assignment + "'",
                                      "key=value, e.g. duration_s=20"));
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;
  }
  nlohmann::json* node = document;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) {
      throw InputError(FormatInputError("command line", "--set", "'" + key + "'",
                                        "a dotted key without empty parts"));
    }
    const bool index = node->is_array() && !part.empty() &&
                       part.find_first_not_of("0123456789") == std::string::npos;
    nlohmann::json* child = nullptr;
    if (index) {
      const std::size_t i = std::stoul(part);
      if (i >= node->size()) {
        throw InputError(FormatInputError("command line", "--set " + key, part,
                                          "an index below " + std::to_string(node->size())));
      }
      child = &(*node)[i];
    } else {
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object()) {
        throw InputError(
            FormatInputError("command line", "--set " + key, part, "a key inside an object"));
      }
      child = &(*node)[part];
    }
    if (dot == std::string::npos) {
      *child = value;
      return;
    }
    node = child;
    start = dot + 1;
  }
}

nlohmann::json ToJson(const Study& study) {
  nlohmann::json controllers = nlohmann::json::array();
  for (const ControllerSpec& c : study.controllers) {
    controllers.push_back({{"name", c.name}, {"label", c.label}, {"params", c.params}});
  }
  nlohmann::json integrator = study.integrator;
  nlohmann::json current = study.current;
  return {
      {"schema", "uvmsbench.study/1"},
      {"name", study.name},
      {"description", study.description},
      {"model", study.model_path},
      {"duration_s", study.duration_s},
      {"control_rate_hz", study.control_rate_hz},
      {"initial_state",
       {{"xi", ToJsonArray(study.initial_state.xi)},
        {"zeta", ToJsonArray(study.initial_state.zeta)}}},
      {"trajectory", ToJson(study.trajectory)},
      {"integrator", integrator},
      {"current", current},
      {"realism", ToJson(study.realism)},
      {"sanity",
       {{"max_position_error_m", study.sanity.max_position_error_m},
        {"max_speed_mps", study.sanity.max_speed_mps},
        {"max_angular_rate_radps", study.sanity.max_angular_rate_radps}}},
      {"metrics", ToJson(study.metrics)},
      {"controllers", controllers},
      {"trials", study.trials},
      {"first_trial", study.first_trial},
      {"seed", study.seed},
  };
}

}  // namespace uvms
