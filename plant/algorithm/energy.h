#pragma once
// The plant's energies, for the energy tests (tests/plant/dynamics_test.cc: with drag and input
// off the total is conserved, with drag on it never increases):
//   kinetic   T = 1/2 zeta^T M_RB zeta + 1/2 nu_r^T M_A nu_r + sum_i 1/2 v_r,i^T M_A,i v_r,i,
//             the rigid bodies plus the added masses' fluid energy in the velocities relative to
//             the fluid (the vehicle's at its origin, a strip's at its centre) [J];
//   potential V = sum_b (B_b z_B,b - W_b z_G,b), z down in E [J].

#include "plant/algorithm/tree.h"
#include "plant/types.h"

namespace uvms::internal {

double KineticEnergy(const Tree& tree, const DofVector& xi, const DofVector& zeta,
                     const CurrentSample& current);

double PotentialEnergy(const Tree& tree, const DofVector& xi);

}  // namespace uvms::internal
