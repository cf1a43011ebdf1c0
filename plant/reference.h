#pragma once
// The desired trajectory at one instant: what a reference trajectory produces and a controller
// tracks. It lives in the plant layer, below both, so that the trajectories (studies/reference)
// and the controllers share this one type without depending on each other.

#include "plant/types.h"

namespace uvms {

/// xi_d and its first two time derivatives at one instant, ordered like xi
/// (x y z [m], phi theta psi [rad], q1 q2 [rad]).
struct Reference {
  Vector8 xi_d = Vector8::Zero();       ///< [m, rad]
  Vector8 xi_d_dot = Vector8::Zero();   ///< [m/s, rad/s]
  Vector8 xi_d_ddot = Vector8::Zero();  ///< [m/s^2, rad/s^2]
};

}  // namespace uvms
