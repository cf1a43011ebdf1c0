#pragma once
// Pieces every built-in law shares: the tracking error in xi coordinates, the map from a desired
// xi acceleration to tau through the nominal inverse dynamics, and the J^T map for laws that
// act as generalised forces in xi coordinates.

#include "controllers/controller.h"
#include "plant/kinematics.h"
#include "plant/types.h"
#include "plant/uvms_model.h"

namespace uvms {

/// Seed paper eq. 7, with xi_dot = J(xi) zeta (the paper writes xi_dot; the plant measures zeta).
struct TrackingError {
  DofVector e;      ///< xi_d - xi [m, rad]
  DofVector e_dot;  ///< xi_d_dot - J(xi) zeta [m/s, rad/s]
};

TrackingError ComputeTrackingError(const PlantState& measured, const Reference& reference);
/// The same from the attitude VehicleAttitude(measured.xi), taken once per step and shared with
/// InverseDynamicsInXi: the same bits.
TrackingError ComputeTrackingError(const VehicleAttitude& attitude, const PlantState& measured,
                                   const Reference& reference);

/// The torque that makes the nominal model accelerate at xi_ddot = xi_dd_ref, without forming
/// M_xi (docs/controllers.md#the-laws):
///   zeta_dot_ref = J^-1 (xi_dd_ref - J_dot zeta),  tau = ID_nominal(xi, zeta, zeta_dot_ref),
/// which equals the paper's M_xi xi_dd_ref + C_xi xi_dot + D_xi xi_dot + G_xi mapped by J^T.
/// The nominal model sees no current: a controller does not know it.
DofVector InverseDynamicsInXi(const UvmsModel& nominal, const PlantState& measured,
                              const DofVector& xi_dd_ref);
/// The same from the attitude VehicleAttitude(measured.xi): the same bits.
DofVector InverseDynamicsInXi(const UvmsModel& nominal, const VehicleAttitude& attitude,
                              const PlantState& measured, const DofVector& xi_dd_ref);

/// tau = J(xi)^T f_xi: a generalised force in xi coordinates (earth-frame force, Euler-angle
/// moments, joint torques) as the body-frame tau that does the same virtual work.
DofVector XiForceToTau(const DofVector& xi, const DofVector& f_xi);

}  // namespace uvms
