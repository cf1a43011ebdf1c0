#include "python/python_controller.h"

#include <pybind11/numpy.h>

#include <pybind11_json/pybind11_json.hpp>
#include <stdexcept>
#include <utility>

#include "python/numpy_conversions.h"

namespace py = pybind11;

namespace uvms::python {
namespace {

// One Python law for one trial. The Python object lives and dies under the GIL; a factory that
// raised leaves `error_`, and the first Step() fails the trial with it, so that a broken Python
// constructor is the trial's failure and never the campaign's.
class PythonController final : public Controller {
 public:
  PythonController(std::string name, const py::object& factory, const nlohmann::json& resolved,
                   std::shared_ptr<const UvmsModel> nominal)
      : Controller(nominal), name_(std::move(name)) {
    py::gil_scoped_acquire gil;
    try {
      instance_ = factory(py::cast(resolved), ModelHandle{std::move(nominal)});
      if (!py::hasattr(instance_, "step")) {
        error_ = "the object the factory returned has no step(t, xi, zeta, reference)";
      }
    } catch (const py::error_already_set& e) {
      error_ = LastTracebackLine(e);
    }
  }

  ~PythonController() override {
    py::gil_scoped_acquire gil;
    instance_ = py::object();
  }

 private:
  DofVector DoStep(double t, double /*dt*/, const PlantState& measured,
                   const Reference& reference) override {
    py::gil_scoped_acquire gil;
    if (!error_.empty()) throw std::runtime_error("python controller '" + name_ + "': " + error_);
    try {
      const py::object tau =
          instance_.attr("step")(t, ToNumpy(measured.xi), ToNumpy(measured.zeta),
                                 py::cast(reference, py::return_value_policy::copy));
      return FromNumpy(tau, static_cast<int>(measured.xi.size()),
                       "python controller '" + name_ + "': step() returned");
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(LastTracebackLine(e));
    }
  }

  void DoReset() override {
    py::gil_scoped_acquire gil;
    if (!error_.empty() || !py::hasattr(instance_, "reset")) return;
    try {
      instance_.attr("reset")();
    } catch (const py::error_already_set& e) {
      error_ = LastTracebackLine(e);
    }
  }

  std::string name_;
  py::object instance_;
  std::string error_;  ///< why the law cannot run; empty when it can
};

}  // namespace

std::string LastTracebackLine(const py::error_already_set& error) {
  // traceback.format_exception_only ends with "Type: message\n": the line a user reads first.
  try {
    const py::list lines =
        py::module_::import("traceback").attr("format_exception_only")(error.type(), error.value());
    std::string last = lines.empty() ? "" : py::str(lines[lines.size() - 1]).cast<std::string>();
    while (!last.empty() && (last.back() == '\n' || last.back() == ' ')) last.pop_back();
    return last.empty() ? std::string(error.what()) : last;
  } catch (const py::error_already_set&) {
    return error.what();
  }
}

ControllerEntry MakePythonControllerEntry(std::string name, std::string summary,
                                          std::vector<ParameterDescription> parameters,
                                          py::object factory) {
  // The factory is shared by every trial's controller; the last copy is released under the GIL.
  auto shared_factory =
      std::shared_ptr<py::object>(new py::object(std::move(factory)), [](py::object* f) {
        py::gil_scoped_acquire gil;
        delete f;
      });
  ControllerEntry entry{.name = name,
                        .summary = std::move(summary),
                        .parameters = std::move(parameters),
                        .factory = nullptr};
  // Bound once per study entry; each trial hands the factory its own dict of the resolved
  // parameters, so that a law that changes it changes no other trial.
  entry.factory = [name, shared_factory](const ResolvedParameters& resolved) {
    return ControllerEntry::Maker(
        [name, shared_factory, params = resolved.json()](
            std::shared_ptr<const UvmsModel> nominal) -> std::unique_ptr<Controller> {
          return std::make_unique<PythonController>(name, *shared_factory, params,
                                                    std::move(nominal));
        });
  };
  return entry;
}

}  // namespace uvms::python
