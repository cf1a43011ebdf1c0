#pragma once
// Fixed-size types for the 8-DOF UVMS: a 6-DOF vehicle and a 2-joint arm.
//
// Coordinates (seed paper eq. 1):
// clang-format off
//   xi   = [x y z phi theta psi q1 q2]   position of V in E, ZYX Euler angles, joints [m, rad, rad]
//   zeta = [u v w p q r q1dot q2dot]     body velocity of V in V, joint rates [m/s, rad/s, rad/s]
//   tau  = [Fx Fy Fz Wx Wy Wz tau1 tau2] force and moment on V in V, joint torques [N, N m, N m]
// clang-format on
// Frames: E earth-fixed NED (z down, gravity +z); V vehicle frame at its centre of gravity,
// x forward, y starboard, z down.
//
// One state, three spellings of it, one relation between them:
//  - PlantState {xi, zeta}: what controllers, traces and the sampled loop pass around;
//  - the arguments (xi, zeta) of the model's functions (plant/uvms_model.h, kinematics.h):
//    exactly PlantState's two members;
//  - Vector16 x = [xi; zeta], xi in entries 0-7 and zeta in 8-15: the integrators' state
//    (integrators/plant_ode.h), whose derivative is [xi_dot; zeta_dot].
// PlantState::Stacked() and PlantState::FromStacked() are the one conversion between the first
// and the last.

#include <Eigen/Core>

namespace uvms {

inline constexpr int kNumDof = 8;
inline constexpr int kNumJoints = 2;
inline constexpr int kNumBodies = 3;  ///< vehicle, link 1, link 2
inline constexpr int kStateSize = 2 * kNumDof;

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector8 = Eigen::Matrix<double, kNumDof, 1>;
using Vector16 = Eigen::Matrix<double, kStateSize, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix8 = Eigen::Matrix<double, kNumDof, kNumDof>;

/// The plant's state: generalised position xi and body velocity zeta.
struct PlantState {
  Vector8 xi = Vector8::Zero();    ///< [m, rad]
  Vector8 zeta = Vector8::Zero();  ///< [m/s, rad/s]

  /// x = [xi; zeta], the integrators' state. Fixed-size: allocates nothing.
  Vector16 Stacked() const {
    Vector16 x;
    x << xi, zeta;
    return x;
  }
  /// The inverse of Stacked().
  static PlantState FromStacked(const Vector16& x) {
    return PlantState{x.head<kNumDof>(), x.tail<kNumDof>()};
  }
};

/// The ocean current as the plant sees it at one instant: an earth-frame, irrotational,
/// spatially uniform flow.
struct CurrentSample {
  Vector3 velocity_E = Vector3::Zero();      ///< v_c expressed in E [m/s]
  Vector3 acceleration_E = Vector3::Zero();  ///< d(v_c)/dt expressed in E [m/s^2]
};

}  // namespace uvms
