#pragma once
// Spatial algebra of the plant's algorithms (Featherstone 2008, Rigid Body Dynamics Algorithms,
// ch. 2), in the [linear; angular] ordering of zeta and tau: motions m = [v; w], forces
// f = [f; n], each expressed in one body's frame. Internal to plant/: the algorithms' vocabulary,
// not the model's interface.

#include <Eigen/Geometry>

#include "plant/algorithm/tree.h"
#include "plant/kinematics.h"
#include "plant/types.h"

namespace uvms::internal {

/// A spatial motion or force vector, [linear; angular], both parts in one body's frame.
struct Spatial {
  Vector3 lin = Vector3::Zero();
  Vector3 ang = Vector3::Zero();
};

/// Featherstone's cross products (2008, ch. 2) in the [linear; angular] ordering:
///   m1 x  m2 = [w1 x v2 + v1 x w2; w1 x w2],   m x* f = [w x f + 0; v x f + w x n].
inline Spatial CrossMotion(const Spatial& m1, const Spatial& m2) {
  return {m1.ang.cross(m2.lin) + m1.lin.cross(m2.ang), m1.ang.cross(m2.ang)};
}
inline Spatial CrossForce(const Spatial& m, const Spatial& f) {
  return {m.ang.cross(f.lin), m.lin.cross(f.lin) + m.ang.cross(f.ang)};
}

inline Spatial ToSpatial(const Vector6& x) { return {x.head<3>(), x.tail<3>()}; }
inline Vector6 ToVector(const Spatial& s) {
  Vector6 x;
  x << s.lin, s.ang;
  return x;
}

/// A rigid body's inertia by mass, centre of mass c and rotational inertia about c, in one frame.
/// Keeping it in this form makes the composite-body sums and frame changes 3x3 work.
struct RigidInertia {
  double m = 0.0;
  Vector3 c = Vector3::Zero();
  Matrix3 Ic = Matrix3::Zero();

  /// Momentum of the body moving with m = [v; w] at the frame origin: I m, with v_c = v + w x c,
  /// I m = [m v_c; I_c w + m c x v_c] (Featherstone 2008, ch. 2).
  Spatial Apply(const Spatial& motion) const {
    const Vector3 v_c = motion.lin + motion.ang.cross(c);
    return {m * v_c, Ic * motion.ang + m * c.cross(v_c)};
  }
  /// The same inertia expressed in a parent frame, where this frame has orientation R and
  /// origin p.
  RigidInertia InParent(const Matrix3& R, const Vector3& p) const {
    return {m, R * c + p, R * Ic * R.transpose()};
  }
  /// Parallel-axis sum of two bodies expressed in the same frame.
  RigidInertia Plus(const RigidInertia& other) const {
    const double total = m + other.m;
    const Vector3 com = (m * c + other.m * other.c) / total;
    const Matrix3 S1 = Skew(c - com), S2 = Skew(other.c - com);
    return {total, com, Ic - m * S1 * S1 + other.Ic - other.m * S2 * S2};
  }
  /// The 6x6 form [m I, -m S(c); m S(c), I_c - m S(c)^2].
  Matrix6 Matrix() const {
    const Matrix3 S = Skew(c);
    Matrix6 I;
    I.topLeftCorner<3, 3>() = m * Matrix3::Identity();
    I.topRightCorner<3, 3>() = -m * S;
    I.bottomLeftCorner<3, 3>() = m * S;
    I.bottomRightCorner<3, 3>() = Ic - m * S * S;
    return I;
  }
};

inline RigidInertia InertiaOf(const Body& body) {
  return {body.mass_kg, body.center_of_mass_m, body.inertia_kgm2};
}

/// Child frame relative to its parent: orientation R (child axes in the parent) and origin p.
struct JointTransform {
  Matrix3 R;
  Vector3 p;
  /// Motion [v; w] from the parent to the child frame: w_c = R^T w, v_c = R^T (v + w x p).
  Spatial MotionToChild(const Spatial& m) const {
    return {R.transpose() * (m.lin + m.ang.cross(p)), R.transpose() * m.ang};
  }
  /// Force [f; n] from the child to the parent frame: f_p = R f, n_p = R n + p x R f.
  Spatial ForceToParent(const Spatial& f) const {
    const Vector3 f_p = R * f.lin;
    return {f_p, R * f.ang + p.cross(f_p)};
  }
};

}  // namespace uvms::internal
