// The compiled core of the Python package `uvmsbench` (python/uvmsbench/__init__.py wraps it;
// docs/python.md is the API). It binds the model, the registry with its Python controllers,
// one trial with its trace, a campaign and a tuning through the libraries the CLI calls
// (studies/scaleout/campaign.h, studies/tuning/tune_campaign.h), and a trial stepped from outside
// (the environment of python/uvmsbench/env.py). Ctrl-C stops a call within a second and raises
// KeyboardInterrupt, after the campaign has written what it finished (Interruptible).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <pybind11_json/pybind11_json.hpp>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "controllers/plugin.h"
#include "controllers/registry.h"
#include "plant/kinematics.h"
#include "plant/model_parameters.h"
#include "python/numpy_conversions.h"
#include "python/python_controller.h"
#include "studies/analysis/metric_names.h"
#include "studies/scaleout/campaign.h"
#include "studies/scaleout/monte_carlo.h"
#include "studies/scaleout/parallel.h"
#include "studies/simulation/interrupt.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"
#include "studies/tuning/tune_campaign.h"

namespace py = pybind11;

namespace uvms::python {
namespace {

// The registry every call of the module uses: the built-ins, the plugins loaded and the Python
// controllers registered in this process.
struct ModuleRegistry {
  ControllerRegistry registry = ControllerRegistry::BuiltIn();
  std::vector<std::string> plugins;
};

ModuleRegistry& Registry() {
  static ModuleRegistry* registry = new ModuleRegistry();  // never destroyed: Python objects
  return *registry;                                        // outlive static destructors
}

// KeyboardInterrupt, once Python's own SIGINT handler is back.
[[noreturn]] void RaiseKeyboardInterrupt(std::optional<ScopedInterruptHandler>* handler) {
  handler->reset();
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

// Runs work with the GIL released and, on Python's main thread, SIGINT as a stop request
// (ScopedInterruptHandler): the work stops at its next check (between samples of a trial, within
// a second), a campaign writes what it finished, and the call raises KeyboardInterrupt. A
// Ctrl-C that came as the work was ending raises it too, so that no Ctrl-C is lost. Elsewhere
// Python does not see signals, and neither does the work: the handler is the main thread's.
template <typename Work>
auto Interruptible(Work&& work) {
  const py::module_ threading = py::module_::import("threading");
  const bool main_thread = threading.attr("current_thread")().is(threading.attr("main_thread")());
  std::optional<ScopedInterruptHandler> handler;
  if (main_thread) handler.emplace();
  try {
    auto result = [&] {
      py::gil_scoped_release release;
      return work();
    }();
    if (handler && InterruptRequested()) RaiseKeyboardInterrupt(&handler);
    return result;
  } catch (const Interrupted&) {
    RaiseKeyboardInterrupt(&handler);
  }
}

int NumDof(const ModelHandle& m) { return m.model->num_dof(); }

DofVector Arg(const py::handle& v, const ModelHandle& m, const char* name) {
  return FromNumpy(v, NumDof(m), std::string(name) + ":");
}

// A study given as a path (read as the CLI reads it) or as a dict; a dict's relative paths are
// resolved against base_dir, as if it were a file there.
struct StudyInput {
  nlohmann::json document;
  std::string source;
};

// A Python value as JSON. pybind11_json converts by recursion, so a value nested deeper than
// the JSON reader's limit (kMaxJsonDepth, common/json_reader.h) is refused first, by an iterative
// walk, with the reader's message: the same input as a file and as a dict meets the same limit.
nlohmann::json JsonFromPython(const py::handle& value, const std::string& source) {
  std::vector<std::pair<py::handle, int>> pending{{value, 0}};
  while (!pending.empty()) {
    const auto [item, depth] = pending.back();
    pending.pop_back();
    const bool is_dict = py::isinstance<py::dict>(item);
    if (!is_dict && !py::isinstance<py::list>(item) && !py::isinstance<py::tuple>(item)) continue;
    if (depth + 1 > kMaxJsonDepth) {
      throw InputError(FormatInputError(
          source, "", "more than " + std::to_string(kMaxJsonDepth) + " levels of nested dicts/lists",
          "at most " + std::to_string(kMaxJsonDepth) + " levels of nested arrays/objects"));
    }
    if (is_dict) {
      for (const auto& entry : py::reinterpret_borrow<py::dict>(item)) {
        pending.emplace_back(entry.second, depth + 1);
      }
    } else {
      for (const py::handle element : item) pending.emplace_back(element, depth + 1);
    }
  }
  return value.cast<nlohmann::json>();
}

StudyInput ReadStudyInput(const py::object& study, const std::optional<std::string>& base_dir) {
  if (py::isinstance<py::dict>(study)) {
    const std::filesystem::path base =
        base_dir ? std::filesystem::path(*base_dir) : std::filesystem::current_path();
    const std::string source = (base / "<study dict>").string();
    return {JsonFromPython(study, source), source};
  }
  const std::string path = py::str(study).cast<std::string>();  // str or os.PathLike
  return {ReadStudyDocument(path), path};
}

// --set key=value for one override, the value written as JSON.
std::string Assignment(const std::string& key, const py::handle& value) {
  return key + "=" + JsonFromPython(value, "overrides[" + key + "]").dump();
}

void ApplyOverrides(nlohmann::json* document, const py::dict& overrides) {
  for (const auto& [key, value] : overrides) {
    ApplyOverride(document, Assignment(py::str(key).cast<std::string>(), value));
  }
}

template <typename Row>
py::array_t<double> Column(const std::vector<Row>& rows) {
  const std::size_t width = rows.empty() ? 0 : static_cast<std::size_t>(rows.front().size());
  py::array_t<double> out({rows.size(), width});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (std::size_t i = 0; i < width; ++i) view(k, i) = rows[k][static_cast<Eigen::Index>(i)];
  }
  return out;
}

py::dict TraceDict(const TrialRecording& recording) {
  const Trace& tr = recording.trace;
  py::dict out;
  out["t"] = py::array_t<double>(tr.t.size(), tr.t.data());
  out["xi"] = Column(tr.xi);
  out["xi_d"] = Column(tr.xi_d);
  out["zeta"] = Column(tr.zeta);
  out["tau"] = Column(tr.tau);
  if (!tr.s.empty()) out["s"] = Column(tr.s);
  if (!recording.current_E.empty()) out["current_E"] = Column(recording.current_E);
  if (!tr.thrust.empty()) out["thrust"] = Column(tr.thrust);
  return out;
}

// `uvmsbench simulate`, in process: one trial of one controller.
py::dict Simulate(const py::object& study_input, const std::optional<std::string>& controller,
                  std::int64_t trial, const py::dict& overrides,
                  const std::optional<std::string>& base_dir) {
  StudyInput input = ReadStudyInput(study_input, base_dir);
  if (controller) SelectController(&input.document, *controller);
  ApplyOverrides(&input.document, overrides);
  const ControllerRegistry& registry = Registry().registry;
  const Study study = ParseStudy(input.document, input.source, registry);
  if (trial < 0) {
    throw InputError(
        FormatInputError("simulate", "trial", std::to_string(trial), "a trial index >= 0"));
  }
  const std::size_t index = controller ? study.ControllerIndex(*controller) : 0;
  const TrialRunner runner(study, registry);
  TrialRecording recording;
  // A Python controller takes the GIL back at every step.
  const TrialResult result = Interruptible([&] { return runner.Run(index, trial, &recording); });
  const DofVocabulary dofs = study.Vocabulary();
  py::dict out = py::cast(TrialRow(study, dofs, result));
  out["trace"] = TraceDict(recording);
  out["dof_names"] = dofs.dof_names;
  return out;
}

// A campaign through the library, as `uvmsbench run` runs it; messages are the "wrote" and
// "interrupted" lines, for an output the caller named.
void RunCampaignFromPython(const std::string& study, const std::string& out,
                           std::optional<int> threads, const std::vector<std::string>& overrides,
                           bool resume, const std::optional<std::string>& checkpoint,
                           bool messages) {
  const ModuleRegistry& r = Registry();
  CampaignOptions options{.study_path = study,
                          .overrides = overrides,
                          .out_path = out,
                          .rows_path = std::nullopt,
                          .checkpoint_path = checkpoint,
                          .threads = threads.value_or(parallel::DefaultThreads()),
                          .resume = resume,
                          .progress = isatty(STDERR_FILENO) != 0,
                          .messages = messages ? &std::cerr : nullptr,
                          .plugins = r.plugins};
  Interruptible([&] { return RunCampaign(options, r.registry); });
}

// A tuning through the library, as `uvmsbench tune --quiet` runs it.
void RunTuneFromPython(const std::string& tune_file, const std::string& out,
                       std::optional<int> threads, bool pareto, bool resume,
                       const std::optional<std::string>& checkpoint, bool messages) {
  const ModuleRegistry& r = Registry();
  tuning::TuneCampaignOptions options{.tune_path = tune_file,
                                      .out_path = out,
                                      .checkpoint_path = checkpoint,
                                      .threads = threads.value_or(parallel::DefaultThreads()),
                                      .pareto = pareto,
                                      .resume = resume,
                                      .progress = nullptr,
                                      .messages = messages ? &std::cerr : nullptr,
                                      .plugins = r.plugins};
  Interruptible([&] {
    tuning::RunTuneCampaign(options, r.registry);
    return 0;
  });
}

DofVector ParameterDefault(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) {
    return DofVector::Constant(1, value.cast<double>());
  }
  const py::array_t<double, py::array::forcecast> array =
      py::array_t<double, py::array::forcecast>::ensure(value);
  if (!array || array.ndim() != 1 || array.size() < 1 || array.size() > kMaxDof) {
    throw std::invalid_argument("parameter '" + name +
                                "': default must be a number or a list of 1 or 7 numbers (every "
                                "DOF, or the vehicle's six and one for every joint)");
  }
  return FromNumpy(value, static_cast<int>(array.size()), "parameter '" + name + "' default");
}

ParameterDescription ParameterFromDict(const py::dict& d) {
  ParameterDescription p;
  const auto get = [&](const char* key) -> py::object {
    return d.contains(key) ? py::reinterpret_borrow<py::object>(d[key]) : py::object(py::none());
  };
  if (get("name").is_none()) throw std::invalid_argument("a parameter needs a 'name'");
  p.name = get("name").cast<std::string>();
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key).cast<std::string>();
    if (k != "name" && k != "default" && k != "lower" && k != "upper" && k != "unit" &&
        k != "meaning" && k != "per_dof" && k != "log_scale" && k != "tunable") {
      throw std::invalid_argument("parameter '" + p.name + "': unknown key '" + k +
                                  "'; expected name, default, lower, upper, unit, meaning, "
                                  "per_dof, log_scale, tunable");
    }
  }
  if (get("default").is_none()) {
    throw std::invalid_argument("parameter '" + p.name + "' needs a 'default'");
  }
  p.default_value = ParameterDefault(get("default"), p.name);
  p.per_dof = !get("per_dof").is_none() ? get("per_dof").cast<bool>() : p.default_value.size() > 1;
  p.lower = !get("lower").is_none() ? get("lower").cast<double>() : p.default_value.minCoeff();
  p.upper = !get("upper").is_none() ? get("upper").cast<double>() : p.default_value.maxCoeff();
  if (!get("unit").is_none()) p.unit = get("unit").cast<std::string>();
  if (!get("meaning").is_none()) p.meaning = get("meaning").cast<std::string>();
  if (!get("log_scale").is_none()) p.log_scale = get("log_scale").cast<bool>();
  if (!get("tunable").is_none()) p.tunable = get("tunable").cast<bool>();
  return p;
}

