#pragma once
// Forward kinematics of the chain: each joint's transform X_i (child frame in its parent) and
// each body's orientation R_EB and origin p_EB_E in E, p_E,i+1 = p_E,i + R_E,i o_i and
// R_E,i+1 = R_E,i X_i.R with X_i.R = R_fixed,i Rot(axis_i, q_i) (Featherstone 2008, ch. 4;
// Rodrigues in plant/kinematics.h).

#include "plant/algorithm/spatial.h"
#include "plant/algorithm/tree.h"
#include "plant/types.h"

namespace uvms::internal {

/// The joint transforms and the bodies' poses of one configuration.
struct TreeKinematics {
  JointTransform X[kMaxJoints];  ///< child frame of joint i in its parent
  Matrix3 R_EB[kMaxBodies];      ///< body orientations in E
  Vector3 p_EB_E[kMaxBodies];    ///< body origins in E [m]
};

/// Joint i's rotation at angle q [rad], fixed_rotation * AxisRotation(axis, q).
Matrix3 JointRotation(const Joint& joint, double q);

/// The joint transforms and the bodies' poses for the dynamics under `current`, from R_EV,
/// RotationZyx(xi[3], xi[4], xi[5]). What the dynamics do not read is left unset: without strips,
/// Froude-Krylov or a flow varying in space, only the last row of each link's R_EB (its weight's
/// direction) and the vehicle's pose.
TreeKinematics ComputeTreeKinematics(const Tree& tree, const DofVector& xi, const Matrix3& R_EV,
                                     const CurrentSample& current);

/// Pose of body b (0 vehicle, i link i) in E: rotation and origin [-, m]; b in [0, n].
void ComputeBodyPose(const Tree& tree, const DofVector& xi, int body, Matrix3* R_EB,
                     Vector3* p_EB_E);

}  // namespace uvms::internal
