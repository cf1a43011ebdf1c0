#include "plant/kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

namespace uvms {

namespace {

// The sines and cosines of the ZYX Euler angles, taken once by the calls below that need several
// of them: the same libm calls on the same arguments, so the same bits as separate calls.
struct EulerTrig {
  EulerTrig(double phi, double theta, double psi)
      : cf(std::cos(phi)),
        sf(std::sin(phi)),
        ct(std::cos(theta)),
        st(std::sin(theta)),
        cp(std::cos(psi)),
        sp(std::sin(psi)) {}
  double cf, sf, ct, st, cp, sp;
};

// R_EV, T and T^-1 from the sines and cosines (c/s: cos/sin of phi f, theta t, psi p).
Matrix3 Rotation(double cf, double sf, double ct, double st, double cp, double sp) {
  Matrix3 R;
  R << cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,  //
      sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,   //
      -st, ct * sf, ct * cf;
  return R;
}
Matrix3 Rotation(const EulerTrig& e) { return Rotation(e.cf, e.sf, e.ct, e.st, e.cp, e.sp); }

// tt = tan(theta), from std::tan (not st / ct: that rounds differently).
Matrix3 EulerRate(double cf, double sf, double ct, double tt) {
  Matrix3 T;
  T << 1.0, sf * tt, cf * tt,  //
      0.0, cf, -sf,            //
      0.0, sf / ct, cf / ct;
  return T;
}

Matrix3 InverseEulerRate(double cf, double sf, double ct, double st) {
  Matrix3 Ti;
  Ti << 1.0, 0.0, -st,   //
      0.0, cf, ct * sf,  //
      0.0, -sf, ct * cf;
  return Ti;
}

}  // namespace

Matrix3 Skew(const Vector3& a) {
  Matrix3 S;
  S << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return S;
}

Matrix3 AxisRotation(const Vector3& axis, double angle) {
  const Matrix3 S = Skew(axis);
  return Matrix3::Identity() + std::sin(angle) * S + (1.0 - std::cos(angle)) * S * S;
}

Matrix3 UnitAxisRotation(int k, double angle) {
  const double s = std::sin(angle), c = std::cos(angle);
  if (!std::isfinite(s) || !std::isfinite(c)) return AxisRotation(Vector3::Unit(k), angle);
  // AxisRotation's entries with S = S(e_k): the diagonal off the axis is 1 + (-(1 - c)), the two
  // rotating entries 0 + s and 0 - s (which round -0 to +0 as the sum there does), every other
  // entry +0 or 1 exactly.
  const double d = 1.0 + -(1.0 - c), plus = 0.0 + s, minus = 0.0 - s;
  Matrix3 R;
  switch (k) {
    case 0:
      R << 1.0, 0.0, 0.0,  //
          0.0, d, minus,   //
          0.0, plus, d;
      break;
    case 1:
      R << d, 0.0, plus,  //
          0.0, 1.0, 0.0,  //
          minus, 0.0, d;
      break;
    default:
      R << d, minus, 0.0,  //
          plus, d, 0.0,    //
          0.0, 0.0, 1.0;
      break;
  }
  return R;
}

Matrix3 RotationZyx(double phi, double theta, double psi) {
  return Rotation(EulerTrig(phi, theta, psi));
}

Matrix3 EulerRateMatrix(double phi, double theta) {
  return EulerRate(std::cos(phi), std::sin(phi), std::cos(theta), std::tan(theta));
}

Matrix3 InverseEulerRateMatrix(double phi, double theta) {
  return InverseEulerRate(std::cos(phi), std::sin(phi), std::cos(theta), std::sin(theta));
}

bool IsNearEulerSingularity(const DofVector& xi) {
  return !(std::abs(std::cos(xi[4])) > kEulerSingularityCosine);
}

DofMatrix KinematicJacobian(const DofVector& xi) {
  const Eigen::Index n = xi.size();
  DofMatrix J = DofMatrix::Identity(n, n);
  J.block<3, 3>(0, 0) = RotationZyx(xi[3], xi[4], xi[5]);
  J.block<3, 3>(3, 3) = EulerRateMatrix(xi[3], xi[4]);
  return J;
}

VehicleAttitude::VehicleAttitude(const DofVector& xi) : theta(xi[4]) {
  const EulerTrig e(xi[3], xi[4], xi[5]);
  cf = e.cf;
  sf = e.sf;
  ct = e.ct;
  st = e.st;
  cp = e.cp;
  sp = e.sp;
  R_EV = Rotation(e);
}

DofVector XiDot(const DofVector& xi, const DofVector& zeta) {
  return XiDot(VehicleAttitude(xi), zeta);
}

DofVector ZetaFromXiDot(const DofVector& xi, const DofVector& xi_dot) {
  return ZetaFromXiDot(VehicleAttitude(xi), xi_dot);
}

DofVector KinematicJacobianDotTimesZeta(const DofVector& xi, const DofVector& zeta) {
  return KinematicJacobianDotTimesZeta(VehicleAttitude(xi), zeta);
}

DofVector XiDot(const VehicleAttitude& a, const DofVector& zeta) {
  DofVector xi_dot(zeta.size());
  xi_dot.head<3>() = a.R_EV * zeta.head<3>();
  xi_dot.segment<3>(3) = EulerRate(a.cf, a.sf, a.ct, std::tan(a.theta)) * zeta.segment<3>(3);
  JointPart(xi_dot) = JointPart(zeta);
  return xi_dot;
}

DofVector ZetaFromXiDot(const VehicleAttitude& a, const DofVector& xi_dot) {
  DofVector zeta(xi_dot.size());
  zeta.head<3>() = a.R_EV.transpose() * xi_dot.head<3>();
  zeta.segment<3>(3) = InverseEulerRate(a.cf, a.sf, a.ct, a.st) * xi_dot.segment<3>(3);
  JointPart(zeta) = JointPart(xi_dot);
  return zeta;
}

DofVector KinematicJacobianDotTimesZeta(const VehicleAttitude& a, const DofVector& zeta) {
  const Vector3 v = zeta.head<3>();
  const Vector3 w = zeta.segment<3>(3);
  // R_dot = R S(w), so R_dot v = R (w x v).
  DofVector out = DofVector::Zero(zeta.size());
  out.head<3>() = a.R_EV * w.cross(v);
  // T_dot w = (dT/dphi phi_dot + dT/dtheta theta_dot) w, with [phi_dot theta_dot] = (T w)(0:2).
  const double cf = a.cf, sf = a.sf;
  const double ct = a.ct, st = a.st, tt = st / ct;
  const double sec2 = 1.0 / (ct * ct);
  const double phi_dot = w[0] + sf * tt * w[1] + cf * tt * w[2];
  const double theta_dot = cf * w[1] - sf * w[2];
  const double q = w[1], r = w[2];
  out[3] = (cf * tt * q - sf * tt * r) * phi_dot + (sf * sec2 * q + cf * sec2 * r) * theta_dot;
  out[4] = (-sf * q - cf * r) * phi_dot;
  out[5] =
      (cf / ct * q - sf / ct * r) * phi_dot + (sf * st * sec2 * q + cf * st * sec2 * r) * theta_dot;
  return out;
}

}  // namespace uvms