void RegisterController(const std::string& name, py::object factory,
                        const std::vector<py::dict>& parameters, const std::string& summary) {
  if (!PyCallable_Check(factory.ptr())) {
    throw std::invalid_argument("register_controller('" + name +
                                "'): the factory must be callable as factory(params, model)");
  }
  std::vector<ParameterDescription> descriptions;
  for (const py::dict& d : parameters) descriptions.push_back(ParameterFromDict(d));
  Registry().registry.Add(
      MakePythonControllerEntry(name, summary.empty() ? "a controller written in Python" : summary,
                                std::move(descriptions), std::move(factory)));
}

// A trial stepped from outside: the environment's plant. Owns its study, so that it outlives
// the Python call that made it.
class Episode {
 public:
  Episode(const py::object& study_input, std::int64_t trial, const py::dict& overrides,
          const std::optional<std::string>& base_dir) {
    StudyInput input = ReadStudyInput(study_input, base_dir);
    ApplyOverrides(&input.document, overrides);
    // The policy outside drives the plant, so the study's controllers are never built: a list
    // naming a plugin not loaded here, or gains for another arm, must not refuse the study. One
    // built-in with its defaults stands in for them (ParseStudy asks for one).
    if (input.document.is_object()) {
      input.document["controllers"] = nlohmann::json::array({{{"name", "pid"}}});
    }
    study_ = std::make_unique<Study>(ParseStudy(input.document, input.source, Registry().registry));
    if (trial < 0) {
      throw InputError(
          FormatInputError("Episode", "trial", std::to_string(trial), "a trial index >= 0"));
    }
    runner_ = std::make_unique<TrialRunner>(*study_, Registry().registry);
    stepper_ = std::make_unique<TrialStepper>(*runner_, trial, &recording_);
  }

