#include "controllers/tracking.h"

#include "plant/kinematics.h"

namespace uvms {

TrackingError ComputeTrackingError(const PlantState& measured, const Reference& reference) {
  return {.e = reference.xi_d - measured.xi,
          .e_dot = reference.xi_d_dot - XiDot(measured.xi, measured.zeta)};
}

Vector8 InverseDynamicsInXi(const UvmsModel& nominal, const PlantState& measured,
                            const Vector8& xi_dd_ref) {
  const Vector8 zeta_dot_ref = ZetaFromXiDot(
      measured.xi, xi_dd_ref - KinematicJacobianDotTimesZeta(measured.xi, measured.zeta));
  return nominal.InverseDynamics(measured.xi, measured.zeta, zeta_dot_ref);
}

Vector8 XiForceToTau(const Vector8& xi, const Vector8& f_xi) {
  // J is block diagonal, so J^T f never needs the full 8x8 product.
  Vector8 tau;
  tau.head<3>() = RotationZyx(xi[3], xi[4], xi[5]).transpose() * f_xi.head<3>();
  tau.segment<3>(3) = EulerRateMatrix(xi[3], xi[4]).transpose() * f_xi.segment<3>(3);
  tau.tail<2>() = f_xi.tail<2>();
  return tau;
}

}  // namespace uvms
