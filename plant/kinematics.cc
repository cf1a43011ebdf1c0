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

DofVector XiDot(const DofVector& xi, const DofVector& zeta) {
  const EulerTrig e(xi[3], xi[4], xi[5]);
  DofVector xi_dot(xi.size());
  xi_dot.head<3>() = Rotation(e) * zeta.head<3>();
  xi_dot.segment<3>(3) = EulerRate(e.cf, e.sf, e.ct, std::tan(xi[4])) * zeta.segment<3>(3);
  JointPart(xi_dot) = JointPart(zeta);
  return xi_dot;
}

DofVector ZetaFromXiDot(const DofVector& xi, const DofVector& xi_dot) {
  const EulerTrig e(xi[3], xi[4], xi[5]);
  DofVector zeta(xi.size());
  zeta.head<3>() = Rotation(e).transpose() * xi_dot.head<3>();
  zeta.segment<3>(3) = InverseEulerRate(e.cf, e.sf, e.ct, e.st) * xi_dot.segment<3>(3);
  JointPart(zeta) = JointPart(xi_dot);
  return zeta;
}

DofVector KinematicJacobianDotTimesZeta(const DofVector& xi, const DofVector& zeta) {
  const EulerTrig e(xi[3], xi[4], xi[5]);
  const Vector3 v = zeta.head<3>();
  const Vector3 w = zeta.segment<3>(3);
  // R_dot = R S(w), so R_dot v = R (w x v).
  DofVector out = DofVector::Zero(xi.size());
  out.head<3>() = Rotation(e) * w.cross(v);
  // T_dot w = (dT/dphi phi_dot + dT/dtheta theta_dot) w, with [phi_dot theta_dot] = (T w)(0:2).
  const double cf = e.cf, sf = e.sf;
  const double ct = e.ct, st = e.st, tt = st / ct;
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