  const Study& study() const { return *study_; }
  TrialStepper& stepper() { return *stepper_; }
  const TrialStepper& stepper() const { return *stepper_; }

  void Apply(const py::handle& tau) {
    stepper_->Apply(FromNumpy(tau, runner_->plant().num_dof(), "tau:"));
  }

  // Ends the episode and returns {status, failure_time_s, failure_reason, metrics, solver}:
  // the trial's row without a controller name.
  py::dict Result() {
    if (!result_) result_ = stepper_->Finish(0);
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [name, value] : ScalarMetrics(result_->metrics, study_->Vocabulary())) {
      metrics[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
    }
    nlohmann::json row = {
        {"trial", result_->trial},
        {"status", result_->ok ? "ok" : "failed"},
        {"failure_time_s",
         result_->ok ? nlohmann::json() : nlohmann::json(result_->failure_time_s)},
        {"failure_reason", result_->failure_reason},
        {"metrics", metrics},
        {"solver", nlohmann::json(result_->solver)},
    };
    return py::cast(row);
  }

  py::dict Trace() const { return TraceDict(recording_); }

 private:
  std::unique_ptr<Study> study_;
  std::unique_ptr<TrialRunner> runner_;
  TrialRecording recording_;
  std::unique_ptr<TrialStepper> stepper_;
  std::optional<TrialResult> result_;
};

