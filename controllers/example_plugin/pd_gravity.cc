// An example controller plugin: a law that is not built in, written only against the public
// controller API, loaded at run time with `uvmsbench --plugin
// libuvms_example_controller_plugin.so`.
//
// pd_gravity: PD in xi coordinates with full compensation of the nominal restoring forces
// (Takegaki & Arimoto 1981 for manipulators; Fossen 2011, sec. 12.2.5 for marine craft):
//   tau = J(xi)^T (kp e + kd e_dot) + g_nominal(xi).
// For a set point it is globally asymptotically stable on the nominal plant with any positive
// gains (the Lyapunov function 1/2 zeta^T M zeta + 1/2 e^T kp e); on a moving reference it lags
// by the unmodelled inertial and drag forces, which is what the model-based laws remove.

#include <memory>
#include <span>
#include <utility>

#include "controllers/pid.h"
#include "controllers/plugin.h"
#include "controllers/tracking.h"

namespace {

struct PdGravityParameters {
  /// proportional gain [N/m | N m/rad]
  /// for any arm: the vehicle's six DOFs, then one value for every joint (uvms::PerDof)
  uvms::DofVector kp =
      uvms::PerDof((uvms::Vector6() << 500, 1400, 2200, 150, 200, 250).finished(), 1);
  /// derivative gain [N s/m | N m s/rad]
  uvms::DofVector kd =
      uvms::PerDof((uvms::Vector6() << 500, 1400, 2200, 150, 200, 250).finished(), 1);

  static std::span<const uvms::ParameterField<PdGravityParameters>> Fields() {
    using P = PdGravityParameters;
    static const uvms::ParameterField<P> kFields[] = {uvms::XiStiffnessField(&P::kp),
                                                      uvms::XiDampingField(&P::kd)};
    return kFields;
  }
  bool operator==(const PdGravityParameters&) const = default;
};

/// tau = J^T (kp e + kd e_dot) + g_nominal(xi); no run-time state.
class PdGravityController final : public uvms::Controller {
 public:
  /// The registry checked `parameters` for the nominal model's DOFs, once, when the study was
  /// read; a caller in C++ checks them with uvms::Checked(p, NumDofOf(nominal), "pd_gravity").
  PdGravityController(const uvms::Checked<PdGravityParameters>& parameters,
                      std::shared_ptr<const uvms::UvmsModel> nominal)
      : Controller(std::move(nominal)), parameters_(*parameters) {}

 private:
  uvms::DofVector DoStep(double /*t*/, double /*dt*/, const uvms::PlantState& measured,
                         const uvms::Reference& reference) override {
    const uvms::TrackingError error = uvms::ComputeTrackingError(measured, reference);
    const uvms::DofVector f_xi =
        parameters_.kp.cwiseProduct(error.e) + parameters_.kd.cwiseProduct(error.e_dot);
    return uvms::XiForceToTau(measured.xi, f_xi) + nominal_model().Restoring(measured.xi);
  }

  PdGravityParameters parameters_;
};

void RegisterExampleControllers(uvms::ControllerRegistry& registry) {
  registry.Add(uvms::MakeControllerEntry<PdGravityController, PdGravityParameters>(
      "pd_gravity",
      "example plugin: PD in xi coordinates plus nominal restoring forces, "
      "tau = J^T (kp e + kd e_dot) + g(xi)"));
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(RegisterExampleControllers)
