#pragma once
// A controller for the fault-injection plugins of tests/faults/: a stable law that turns faulty
// from a chosen time on, so that a test knows exactly at which sample and why a trial must end.
//
// Before fault_from_s it is pd_gravity (controllers/example_plugin/):
//   tau = J(xi)^T (kp e + kd e_dot) + g_nominal(xi),
// which holds the paper's helix for the few seconds a test runs. From fault_from_s on, every
// Step() misbehaves as kFault says. Each plugin compiles its own copy of this header.

#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>

#include "controllers/pid.h"
#include "controllers/plugin.h"
#include "controllers/tracking.h"

namespace uvms::fault_plugins {

/// What the controller does from fault_from_s on.
enum class Fault {
  kThrow,               ///< Step() throws std::runtime_error(kThrowMessage)
  kThrowNonStd,         ///< Step() throws kNonStdThrowMessage itself, a const char*
  kNonFiniteTorque,     ///< DoStep() returns a tau whose every entry is NaN
  kThrowInConstructor,  ///< the constructor throws std::runtime_error(kConstructorThrowMessage)
};

/// The what() of the kThrow fault, which the trial must record verbatim.
inline constexpr const char* kThrowMessage = "fault_throw: Step throws on purpose";
/// The what() of the kThrowInConstructor fault: every trial of the law fails before its first
/// step, with this in its reason.
inline constexpr const char* kConstructorThrowMessage =
    "fault_throw_construct: the constructor throws on purpose";
/// What the kThrowNonStd fault throws: a bare string, as hand-written C++ sometimes does, which
/// no catch of std::exception sees.
inline constexpr const char* kNonStdThrowMessage = "fault_throw_non_std: a bare string";

struct FaultParameters {
  /// proportional gain [N/m | N m/rad]
  DofVector kp = PerDof((Vector6() << 500, 1400, 2200, 150, 200, 250).finished(), 1);
  /// derivative gain [N s/m | N m s/rad]
  DofVector kd = PerDof((Vector6() << 500, 1400, 2200, 150, 200, 250).finished(), 1);
  /// the first control instant at which the fault acts; 0 = from the first step [s]
  double fault_from_s = 0.0;

  static std::span<const ParameterField<FaultParameters>> Fields() {
    using P = FaultParameters;
    static const ParameterField<P> kFields[] = {
        XiStiffnessField(&P::kp),
        XiDampingField(&P::kd),
        // A test switch, not a gain: the tuner must leave it alone.
        {.name = "fault_from_s",
         .unit = "s",
         .meaning = "first control instant at which the fault acts",
         .lower = 0.0,
         .upper = 1e5,
         .tunable = false,
         .member = &P::fault_from_s}};
    return kFields;
  }
  bool operator==(const FaultParameters&) const = default;
};

template <Fault kFault>
class FaultController final : public Controller {
 public:
  FaultController(const Checked<FaultParameters>& parameters,
                  std::shared_ptr<const UvmsModel> nominal)
      : Controller(std::move(nominal)), parameters_(*parameters) {
    if constexpr (kFault == Fault::kThrowInConstructor) {
      throw std::runtime_error(kConstructorThrowMessage);
    }
  }

 private:
  DofVector DoStep(double t, double /*dt*/, const PlantState& measured,
                   const Reference& reference) override {
    if (t >= parameters_.fault_from_s) {
      if constexpr (kFault == Fault::kThrow) throw std::runtime_error(kThrowMessage);
      if constexpr (kFault == Fault::kThrowNonStd) throw kNonStdThrowMessage;
      return DofVector::Constant(measured.xi.size(), std::numeric_limits<double>::quiet_NaN());
    }
    const TrackingError error = ComputeTrackingError(measured, reference);
    const DofVector f_xi =
        parameters_.kp.cwiseProduct(error.e) + parameters_.kd.cwiseProduct(error.e_dot);
    return XiForceToTau(measured.xi, f_xi) + nominal_model().Restoring(measured.xi);
  }

  FaultParameters parameters_;
};

/// The registry entry of FaultController<kFault> under `name`.
template <Fault kFault>
ControllerEntry MakeFaultEntry(std::string name, std::string summary) {
  return MakeControllerEntry<FaultController<kFault>, FaultParameters>(std::move(name),
                                                                       std::move(summary));
}

}  // namespace uvms::fault_plugins
