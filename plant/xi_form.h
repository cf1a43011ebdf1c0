#pragma once
// The seed paper's eq. 4 in xi coordinates, derived from the zeta form (Fossen 2011, eq. 7.200):
//   M_xi(xi) xi_ddot + C_xi xi_dot + D_xi xi_dot + G_xi = tau_xi,   tau_xi = J^-T tau,
//   M_xi = J^-T M J^-1,  (C_xi + D_xi) xi_dot = J^-T (bias - g - M J^-1 J_dot zeta),
//   G_xi = J^-T g.

#include "plant/uvms_model.h"

namespace uvms {

struct XiFormDynamics {
  Matrix8 mass;                                 ///< M_xi
  Vector8 coriolis_and_drag = Vector8::Zero();  ///< C_xi xi_dot + D_xi xi_dot
  Vector8 restoring = Vector8::Zero();          ///< G_xi
};

/// Throws std::domain_error at the Euler singularity.
XiFormDynamics ComputeXiForm(const UvmsModel& model, const Vector8& xi, const Vector8& zeta,
                             const CurrentSample& current = {});

}  // namespace uvms
