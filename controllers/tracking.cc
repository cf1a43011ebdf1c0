#include "controllers/tracking.h"

#include "plant/kinematics.h"

namespace uvms {

TrackingError ComputeTrackingError(const PlantState& measured, const Reference& reference) {
  return ComputeTrackingError(VehicleAttitude(measured.xi), measured, reference);
}

TrackingError ComputeTrackingError(const VehicleAttitude& attitude, const PlantState& measured,
                                   const Reference& reference) {
  return {.e = reference.xi_d - measured.xi,
          .e_dot = reference.xi_d_dot - XiDot(attitude, measured.zeta)};
}

DofVector InverseDynamicsInXi(const UvmsModel& nominal, const PlantState& measured,
                              const DofVector& xi_dd_ref) {
  return InverseDynamicsInXi(nominal, VehicleAttitude(measured.xi), measured, xi_dd_ref);
}

DofVector InverseDynamicsInXi(const UvmsModel& nominal, const VehicleAttitude& attitude,
                              const PlantState& measured, const DofVector& xi_dd_ref) {
  const DofVector zeta_dot_ref =
      ZetaFromXiDot(attitude, xi_dd_ref - KinematicJacobianDotTimesZeta(attitude, measured.zeta));
  return nominal.InverseDynamics(attitude, measured.xi, measured.zeta, zeta_dot_ref);
}

DofVector XiForceToTau(const DofVector& xi, const DofVector& f_xi) {
  // J is block diagonal, so J^T f never needs the full (6 + n) x (6 + n) product.
  DofVector tau(xi.size());
  tau.head<3>() = RotationZyx(xi[3], xi[4], xi[5]).transpose() * f_xi.head<3>();
  tau.segment<3>(3) = EulerRateMatrix(xi[3], xi[4]).transpose() * f_xi.segment<3>(3);
  JointPart(tau) = JointPart(f_xi);
  return tau;
}

}  // namespace uvms
