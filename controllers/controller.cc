#include "controllers/controller.h"

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "common/json_reader.h"
#include "plant/kinematics.h"

namespace uvms {
namespace {

// Only reached on the error path (after AllFinite below), so building the message may allocate.
void RequireFinite(const DofVector& v, const char* name, int num_dof) {
  if (v.size() != num_dof) {
    throw std::invalid_argument(std::string("Controller::Step: ") + name + " has " +
                                std::to_string(v.size()) + " entries, the nominal model " +
                                std::to_string(num_dof) + " (6 + n)");
  }
  for (int i = 0; i < num_dof; ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string("Controller::Step: ") + name + "[" +
                                  std::to_string(i) + "] = " + FormatNumber(v[i]) +
                                  " is not finite");
    }
  }
}

// True when every vector has num_dof entries, all finite: x * 0 is +-0 for a finite x and NaN for
// an infinite or NaN one, so the sum of them all is +-0 exactly when every entry is finite. One
// pass, no branch per entry; RequireFinite only runs to name the offender.
bool AllFinite(std::initializer_list<const DofVector*> vectors, int num_dof) {
  double probe = 0.0;
  for (const DofVector* v : vectors) {
    if (v->size() != num_dof) return false;
    for (int i = 0; i < num_dof; ++i) probe += (*v)[i] * 0.0;
  }
  return probe == 0.0;
}

}  // namespace

int NumDofOf(const std::shared_ptr<const UvmsModel>& nominal) {
  if (!nominal) throw std::invalid_argument("Controller: the nominal model is null");
  return nominal->num_dof();
}

Controller::Controller(std::shared_ptr<const UvmsModel> nominal)
    : nominal_(std::move(nominal)), sliding_variable_(DofVector::Zero(NumDofOf(nominal_))) {}

void Controller::DeclareSlidingSurface(std::optional<DofVector> boundary_layer) {
  has_sliding_surface_ = true;
  boundary_layer_ = std::move(boundary_layer);
}

void Controller::Reset() {
  has_previous_step_ = false;
  previous_t_ = 0.0;
  sliding_variable_.setZero();
  DoReset();
}

DofVector Controller::Step(double t, const PlantState& measured, const Reference& reference) {
  if (!std::isfinite(t)) {
    throw std::invalid_argument("Controller::Step: t = " + FormatNumber(t) + " is not finite");
  }
  const int n = nominal_->num_dof();
  if (!AllFinite({&measured.xi, &measured.zeta, &reference.xi_d, &reference.xi_d_dot,
                  &reference.xi_d_ddot},
                 n)) {
    // Name the first offender, in this order.
    RequireFinite(measured.xi, "measured.xi", n);
    RequireFinite(measured.zeta, "measured.zeta", n);
    RequireFinite(reference.xi_d, "reference.xi_d", n);
    RequireFinite(reference.xi_d_dot, "reference.xi_d_dot", n);
    RequireFinite(reference.xi_d_ddot, "reference.xi_d_ddot", n);
  }
  if (has_previous_step_ && t < previous_t_) {
    throw std::invalid_argument("Controller::Step: t = " + FormatNumber(t) +
                                " s is before the previous step's t = " +
                                FormatNumber(previous_t_) + " s; call Reset() to restart");
  }
  // Every law here works in xi coordinates, whose Euler-rate map is singular at theta = +-90 deg:
  // refuse there rather than return a huge but finite tau.
  if (IsNearEulerSingularity(measured.xi)) {
    throw std::domain_error(
        "Controller::Step: Euler singularity, theta = " + FormatNumber(measured.xi[4]) +
        " rad (|cos theta| <= " + FormatNumber(kEulerSingularityCosine) + ")");
  }
  const double dt = has_previous_step_ ? t - previous_t_ : 0.0;
  const DofVector tau = DoStep(t, dt, measured, reference);
  if (!tau.allFinite()) {
    throw std::domain_error("Controller::Step: the control law produced a non-finite tau at t = " +
                            FormatNumber(t) + " s");
  }
  has_previous_step_ = true;
  previous_t_ = t;
  return tau;
}

}  // namespace uvms