// The model and the reference type.
void BindModel(py::module_& m) {
  py::class_<Reference>(m, "Reference",
                        "The desired trajectory at one instant, ordered like xi [m, rad].")
      .def_property_readonly("xi_d", [](const Reference& r) { return ToNumpy(r.xi_d); })
      .def_property_readonly("xi_d_dot", [](const Reference& r) { return ToNumpy(r.xi_d_dot); })
      .def_property_readonly("xi_d_ddot", [](const Reference& r) { return ToNumpy(r.xi_d_ddot); });

  py::class_<ModelHandle>(m, "Model",
                          "The plant model: M(q), the bias, forward and inverse dynamics, in "
                          "zeta coordinates [N, N m, kg, m, rad, s].")
      .def(py::init([](const std::optional<std::string>& path, bool rigid) {
             ModelParameters p =
                 LoadModelParameters(path ? *path : FindDefaultModel("uvmsbench.Model", "path"));
             p.rigid = p.rigid || rigid;
             return ModelHandle{std::make_shared<const UvmsModel>(ApplyRigidSwitch(p))};
           }),
           py::arg("path") = py::none(), py::arg("rigid") = false)
      .def_property_readonly("num_dof", &NumDof)
      .def_property_readonly("num_joints",
                             [](const ModelHandle& h) { return h.model->num_joints(); })
      .def_property_readonly(
          "dof_names",
          [](const ModelHandle& h) { return DofVocabulary::Of(h.model->parameters()).dof_names; })
      .def(
          "mass_matrix",
          [](const ModelHandle& h, const py::object& xi) {
            return MatrixToNumpy(h.model->MassMatrix(Arg(xi, h, "xi")));
          },
          py::arg("xi"))
      .def(
          "bias",
          [](const ModelHandle& h, const py::object& xi, const py::object& zeta) {
            return ToNumpy(h.model->Bias(Arg(xi, h, "xi"), Arg(zeta, h, "zeta")));
          },
          py::arg("xi"), py::arg("zeta"))
      .def(
          "restoring",
          [](const ModelHandle& h, const py::object& xi) {
            return ToNumpy(h.model->Restoring(Arg(xi, h, "xi")));
          },
          py::arg("xi"))
      .def(
          "inverse_dynamics",
          [](const ModelHandle& h, const py::object& xi, const py::object& zeta,
             const py::object& zeta_dot) {
            return ToNumpy(h.model->InverseDynamics(Arg(xi, h, "xi"), Arg(zeta, h, "zeta"),
                                                    Arg(zeta_dot, h, "zeta_dot")));
          },
          py::arg("xi"), py::arg("zeta"), py::arg("zeta_dot"))
      .def(
          "forward_dynamics",
          [](const ModelHandle& h, const py::object& xi, const py::object& zeta,
             const py::object& tau) {
            return ToNumpy(h.model->ForwardDynamics(Arg(xi, h, "xi"), Arg(zeta, h, "zeta"),
                                                    Arg(tau, h, "tau")));
          },
          py::arg("xi"), py::arg("zeta"), py::arg("tau"))
      .def(
          "kinetic_energy",
          [](const ModelHandle& h, const py::object& xi, const py::object& zeta) {
            return h.model->KineticEnergy(Arg(xi, h, "xi"), Arg(zeta, h, "zeta"));
          },
          py::arg("xi"), py::arg("zeta"))
      .def(
          "potential_energy",
          [](const ModelHandle& h, const py::object& xi) {
            return h.model->PotentialEnergy(Arg(xi, h, "xi"));
          },
          py::arg("xi"));
}

