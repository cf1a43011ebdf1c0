#include "plant/algorithm/tree_kinematics.h"

#include <cmath>

#include "plant/kinematics.h"

namespace uvms::internal {

Matrix3 JointRotation(const Joint& joint, double q) {
  if (joint.unit_axis < 0) return joint.fixed_rotation * AxisRotation(joint.axis, q);
  // For a finite q UnitAxisRotation's zeros are all +0, so I times it is it, bit for bit
  // (kinematics_test.cc); a non-finite q keeps the product's NaNs.
  const Matrix3 A = UnitAxisRotation(joint.unit_axis, q);
  if (joint.fixed_identity && std::isfinite(q)) return A;
  return joint.fixed_rotation * A;
}

TreeKinematics ComputeTreeKinematics(const Tree& tree, const DofVector& xi, const Matrix3& R_EV,
                                     const CurrentSample& current) {
  // RecursiveNewtonEuler reads the links' R_EB whole only for the strips, Froude-Krylov and a
  // flow sampled along the chain, and their origins only for that flow; else the last row of
  // R_EB for the weight. Row 2 of R_EB[i] * X.R is row 2 of R_EB[i] times X.R, the same
  // products and sums in the same order: the same bits.
  const bool full_rotations = tree.any_strip || tree.froude_krylov || current.varies_in_space();
  TreeKinematics k;
  k.R_EB[0] = R_EV;
  k.p_EB_E[0] = xi.head<3>();
  for (int i = 0; i < tree.num_joints; ++i) {
    k.X[i] = {JointRotation(tree.joints[i], xi[6 + i]), tree.joints[i].origin_m};
    if (full_rotations) {
      k.R_EB[i + 1] = k.R_EB[i] * k.X[i].R;
    } else {
      k.R_EB[i + 1].row(2) = k.R_EB[i].row(2) * k.X[i].R;
    }
    if (current.varies_in_space()) {
      k.p_EB_E[i + 1] = k.p_EB_E[i] + k.R_EB[i] * tree.joints[i].origin_m;
    }
  }
  return k;
}

void ComputeBodyPose(const Tree& tree, const DofVector& xi, int body, Matrix3* R_EB,
                     Vector3* p_EB_E) {
  Matrix3 R = RotationZyx(xi[3], xi[4], xi[5]);
  Vector3 p = xi.head<3>();
  for (int i = 0; i < body; ++i) {
    p += R * tree.joints[i].origin_m;
    R = R * tree.joints[i].fixed_rotation * AxisRotation(tree.joints[i].axis, xi[6 + i]);
  }
  *R_EB = R;
  *p_EB_E = p;
}

}  // namespace uvms::internal
