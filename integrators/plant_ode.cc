#include "integrators/plant_ode.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "plant/kinematics.h"

namespace uvms {

namespace {

// Forward-difference step for a state component, sqrt(eps) max(|x|, 1), rounded so that
// (x + h) - x == h exactly and the quotient divides by the step actually taken.
double DifferenceStep(double x) {
  constexpr double kSqrtEpsilon = 0x1p-26;  // sqrt(2^-52)
  const double h = kSqrtEpsilon * std::max(std::abs(x), 1.0);
  return (x + h) - x;
}

}  // namespace

Vector16 PlantOde::Derivative(double t, const Vector16& x, const Vector8& tau) const {
  const auto [xi, zeta] = PlantState::FromStacked(x);
  Vector16 f;
  f.head<kNumDof>() = XiDot(xi, zeta);
  f.tail<kNumDof>() = model_.ForwardDynamics(xi, zeta, tau, CurrentAt(t));
  return f;
}

void PlantOde::Jacobian(double t, const Vector16& x, const Vector8& tau, const Vector16& f,
                        Matrix16* jacobian) const {
  Matrix16& jac = *jacobian;
  jac.setZero();
  const auto [xi, zeta] = PlantState::FromStacked(x);
  const CurrentSample current = CurrentAt(t);

  jac.block<kNumDof, kNumDof>(0, kNumDof) = KinematicJacobian(xi);

  const Eigen::LLT<Matrix8> mass(model_.MassMatrix(xi));
  const Vector8 bias = model_.Bias(xi, zeta, current);
  // Columns 3..5 (Euler angles) and 8..15 (zeta): d(zeta_dot) = -M^-1 d(bias).
  Eigen::Matrix<double, kNumDof, 3 + kNumDof> bias_difference;
  for (int j = 3; j < 6; ++j) {
    Vector8 xi_p = xi;
    const double h = DifferenceStep(xi[j]);
    xi_p[j] += h;
    jac.block<kNumDof, 1>(0, j) = (XiDot(xi_p, zeta) - f.head<kNumDof>()) / h;
    bias_difference.col(j - 3) = (model_.Bias(xi_p, zeta, current) - bias) / h;
  }
  for (int j = 0; j < kNumDof; ++j) {
    Vector8 zeta_p = zeta;
    const double h = DifferenceStep(zeta[j]);
    zeta_p[j] += h;
    bias_difference.col(3 + j) = (model_.Bias(xi, zeta_p, current) - bias) / h;
  }
  const Eigen::Matrix<double, kNumDof, 3 + kNumDof> acceleration_difference =
      -mass.solve(bias_difference);
  jac.block<kNumDof, 3>(kNumDof, 3) = acceleration_difference.leftCols<3>();
  jac.block<kNumDof, kNumDof>(kNumDof, kNumDof) = acceleration_difference.rightCols<kNumDof>();
  // Columns 6, 7 (joint angles): M(q) changes, so difference the whole forward dynamics. The
  // kinematic rows do not depend on q.
  for (int j = 6; j < kNumDof; ++j) {
    Vector8 xi_p = xi;
    const double h = DifferenceStep(xi[j]);
    xi_p[j] += h;
    jac.block<kNumDof, 1>(kNumDof, j) =
        (model_.ForwardDynamics(xi_p, zeta, tau, current) - f.tail<kNumDof>()) / h;
  }
}

void PlantOde::DifferenceQuotientJacobian(double t, const Vector16& x, const Vector8& tau,
                                          const Vector16& f, Matrix16* jacobian) const {
  for (int j = 0; j < kStateSize; ++j) {
    Vector16 x_p = x;
    const double h = DifferenceStep(x[j]);
    x_p[j] += h;
    jacobian->col(j) = (Derivative(t, x_p, tau) - f) / h;
  }
}

}  // namespace uvms