// The free functions: kinematics, the registry, one trial, a campaign and a tuning.
void BindFunctions(py::module_& m) {
  m.def(
      "kinematic_jacobian",
      [](const py::object& xi) {
        const DofVector x = FromNumpy(xi, static_cast<int>(py::len(xi)), "xi:");
        return MatrixToNumpy(KinematicJacobian(x));
      },
      py::arg("xi"), "J(xi), xi_dot = J(xi) zeta (seed paper eq. 2).");
  m.def(
      "xi_dot",
      [](const py::object& xi, const py::object& zeta) {
        const int n = static_cast<int>(py::len(xi));
        return ToNumpy(XiDot(FromNumpy(xi, n, "xi:"), FromNumpy(zeta, n, "zeta:")));
      },
      py::arg("xi"), py::arg("zeta"), "xi_dot = J(xi) zeta [m/s, rad/s].");

  m.def(
      "list_controllers",
      [](int num_dof) { return py::cast(DescribeRegistry(Registry().registry, num_dof)); },
      py::arg("num_dof") = 8, "Every controller with its parameters, as `uvmsbench list --json`.");
  m.def("register_controller", &RegisterController, py::arg("name"), py::arg("factory"),
        py::arg("parameters") = std::vector<py::dict>{}, py::arg("summary") = "");
  m.def(
      "load_plugin",
      [](const std::string& path) {
        LoadControllerPlugin(path, &Registry().registry);
        Registry().plugins.push_back(path);
      },
      py::arg("path"));
  m.def("simulate", &Simulate, py::arg("study"), py::arg("controller") = py::none(),
        py::arg("trial") = 0, py::arg("overrides") = py::dict(), py::arg("base_dir") = py::none());
  m.def("run_campaign", &RunCampaignFromPython, py::arg("study"), py::arg("out"),
        py::arg("threads") = py::none(), py::arg("overrides") = std::vector<std::string>{},
        py::arg("resume") = false, py::arg("checkpoint") = py::none(),
        py::arg("messages") = false);
  m.def("tune_campaign", &RunTuneFromPython, py::arg("tune_file"), py::arg("out"),
        py::arg("threads") = py::none(), py::arg("pareto") = false, py::arg("resume") = false,
        py::arg("checkpoint") = py::none(), py::arg("messages") = false);
}

