#pragma once
// Vehicle kinematics (Fossen 2011, Handbook of Marine Craft Hydrodynamics, eqs. 2.18, 2.28-2.29):
//   eta_dot = J(eta) nu,  J = blockdiag(R_zyx(phi, theta, psi), T_zyx(phi, theta)),
// extended to the arm by the identity: xi_dot = J(xi) zeta with J = blockdiag(R, T, I_n).
// T_zyx is singular at theta = +-90 deg.

#include "plant/types.h"

namespace uvms {

/// Rotation from V to E, R = Rz(psi) Ry(theta) Rx(phi) [-].
Matrix3 RotationZyx(double phi, double theta, double psi);

/// Maps body angular velocity [p q r] to ZYX Euler-angle rates [rad/s].
Matrix3 EulerRateMatrix(double phi, double theta);

/// Inverse of EulerRateMatrix; finite everywhere.
Matrix3 InverseEulerRateMatrix(double phi, double theta);

/// The cross-product matrix: Skew(a) b = a x b [units of a].
Matrix3 Skew(const Vector3& a);

/// Rotation by angle about a unit axis (Rodrigues: I + sin(angle) S + (1 - cos(angle)) S^2,
/// S = S(axis); Featherstone 2008, eq. 2.4 transposed to rotate child axes into the parent) [-].
Matrix3 AxisRotation(const Vector3& axis, double angle);

/// AxisRotation(e_k, angle) for k = 0, 1, 2 (the unit axes x, y, z), written without the zeros
/// of S: the same bits as AxisRotation for every finite angle, AxisRotation's own NaNs otherwise
/// (tests/plant/kinematics_test.cc, UnitAxisRotationIsBitIdentical) [-].
Matrix3 UnitAxisRotation(int k, double angle);

/// |cos(theta)| below this is treated as the Euler singularity [-].
inline constexpr double kEulerSingularityCosine = 1e-6;
bool IsNearEulerSingularity(const DofVector& xi);

/// The vehicle's attitude terms of one xi, taken once for every map below that needs them (a
/// controller step uses four): the sines and cosines of phi, theta, psi and R_EV = RotationZyx.
/// The same libm calls on the same arguments and the same expressions as the functions taking
/// xi, so the overloads taking a VehicleAttitude return the same bits.
struct VehicleAttitude {
  explicit VehicleAttitude(const DofVector& xi);
  double theta;   ///< xi[4] [rad], for tan(theta)
  double cf, sf;  ///< cos, sin of phi [-]
  double ct, st;  ///< of theta [-]
  double cp, sp;  ///< of psi [-]
  Matrix3 R_EV;   ///< RotationZyx(phi, theta, psi) [-]
};

/// J(xi), (6 + n) x (6 + n) block diagonal, n = xi.size() - 6.
DofMatrix KinematicJacobian(const DofVector& xi);

/// xi_dot = J(xi) zeta, without forming J.
DofVector XiDot(const DofVector& xi, const DofVector& zeta);

/// zeta = J(xi)^-1 xi_dot, without forming J.
DofVector ZetaFromXiDot(const DofVector& xi, const DofVector& xi_dot);

/// d/dt(J(xi)) zeta, the velocity-product part of xi_ddot = J zeta_dot + J_dot zeta.
DofVector KinematicJacobianDotTimesZeta(const DofVector& xi, const DofVector& zeta);

/// The three maps above from an attitude taken once, VehicleAttitude(xi): the same bits.
DofVector XiDot(const VehicleAttitude& attitude, const DofVector& zeta);
DofVector ZetaFromXiDot(const VehicleAttitude& attitude, const DofVector& xi_dot);
DofVector KinematicJacobianDotTimesZeta(const VehicleAttitude& attitude, const DofVector& zeta);

}  // namespace uvms
