#pragma once
// The plant as a first-order ODE in x = [xi; zeta] (16 states, PlantState::Stacked() in
// plant/types.h) with the input held:
//
//   x_dot = f(t, x) = [ J(xi) zeta                                   ]   (kinematics, Fossen 2.40)
//                     [ M(q)^-1 (tau - bias(xi, zeta, current(t)))   ]   (uvms_model.h)
//
// tau is constant over a sample (zero-order hold), so f is smooth between samples; the current
// is a C1 function of t (plant/ocean_current.h), so f is continuous in t. Allocation-free.

#include <Eigen/Core>

#include "plant/ocean_current.h"
#include "plant/uvms_model.h"

namespace uvms {

using Matrix16 = Eigen::Matrix<double, kStateSize, kStateSize>;

class PlantOde {
 public:
  /// Both are borrowed and must outlive the ODE; `current` may be null (still water).
  PlantOde(const UvmsModel& model, const OceanCurrent* current)
      : model_(model), current_(current) {}

  const UvmsModel& model() const { return model_; }
  const OceanCurrent* current() const { return current_; }

  CurrentSample CurrentAt(double t) const {
    return current_ != nullptr ? current_->Sample(t) : CurrentSample{};
  }

  /// f(t, x) for the held input tau [N, N m].
  Vector16 Derivative(double t, const Vector16& x, const Vector8& tau) const;

  /// df/dx at (t, x), with f = f(t, x) already known. Finite differences that exploit the
  /// plant's structure instead of perturbing all 16 states through the full dynamics:
  ///  - the positions x, y, z enter nowhere (gravity, buoyancy and the current are uniform in
  ///    space): their 3 columns are zero;
  ///  - the kinematic rows J(xi) zeta are linear in zeta: those 8x8 entries are J(xi) exactly;
  ///    only the three Euler-angle columns are differenced, through the cheap XiDot;
  ///  - M depends on q only, so for the zeta and Euler-angle columns
  ///    d(zeta_dot) = -M^-1 d(bias): one mass matrix and Cholesky factorisation serve 11
  ///    columns, which cost one RNEA bias each instead of a full forward dynamics;
  ///  - the two joint-angle columns, where M changes, use the forward dynamics.
  /// The cost is about one mass matrix + 12 RNEA passes, against 16 forward dynamics
  /// (16 x (mass matrix + RNEA + Cholesky)) for CVODE's internal difference quotient. Forward
  /// differences with step sqrt(eps) max(|x_j|, 1). A wrong structural assumption would slow
  /// the Newton iteration, never change the solution; a test compares this with a plain 16-column
  /// difference quotient.
  void Jacobian(double t, const Vector16& x, const Vector8& tau, const Vector16& f,
                Matrix16* jacobian) const;

  /// df/dx by plain forward differences over all 16 columns (the reference for tests).
  void DifferenceQuotientJacobian(double t, const Vector16& x, const Vector8& tau,
                                  const Vector16& f, Matrix16* jacobian) const;

 private:
  const UvmsModel& model_;
  const OceanCurrent* current_;
};

}  // namespace uvms