// A trial stepped from outside.
void BindEpisode(py::module_& m) {
  py::class_<Episode>(m, "Episode", "One trial of a study, stepped one control sample at a time.")
      .def(py::init<const py::object&, std::int64_t, const py::dict&,
                    const std::optional<std::string>&>(),
           py::arg("study"), py::arg("trial"), py::arg("overrides") = py::dict(),
           py::arg("base_dir") = py::none())
      .def_property_readonly("finished", [](const Episode& e) { return e.stepper().finished(); })
      .def_property_readonly("failed", [](const Episode& e) { return e.stepper().failed(); })
      .def_property_readonly("sample", [](const Episode& e) { return e.stepper().sample(); })
      .def_property_readonly("time", [](const Episode& e) { return e.stepper().time(); })
      .def_property_readonly("num_samples",
                             [](const Episode& e) { return e.study().num_samples(); })
      .def_property_readonly("sample_period_s",
                             [](const Episode& e) { return e.study().sample_period_s(); })
      .def_property_readonly("num_dof",
                             [](const Episode& e) { return e.study().Vocabulary().size(); })
      .def_property_readonly("dof_names",
                             [](const Episode& e) { return e.study().Vocabulary().dof_names; })
      .def_property_readonly("first_trial", [](const Episode& e) { return e.study().first_trial; })
      .def_property_readonly("trials", [](const Episode& e) { return e.study().trials; })
      .def_property_readonly("state",
                             [](const Episode& e) {
                               return py::make_tuple(ToNumpy(e.stepper().state().xi),
                                                     ToNumpy(e.stepper().state().zeta));
                             })
      .def_property_readonly("measurement",
                             [](const Episode& e) {
                               return py::make_tuple(ToNumpy(e.stepper().measurement().xi),
                                                     ToNumpy(e.stepper().measurement().zeta));
                             })
      .def_property_readonly("reference", [](const Episode& e) { return e.stepper().reference(); })
      .def("apply", &Episode::Apply, py::arg("tau"))
      .def("result", &Episode::Result)
      .def("trace", &Episode::Trace);
}

}  // namespace
}  // namespace uvms::python

PYBIND11_MODULE(_uvmsbench, m) {
  using namespace uvms;          // NOLINT: the bindings name every type of the library
  using namespace uvms::python;  // NOLINT
  m.doc() = "uvmsbench's compiled core; use the package uvmsbench (docs/python.md).";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  // The JSON readers' nesting limit (common/json_reader.h), for the package's own json.dumps.
  m.attr("MAX_JSON_DEPTH") = kMaxJsonDepth;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });
  BindModel(m);
  BindFunctions(m);
  BindEpisode(m);
}
