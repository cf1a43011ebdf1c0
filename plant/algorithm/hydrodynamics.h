#pragma once
// The hydrodynamic body forces that the recursive Newton-Euler algorithm (rnea.h) adds to the
// rigid bodies' between its forward and its backward pass. Each body's force is in its own frame,
// [linear; angular], and enters as part of what the body needs to move as it does (an added mass,
// a drag; the Froude-Krylov force with the opposite sign, since the fluid gives it).
//
// Vehicle (Fossen 2011 eq. 7.190; Antonelli 2014, ch. 2), in the relative velocity
//   nu_r = nu - [R^T v_c; 0],   nu_r_dot = nu_dot - [R^T a_c - omega x R^T v_c; 0]:
//   f_0 += M_A nu_r_dot + nu_r x* (M_A nu_r) + D(nu_r) nu_r
// with Kirchhoff's added-mass Coriolis C_A(nu_r) nu_r = nu_r x* (M_A nu_r), including the Munk
// moment (equal to Fossen's m2c(M_A, nu_r) nu_r), and D(nu_r) nu_r = diag(d_l,i + d_i |nu_r,i|)
// nu_r, linear plus quadratic drag, dissipative (Fossen 2021 eq. 6.61; seed paper eq. 6 with the
// signs of Table 2 made consistent; d_l = 0 there).
//
// Strip theory of the links (ModelParameters::arm_hydrodynamics, links with a StripParameters;
// Morison form per unit length, DNV-RP-C205 (2010) sec. 6.1-6.3, C_d and C_a of a circular
// cylinder in its sec. 6.7 and 6.9). Link i's cylinder runs from r_0 = start along the unit axis
// e for L; with P = I - e e^T and the added mass per unit length m_a = C_a rho pi D^2 / 4,
//
//   M_A,i = sum_j w_j L/2 m_a [P, -P S(r_j); S(r_j) P, -S(r_j) P S(r_j)]
//                                             spatial added mass in the link frame, Gauss-Legendre
//                                             points r_j = r_0 + L/2 (1 + s_j) e (exact: the
//                                             integrand is quadratic in r)
//   f_A,i = M_A,i (a_i - a_f,i) + v_r,i x* (M_A,i v_r,i)
//                                             Kirchhoff form, as the vehicle's; v_r,i = v_i -
//                                             [R_i^T v_f; 0] with v_f the fluid velocity at the
//                                             strip's centre, a_f,i = [R_i^T a_f - omega_i x
//                                             R_i^T v_f; 0]; M_A,i enters M (crba.h)
//   f_D,i = sum_j w_j L/2 [1/2 rho C_d D |u_n| u_n + 1/2 rho C_ax pi D |u_a| u_a e] at r_j
//                                             cross-flow (independence principle) and axial skin
//                                             friction on the wetted perimeter, u = v_r,lin +
//                                             omega x r_j, u_n = P u, u_a = e.u; in the drag term
//   T_A,i = 1/2 v_r,i^T M_A,i v_r,i           added to the kinetic energy (energy.h).
//
// Froude-Krylov (Tree::froude_krylov), buoyancy with the effective gravity g e_z - a_f: body b's
// buoyancy gains rho V a_f at its CoB, a_f the fluid's acceleration there (Newman 1977, Marine
// Hydrodynamics, sec. 4.13; Fossen 2021, sec. 10.3):
//   f_b -= [rho V R_b^T a_f; r_B x (rho V R_b^T a_f)].

#include "plant/algorithm/spatial.h"
#include "plant/algorithm/tree.h"
#include "plant/algorithm/tree_kinematics.h"
#include "plant/types.h"

namespace uvms::internal {

/// The fluid's velocity and acceleration in E at the flow points the forces below read
/// (Tree::flow_point_m): the vehicle's always, a link's when it has a strip or Froude-Krylov
/// acts on it; the others are left unset [m/s, m/s^2].
struct FluidSamples {
  Vector3 v_E[kMaxBodies];
  Vector3 a_E[kMaxBodies];
};

/// Samples `current` at the flow points: the uniform current, plus a FlowField there. A uniform
/// flow is the same everywhere, and is taken once.
void SampleFluid(const Tree& tree, const TreeKinematics& kinematics, const CurrentSample& current,
                 FluidSamples* fluid);

/// Adds the vehicle's added-mass force and its added-mass Coriolis, and its drag if `add_drag`,
/// to f_0; returns the drag D(nu_r) nu_r [N, N m].
Vector6 AddVehicleHydrodynamics(const Tree& tree, const Matrix3& R_EV, const DofVector& zeta,
                                const DofVector& zeta_dot, const FluidSamples& fluid, bool add_drag,
                                Spatial* f_0);

/// Adds every strip's added-mass force to its link's f_b, and its drag if `add_drag`; the drag
/// alone goes to strip_drag[b] (the links without a strip keep theirs). v, a: the bodies'
/// velocities and accelerations in their frames (the forward pass).
void AddStripForces(const Tree& tree, const TreeKinematics& kinematics, const Spatial* v,
                    const Spatial* a, const FluidSamples& fluid, bool add_drag, Spatial* f,
                    Spatial* strip_drag);

/// Subtracts every displacing body's Froude-Krylov force from its f_b, the fluid sampled at the
/// CoB (exact for a fluid acceleration linear in space), from the body's own sample when its
/// flow point is the CoB.
void AddFroudeKrylov(const Tree& tree, const TreeKinematics& kinematics,
                     const CurrentSample& current, const FluidSamples& fluid, Spatial* f);

}  // namespace uvms::internal
