#pragma once
// A controller written in Python, registered under a name beside the built-in laws, so that
// any study, `run` and `tune` use it exactly like them (docs/python.md).
//
// The Python side is a factory, usually a class: factory(params, model) returns an object with
//   step(t, xi, zeta, reference) -> tau     (numpy arrays of 6 + n; reference.xi_d, .xi_d_dot,
//                                            .xi_d_ddot)
//   reset()                                 (optional)
// where params is the resolved parameter dict (the registered descriptions' defaults filled in,
// bounds checked) and model the controller's nominal model (a uvmsbench.Model; perturbed when
// the study's model mismatch is on). Every call into Python holds the GIL, so Python laws run
// one at a time whatever --threads says; the trial loop is unchanged, so common random numbers
// hold and a Python law sees the same trials as the built-ins.
//
// An exception raised in Python (in the factory, step or reset) fails that trial only: its
// reason is the last line of the Python traceback, e.g. "ZeroDivisionError: division by zero".

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "plant/uvms_model.h"

namespace uvms::python {

/// The last line of the traceback of the Python exception being handled, "Type: message".
std::string LastTracebackLine(const pybind11::error_already_set& error);

/// The registry entry of a Python controller: `factory` as above, `parameters` described as
/// the built-ins' are (ParameterDescription). Needs the GIL.
ControllerEntry MakePythonControllerEntry(std::string name, std::string summary,
                                          std::vector<ParameterDescription> parameters,
                                          pybind11::object factory);

/// Wraps a nominal model for Python without copying it (uvmsbench.Model).
struct ModelHandle {
  std::shared_ptr<const UvmsModel> model;
};

}  // namespace uvms::python
