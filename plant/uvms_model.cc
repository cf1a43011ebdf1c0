#include "plant/uvms_model.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "plant/kinematics.h"

namespace uvms {
namespace {

// A spatial motion or force vector, [linear; angular], both parts in one body's frame.
struct Spatial {
  Vector3 lin = Vector3::Zero();
  Vector3 ang = Vector3::Zero();
};

// Featherstone's cross products in the [linear; angular] ordering:
//   m1 x  m2 = [w1 x v2 + v1 x w2; w1 x w2],   m x* f = [w x f + 0; v x f + w x n].
Spatial CrossMotion(const Spatial& m1, const Spatial& m2) {
  return {m1.ang.cross(m2.lin) + m1.lin.cross(m2.ang), m1.ang.cross(m2.ang)};
}
Spatial CrossForce(const Spatial& m, const Spatial& f) {
  return {m.ang.cross(f.lin), m.lin.cross(f.lin) + m.ang.cross(f.ang)};
}

// A rigid body's inertia by mass, centre of mass c and rotational inertia about c, in one frame.
// Keeping it in this form makes the composite-body sums and frame changes 3x3 work.
struct RigidInertia {
  double m = 0.0;
  Vector3 c = Vector3::Zero();
  Matrix3 Ic = Matrix3::Zero();

  // Momentum of the body moving with m = [v; w] at the frame origin: I m.
  Spatial Apply(const Spatial& motion) const {
    const Vector3 v_c = motion.lin + motion.ang.cross(c);
    return {m * v_c, Ic * motion.ang + m * c.cross(v_c)};
  }
  // The same inertia expressed in a parent frame, where this frame has orientation R and
  // origin p.
  RigidInertia InParent(const Matrix3& R, const Vector3& p) const {
    return {m, R * c + p, R * Ic * R.transpose()};
  }
  // Parallel-axis sum of two bodies expressed in the same frame.
  RigidInertia Plus(const RigidInertia& other) const {
    const double total = m + other.m;
    const Vector3 com = (m * c + other.m * other.c) / total;
    const Matrix3 S1 = Skew(c - com), S2 = Skew(other.c - com);
    return {total, com, Ic - m * S1 * S1 + other.Ic - other.m * S2 * S2};
  }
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

// Child frame relative to its parent: orientation R (child axes in the parent) and origin p.
struct JointTransform {
  Matrix3 R;
  Vector3 p;
  // Motion [v; w] from the parent to the child frame: w_c = R^T w, v_c = R^T (v + w x p).
  Spatial MotionToChild(const Spatial& m) const {
    return {R.transpose() * (m.lin + m.ang.cross(p)), R.transpose() * m.ang};
  }
  // Force [f; n] from the child to the parent frame: f_p = R f, n_p = R n + p x R f.
  Spatial ForceToParent(const Spatial& f) const {
    const Vector3 f_p = R * f.lin;
    return {f_p, R * f.ang + p.cross(f_p)};
  }
};

RigidInertia InertiaOf(const BodyParameters& body) {
  return {body.mass_kg, body.center_of_mass_m, body.inertia_kgm2};
}

Spatial ToSpatial(const Vector6& x) { return {x.head<3>(), x.tail<3>()}; }
Vector6 ToVector(const Spatial& s) {
  Vector6 x;
  x << s.lin, s.ang;
  return x;
}

// Solves A x = b for a symmetric positive-definite A (at most kMaxDof square) by Cholesky
// factorisation, written out on stack arrays: Eigen's general LLT costs about 1.5 times as much
// at n = 8. Returns NaN if A is not positive definite, which the integrators report as a
// non-finite state. kN > 0 is n known at compile time, so that the loops unroll; the order of
// every operation is the same for every kN, so are the bits (kN = 0: n = b.size()).
template <int kN>
DofVector SolveSymmetricPositiveDefiniteN(const DofMatrix& A, const DofVector& b) {
  const int n = kN > 0 ? kN : static_cast<int>(b.size());
  double L[kMaxDof][kMaxDof];
  double inverse_diagonal[kMaxDof];
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return DofVector::Constant(n, std::numeric_limits<double>::quiet_NaN());
    L[j][j] = std::sqrt(d);
    inverse_diagonal[j] = 1.0 / L[j][j];
    for (int i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v * inverse_diagonal[j];
    }
  }
  double y[kMaxDof];
  for (int i = 0; i < n; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= L[i][k] * y[k];
    y[i] = v * inverse_diagonal[i];
  }
  DofVector x(n);
  for (int i = n - 1; i >= 0; --i) {
    double v = y[i];
    for (int k = i + 1; k < n; ++k) v -= L[k][i] * x[k];
    x[i] = v * inverse_diagonal[i];
  }
  return x;
}

DofVector SolveSymmetricPositiveDefinite(const DofMatrix& A, const DofVector& b) {
  switch (b.size()) {
    case 7:
      return SolveSymmetricPositiveDefiniteN<7>(A, b);
    case 8:
      return SolveSymmetricPositiveDefiniteN<8>(A, b);
    case 9:
      return SolveSymmetricPositiveDefiniteN<9>(A, b);
    case 10:
      return SolveSymmetricPositiveDefiniteN<10>(A, b);
    default:
      return SolveSymmetricPositiveDefiniteN<0>(A, b);
  }
}

// A spatial inertia of the child frame expressed in its parent: X_f I X_m, with X_m the motion
// transform parent -> child and X_f = X_m^T the force transform child -> parent.
Matrix6 InertiaToParent(const JointTransform& X, const Matrix6& I) {
  Matrix6 X_m = Matrix6::Zero();
  X_m.topLeftCorner<3, 3>() = X.R.transpose();
  X_m.topRightCorner<3, 3>() = -X.R.transpose() * Skew(X.p);
  X_m.bottomRightCorner<3, 3>() = X.R.transpose();
  return X_m.transpose() * I * X_m;
}

// Gauss-Legendre nodes s_j in [-1, 1] and weights w_j of n points: the roots of the Legendre
// polynomial P_n by Newton's iteration from the usual cosine guesses, w_j = 2 / ((1 - s_j^2)
// P_n'(s_j)^2) (Abramowitz & Stegun 1964, 25.4.29; Press et al. 2007, Numerical Recipes, 3rd ed.,
// sec. 4.6.1).
void GaussLegendre(int n, double* s, double* w) {
  const auto legendre = [n](double x, double* derivative) {
    double p = 1.0, p_previous = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double p_next = ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_previous) / k;
      p_previous = p;
      p = p_next;
    }
    *derivative = n * (x * p - p_previous) / (x * x - 1.0);
    return p;
  };
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const double step = legendre(x, &derivative) / derivative;
      x -= step;
      if (std::abs(step) <= 1e-16) break;
    }
    legendre(x, &derivative);
    s[i] = x;
    w[i] = 2.0 / ((1.0 - x * x) * derivative * derivative);
  }
}

// The joint columns of M, shared by both composite-body paths: F_j = I_c,j+1 s_j (from
// joint_force), projected on joint j and the joints below it and carried to the vehicle; then M's
// lower triangle from its upper one (Featherstone 2008, sec. 6.2). With the vehicle's 6 x 6 block
// set before, every entry of M is written here: M needs no zeroing.
template <typename Axis, typename JointForce>
void FillJointColumns(const JointTransform* X, int n, DofMatrix& M, Axis axis,
                      JointForce joint_force) {
  for (int j = n - 1; j >= 0; --j) {
    Spatial F = joint_force(j);
    M(6 + j, 6 + j) = axis(j).dot(F.ang);
    for (int i = j; i >= 1; --i) {
      F = X[i].ForceToParent(F);
      M(6 + i - 1, 6 + j) = axis(i - 1).dot(F.ang);
    }
    F = X[0].ForceToParent(F);
    M.block<6, 1>(0, 6 + j) = ToVector(F);
  }
  M.bottomLeftCorner(n, 6) = M.topRightCorner(6, n).transpose();
  for (int j = 1; j < n; ++j) {
    for (int i = 0; i < j; ++i) M(6 + j, 6 + i) = M(6 + i, 6 + j);
  }
}

}  // namespace

namespace internal {
struct TreeKinematics {
  JointTransform X[kMaxJoints];  ///< child frame of joint i in its parent
  Matrix3 R_EB[kMaxBodies];      ///< body orientations in E
  Vector3 p_EB_E[kMaxBodies];    ///< body origins in E [m]
};
}  // namespace internal

Matrix3 UvmsModel::JointRotation(int i, double q) const {
  const Joint& joint = joints_[i];
  if (joint.unit_axis < 0) return joint.fixed_rotation * AxisRotation(joint.axis, q);
  // For a finite q UnitAxisRotation's zeros are all +0, so I times it is it, bit for bit
  // (kinematics_test.cc); a non-finite q keeps the product's NaNs.
  const Matrix3 A = UnitAxisRotation(joint.unit_axis, q);
  if (joint.fixed_identity && std::isfinite(q)) return A;
  return joint.fixed_rotation * A;
}

internal::TreeKinematics UvmsModel::Kinematics(const DofVector& xi,
                                               const CurrentSample& current) const {
  return Kinematics(xi, RotationZyx(xi[3], xi[4], xi[5]), current);
}

internal::TreeKinematics UvmsModel::Kinematics(const DofVector& xi, const Matrix3& R_EV,
                                               const CurrentSample& current) const {
  // RecursiveNewtonEuler reads the links' R_EB whole only for the strips, Froude-Krylov and a
  // flow sampled along the chain, and their origins only for that flow; else the last row of
  // R_EB for the weight. Row 2 of R_EB[i] * X.R is row 2 of R_EB[i] times X.R, the same
  // products and sums in the same order: the same bits.
  const bool full_rotations = any_strip_ || parameters_.froude_krylov || current.varies_in_space();
  internal::TreeKinematics k;
  k.R_EB[0] = R_EV;
  k.p_EB_E[0] = xi.head<3>();
  for (int i = 0; i < num_joints_; ++i) {
    k.X[i] = {JointRotation(i, xi[6 + i]), joints_[i].origin_m};
    if (full_rotations) {
      k.R_EB[i + 1] = k.R_EB[i] * k.X[i].R;
    } else {
      k.R_EB[i + 1].row(2) = k.R_EB[i].row(2) * k.X[i].R;
    }
    if (current.varies_in_space()) {
      k.p_EB_E[i + 1] = k.p_EB_E[i] + k.R_EB[i] * joints_[i].origin_m;
    }
  }
  return k;
}

UvmsModel::UvmsModel(const ModelParameters& parameters)
    : parameters_(ApplyRigidSwitch(parameters)), num_joints_(parameters_.num_joints()) {
  if (num_joints_ < 1 || num_joints_ > kMaxJoints ||
      parameters_.joints.size() != parameters_.links.size()) {
    throw std::invalid_argument(
        "the arm must have 1 to " + std::to_string(kMaxJoints) +
        " links, each with its joint: " + std::to_string(parameters_.links.size()) + " links, " +
        std::to_string(parameters_.joints.size()) + " joints");
  }
  const auto check_body = [](const BodyParameters& body, const std::string& name) {
    if (!(body.mass_kg > 0.0) || !std::isfinite(body.mass_kg)) {
      throw std::invalid_argument(
          name + " mass must be positive and finite: " + std::to_string(body.mass_kg) + " kg");
    }
    if (body.inertia_kgm2.llt().info() != Eigen::Success) {
      throw std::invalid_argument(name + " inertia must be positive definite");
    }
    if (!(body.buoyancy_fraction >= 0.0)) {
      throw std::invalid_argument(
          name + " buoyancy fraction must be >= 0: " + std::to_string(body.buoyancy_fraction));
    }
  };
  check_body(parameters_.vehicle, "vehicle");
  if (!parameters_.vehicle.center_of_mass_m.isZero(0.0)) {
    throw std::invalid_argument("the vehicle frame must sit at its centre of gravity");
  }
  for (int i = 0; i < num_joints_; ++i) {
    check_body(parameters_.links[i], "link " + std::to_string(i + 1));
    if (!(parameters_.joints[i].axis.norm() > 0.0)) {
      throw std::invalid_argument("joint " + std::to_string(i + 1) + " axis must not be zero");
    }
  }
  if (!parameters_.added_mass.isApprox(parameters_.added_mass.transpose()) ||
      Eigen::SelfAdjointEigenSolver<Matrix6>(parameters_.added_mass).eigenvalues().minCoeff() <
          -1e-12) {
    throw std::invalid_argument("the added mass must be symmetric positive semi-definite");
  }
  if ((parameters_.quadratic_drag.array() < 0.0).any()) {
    throw std::invalid_argument("quadratic drag coefficients must be >= 0 (dissipative)");
  }
  if (!((parameters_.linear_drag.array() >= 0.0).all())) {
    throw std::invalid_argument("linear drag coefficients must be >= 0 (dissipative)");
  }
  if (parameters_.vehicle.strip.has_value()) {
    throw std::invalid_argument("the vehicle has no strip model (links only)");
  }

  const double g = parameters_.gravity_mps2;
  const auto make_body = [g](const BodyParameters& body) {
    Body b;
    b.spatial_inertia = InertiaOf(body).Matrix();
    b.weight_N = body.mass_kg * g;
    b.buoyancy_N = body.buoyancy_fraction * b.weight_N;
    b.displaced_mass_kg = body.buoyancy_fraction * body.mass_kg;
    b.center_of_mass_m = body.center_of_mass_m;
    b.center_of_buoyancy_m = body.center_of_buoyancy_m;
    return b;
  };
  bodies_[0] = make_body(parameters_.vehicle);
  for (int i = 0; i < num_joints_; ++i) {
    bodies_[i + 1] = make_body(parameters_.links[i]);
    const JointParameters& j = parameters_.joints[i];
    joints_[i].fixed_rotation = RotationZyx(j.rpy_rad[0], j.rpy_rad[1], j.rpy_rad[2]);
    joints_[i].origin_m = j.origin_m;
    joints_[i].axis = j.axis.normalized();
    for (int axis = 0; axis < 3; ++axis) {
      if (joints_[i].axis == Vector3::Unit(axis)) joints_[i].unit_axis = axis;
    }
    joints_[i].fixed_identity = joints_[i].fixed_rotation == Matrix3::Identity();
    flow_point_m_[i + 1] = parameters_.links[i].center_of_buoyancy_m;
  }
  vehicle_inertia_with_added_mass_ = bodies_[0].spatial_inertia + parameters_.added_mass;

  for (int i = 0; parameters_.arm_hydrodynamics && i < num_joints_; ++i) {
    if (!parameters_.links[i].strip.has_value()) continue;
    const StripParameters& p = *parameters_.links[i].strip;
    const std::string name = "link " + std::to_string(i + 1) + " strip: ";
    const auto positive = [&](double value, const std::string& what) {
      if (!(value > 0.0) || !std::isfinite(value)) {
        throw std::invalid_argument(name + what +
                                    " must be positive and finite: " + std::to_string(value));
      }
    };
    const auto non_negative = [&](double value, const std::string& what) {
      if (!(value >= 0.0) || !std::isfinite(value)) {
        throw std::invalid_argument(name + what +
                                    " must be >= 0 and finite: " + std::to_string(value));
      }
    };
    positive(p.diameter_m, "diameter [m]");
    positive(p.length_m, "length [m]");
    positive(parameters_.water_density_kgpm3, "water density [kg/m^3]");
    non_negative(p.drag_coefficient, "drag coefficient [-]");
    non_negative(p.axial_drag_coefficient, "axial drag coefficient [-]");
    non_negative(p.added_mass_coefficient, "added-mass coefficient [-]");
    if (!(p.axis.norm() > 0.0) || !p.start_m.allFinite()) {
      throw std::invalid_argument(name + "axis must not be zero, start must be finite");
    }
    if (p.gauss_points < 1 || p.gauss_points > kMaxGaussPoints) {
      throw std::invalid_argument(name + "gauss points must be in [1, " +
                                  std::to_string(kMaxGaussPoints) +
                                  "]: " + std::to_string(p.gauss_points));
    }
    const double rho = parameters_.water_density_kgpm3, D = p.diameter_m, L = p.length_m;
    Strip& strip = strips_[i];
    strip.axis = p.axis.normalized();
    strip.center_m = p.start_m + 0.5 * L * strip.axis;
    strip.cross_drag_kgpm2 = 0.5 * rho * p.drag_coefficient * D;
    strip.axial_drag_kgpm2 = 0.5 * rho * p.axial_drag_coefficient * std::numbers::pi * D;
    strip.num_points = p.gauss_points;
    double nodes[kMaxGaussPoints], weights[kMaxGaussPoints];
    GaussLegendre(p.gauss_points, nodes, weights);
    const double added_mass_per_length =
        p.added_mass_coefficient * rho * std::numbers::pi * D * D / 4.0;
    const Matrix3 P = Matrix3::Identity() - strip.axis * strip.axis.transpose();
    strip.added_mass.setZero();
    for (int j = 0; j < p.gauss_points; ++j) {
      strip.points_m[j] = p.start_m + 0.5 * L * (1.0 + nodes[j]) * strip.axis;
      strip.weights_m[j] = 0.5 * L * weights[j];
      const Matrix3 S = Skew(strip.points_m[j]);
      Matrix6 point;
      point << P, -P * S, S * P, -S * P * S;
      strip.added_mass += strip.weights_m[j] * added_mass_per_length * point;
    }
    flow_point_m_[i + 1] = strip.center_m;
    has_strip_[i] = true;
    any_strip_ = true;
  }
}

DofMatrix UvmsModel::MassMatrix(const DofVector& xi) const {
  const internal::TreeKinematics kinematics = Kinematics(xi, CurrentSample{});
  return any_strip_ ? CompositeSpatial(kinematics) : CompositeRigidBody(kinematics);
}

DofMatrix UvmsModel::CompositeSpatial(const internal::TreeKinematics& kinematics) const {
  // The composite-rigid-body algorithm of CompositeRigidBody with general 6x6 composites, which
  // hold the links' anisotropic added masses M_A,i.
  const JointTransform* X = kinematics.X;
  const int n = num_joints_;
  const auto body_inertia = [this](int b) {
    Matrix6 I = bodies_[b].spatial_inertia;
    if (has_strip_[b - 1]) I += strips_[b - 1].added_mass;
    return I;
  };
  Matrix6 composite[kMaxBodies];
  composite[n] = body_inertia(n);
  for (int b = n - 1; b >= 1; --b) {
    composite[b] = body_inertia(b) + InertiaToParent(X[b], composite[b + 1]);
  }

  DofMatrix M(num_dof(), num_dof());  // every entry written below
  // X^T I X is symmetric but for rounding; M is made so exactly, as the rigid path's is.
  const Matrix6 vehicle_block =
      vehicle_inertia_with_added_mass_ + InertiaToParent(X[0], composite[1]);
  M.topLeftCorner<6, 6>() = 0.5 * (vehicle_block + vehicle_block.transpose());
  FillJointColumns(
      X, n, M, [this](int j) -> const Vector3& { return joints_[j].axis; },
      [&](int j) { return ToSpatial(composite[j + 1].rightCols<3>() * joints_[j].axis); });
  return M;
}

DofMatrix UvmsModel::CompositeRigidBody(const internal::TreeKinematics& kinematics) const {
  // Composite-rigid-body algorithm (Featherstone 2008, sec. 6.2) on the chain. composite[b] is
  // the inertia of bodies b .. n together, in body b's frame.
  const JointTransform* X = kinematics.X;
  const int n = num_joints_;
  RigidInertia composite[kMaxBodies];
  composite[n] = InertiaOf(parameters_.links[n - 1]);
  for (int b = n - 1; b >= 1; --b) {
    composite[b] =
        InertiaOf(parameters_.links[b - 1]).Plus(composite[b + 1].InParent(X[b].R, X[b].p));
  }
  const RigidInertia composite0_arm = composite[1].InParent(X[0].R, X[0].p);

  DofMatrix M(num_dof(), num_dof());  // every entry written below
  M.topLeftCorner<6, 6>() = vehicle_inertia_with_added_mass_ + composite0_arm.Matrix();

  // Joint j: F = I_c,j+1 s_j, projected on the joints below it and carried to the vehicle.
  FillJointColumns(
      X, n, M, [this](int j) -> const Vector3& { return joints_[j].axis; },
      [&](int j) {
        return composite[j + 1].Apply({Vector3::Zero(), joints_[j].axis});
      });
  return M;
}

DofVector UvmsModel::RecursiveNewtonEuler(const internal::TreeKinematics& kinematics,
                                          const DofVector& zeta, const DofVector& zeta_dot,
                                          const CurrentSample& current, bool with_inertia,
                                          DynamicsTerms* terms) const {
  // Featherstone 2008, sec. 5.3, with the vehicle as a floating base whose velocity and
  // acceleration are given in its own frame; hydrodynamics act on the vehicle body.
  const JointTransform* X = kinematics.X;
  const Matrix3* R_EB = kinematics.R_EB;
  const Matrix3& R_EV = R_EB[0];

  // Forward pass: velocities and accelerations of each body in its own frame.
  // The restoring part needs no velocities.
  const int n = num_joints_;
  Spatial v[kMaxBodies], a[kMaxBodies];
  v[0] = ToSpatial(zeta.head<6>());
  a[0] = ToSpatial(zeta_dot.head<6>());
  for (int i = 0; with_inertia && i < n; ++i) {
    const Spatial joint_velocity{Vector3::Zero(), joints_[i].axis * zeta[6 + i]};
    v[i + 1] = X[i].MotionToChild(v[i]);
    v[i + 1].ang += joint_velocity.ang;
    a[i + 1] = X[i].MotionToChild(a[i]);
    a[i + 1].ang += joints_[i].axis * zeta_dot[6 + i];
    const Spatial coriolis = CrossMotion(v[i + 1], joint_velocity);
    a[i + 1].lin += coriolis.lin;
    a[i + 1].ang += coriolis.ang;
  }

  // Body forces: inertial, minus the weight at the CoM and the buoyancy at the CoB.
  const bool with_restoring = terms == nullptr || !with_inertia;
  Spatial f[kMaxBodies];
  for (int b = 0; b <= n; ++b) {
    const RigidInertia inertia =
        b == 0 ? InertiaOf(parameters_.vehicle) : InertiaOf(parameters_.links[b - 1]);
    if (with_inertia) {
      const Spatial Ia = inertia.Apply(a[b]);
      const Spatial vIv = CrossForce(v[b], inertia.Apply(v[b]));
      f[b] = {Ia.lin + vIv.lin, Ia.ang + vIv.ang};
    }
    if (with_restoring) {
      const Body& body = bodies_[b];
      const Vector3 down = R_EB[b].row(2).transpose();  // e_z of E in body axes
      const Vector3 weight = body.weight_N * down, buoyancy = -body.buoyancy_N * down;
      f[b].lin -= weight + buoyancy;
      f[b].ang -= body.center_of_mass_m.cross(weight) + body.center_of_buoyancy_m.cross(buoyancy);
    }
  }

  // The fluid at each body's flow point (the vehicle's origin, a link's strip centre or else its
  // CoB): the uniform current, plus a FlowField there. A uniform flow is the same everywhere, and
  // is taken once.
  Vector3 v_f_E[kMaxBodies], a_f_E[kMaxBodies];
  const auto fluid_at = [&](int b, const Vector3& point_m, Vector3* v_E, Vector3* a_E) {
    if (b > 0 && !current.varies_in_space()) {
      *v_E = v_f_E[0];
      *a_E = a_f_E[0];
    } else {
      current.At(kinematics.p_EB_E[b] + R_EB[b] * point_m, v_E, a_E);
    }
  };
  if (with_inertia) {
    fluid_at(0, Vector3::Zero(), &v_f_E[0], &a_f_E[0]);
    for (int b = 1; b <= n; ++b) {
      if (has_strip_[b - 1] || (parameters_.froude_krylov && bodies_[b].displaced_mass_kg != 0.0)) {
        fluid_at(b, flow_point_m_[b], &v_f_E[b], &a_f_E[b]);
      }
    }
  }

  // Vehicle hydrodynamics in the relative velocity nu_r = nu - nu_c.
  Vector6 drag = Vector6::Zero();
  if (with_inertia) {
    const Vector3& v_c_E = v_f_E[0];
    const Vector3& a_c_E = a_f_E[0];
    const Vector3 v_c_V = R_EV.transpose() * v_c_E;
    const Vector3 omega = zeta.segment<3>(3);
    Vector6 nu_r = zeta.head<6>();
    nu_r.head<3>() -= v_c_V;
    Vector6 nu_c_dot = Vector6::Zero();
    nu_c_dot.head<3>() = R_EV.transpose() * a_c_E - omega.cross(v_c_V);
    const Matrix6& M_A = parameters_.added_mass;
    const Vector6 added = M_A * (zeta_dot.head<6>() - nu_c_dot);
    const Spatial munk = CrossForce(ToSpatial(nu_r), ToSpatial(M_A * nu_r));
    // D(nu_r) nu_r = (D_l + diag(d_i |nu_r,i|)) nu_r (Fossen 2021, eq. 6.61). The linear part is
    // skipped when D_l = 0, so that a model without it computes exactly what it did before.
    drag = parameters_.quadratic_drag.cwiseProduct(nu_r.cwiseAbs()).cwiseProduct(nu_r);
    if ((parameters_.linear_drag.array() != 0.0).any()) {
      drag += parameters_.linear_drag.cwiseProduct(nu_r);
    }
    f[0].lin += added.head<3>() + munk.lin;
    f[0].ang += added.tail<3>() + munk.ang;
    if (terms == nullptr) {
      f[0].lin += drag.head<3>();
      f[0].ang += drag.tail<3>();
    }
  }

  // The links' strips: added mass in the Kirchhoff form and drag at the Gauss points, both in the
  // velocity relative to the fluid sampled at the strip's centre.
  Spatial strip_drag[kMaxBodies];
  for (int i = 0; with_inertia && any_strip_ && i < n; ++i) {
    if (!has_strip_[i]) continue;
    const Strip& strip = strips_[i];
    const int b = i + 1;
    const Matrix3& R = R_EB[b];
    const Vector3 v_f = R.transpose() * v_f_E[b];
    const Spatial v_r{v[b].lin - v_f, v[b].ang};
    Vector6 a_r;
    a_r << a[b].lin - (R.transpose() * a_f_E[b] - v[b].ang.cross(v_f)), a[b].ang;
    const Spatial added = ToSpatial(strip.added_mass * a_r);
    const Spatial munk = CrossForce(v_r, ToSpatial(strip.added_mass * ToVector(v_r)));
    f[b].lin += added.lin + munk.lin;
    f[b].ang += added.ang + munk.ang;
    Spatial& d = strip_drag[b];
    for (int j = 0; j < strip.num_points; ++j) {
      const Vector3& r = strip.points_m[j];
      const Vector3 u = v_r.lin + v_r.ang.cross(r);
      const double u_a = strip.axis.dot(u);
      const Vector3 u_n = u - u_a * strip.axis;
      const Vector3 force =
          strip.weights_m[j] * (strip.cross_drag_kgpm2 * u_n.norm() * u_n +
                                strip.axial_drag_kgpm2 * std::abs(u_a) * u_a * strip.axis);
      d.lin += force;
      d.ang += r.cross(force);
    }
    if (terms == nullptr) {
      f[b].lin += d.lin;
      f[b].ang += d.ang;
    }
  }

  // Froude-Krylov: the buoyancy's share of the accelerating fluid's pressure gradient, rho V a_f,
  // applied at the centre of buoyancy (the class comment).
  for (int b = 0; with_inertia && parameters_.froude_krylov && b <= n; ++b) {
    const Body& body = bodies_[b];
    if (body.displaced_mass_kg == 0.0) continue;
    // At the CoB (exact for a fluid acceleration linear in space), from the body's own sample
    // when its flow point is the CoB.
    Vector3 v_B_E, a_B_E = a_f_E[b];
    if (body.center_of_buoyancy_m != flow_point_m_[b]) {
      fluid_at(b, body.center_of_buoyancy_m, &v_B_E, &a_B_E);
    }
    const Vector3 force = body.displaced_mass_kg * (R_EB[b].transpose() * a_B_E);
    f[b].lin -= force;
    f[b].ang -= body.center_of_buoyancy_m.cross(force);
  }

  // Backward pass: joint torques and the net force on the vehicle.
  DofVector tau(num_dof());
  for (int i = n - 1; i >= 0; --i) {
    tau[6 + i] = joints_[i].axis.dot(f[i + 1].ang);
    const Spatial to_parent = X[i].ForceToParent(f[i + 1]);
    f[i].lin += to_parent.lin;
    f[i].ang += to_parent.ang;
  }
  tau.head<3>() = f[0].lin;
  tau.segment<3>(3) = f[0].ang;
  if (terms != nullptr) {
    if (with_inertia) {
      terms->inertial_bias = tau;
      terms->drag = DofVector::Zero(num_dof());
      terms->drag.head<6>() = drag;
      if (any_strip_) {
        // The strips' drag through the chain, as the backward pass carries the other forces.
        strip_drag[0] = ToSpatial(drag);
        for (int i = n - 1; i >= 0; --i) {
          terms->drag[6 + i] = joints_[i].axis.dot(strip_drag[i + 1].ang);
          const Spatial to_parent = X[i].ForceToParent(strip_drag[i + 1]);
          strip_drag[i].lin += to_parent.lin;
          strip_drag[i].ang += to_parent.ang;
        }
        terms->drag.head<6>() = ToVector(strip_drag[0]);
      }
    } else {
      terms->restoring = tau;
    }
  }
  return tau;
}

DofVector UvmsModel::InverseDynamics(const DofVector& xi, const DofVector& zeta,
                                     const DofVector& zeta_dot,
                                     const CurrentSample& current) const {
  return RecursiveNewtonEuler(Kinematics(xi, current), zeta, zeta_dot, current, true, nullptr);
}

DofVector UvmsModel::InverseDynamics(const VehicleAttitude& attitude, const DofVector& xi,
                                     const DofVector& zeta, const DofVector& zeta_dot,
                                     const CurrentSample& current) const {
  return RecursiveNewtonEuler(Kinematics(xi, attitude.R_EV, current), zeta, zeta_dot, current, true,
                              nullptr);
}

DofVector UvmsModel::Bias(const DofVector& xi, const DofVector& zeta,
                          const CurrentSample& current) const {
  return RecursiveNewtonEuler(Kinematics(xi, current), zeta, DofVector::Zero(num_dof()), current,
                              true, nullptr);
}

DynamicsTerms UvmsModel::BiasTerms(const DofVector& xi, const DofVector& zeta,
                                   const CurrentSample& current) const {
  DynamicsTerms terms;
  const internal::TreeKinematics kinematics = Kinematics(xi, current);
  const DofVector zero = DofVector::Zero(num_dof());
  RecursiveNewtonEuler(kinematics, zeta, zero, current, true, &terms);
  RecursiveNewtonEuler(kinematics, zeta, zero, current, false, &terms);
  return terms;
}

DofVector UvmsModel::Restoring(const DofVector& xi) const {
  DynamicsTerms terms;
  const DofVector zero = DofVector::Zero(num_dof());
  RecursiveNewtonEuler(Kinematics(xi, CurrentSample{}), zero, zero, CurrentSample{}, false, &terms);
  return terms.restoring;
}

DofVector UvmsModel::ForwardDynamics(const DofVector& xi, const DofVector& zeta,
                                     const DofVector& tau, const CurrentSample& current) const {
  // One set of joint transforms serves both the mass matrix and the bias.
  const internal::TreeKinematics kinematics = Kinematics(xi, current);
  const DofVector bias =
      RecursiveNewtonEuler(kinematics, zeta, DofVector::Zero(num_dof()), current, true, nullptr);
  return SolveSymmetricPositiveDefinite(
      any_strip_ ? CompositeSpatial(kinematics) : CompositeRigidBody(kinematics), tau - bias);
}

double UvmsModel::KineticEnergy(const DofVector& xi, const DofVector& zeta,
                                const CurrentSample& current) const {
  const Matrix3 R_EV = RotationZyx(xi[3], xi[4], xi[5]);
  Spatial v = ToSpatial(zeta.head<6>());
  RigidInertia inertia = InertiaOf(parameters_.vehicle);
  Spatial h = inertia.Apply(v);
  double energy = 0.5 * (v.lin.dot(h.lin) + v.ang.dot(h.ang));
  // The strips' fluid energy, in the velocity relative to the fluid at each strip's centre.
  double strip_energy = 0.0;
  Matrix3 R_EB = R_EV;
  Vector3 p_EB_E = xi.head<3>();
  for (int i = 0; i < num_joints_; ++i) {
    const JointTransform X{joints_[i].fixed_rotation * AxisRotation(joints_[i].axis, xi[6 + i]),
                           joints_[i].origin_m};
    v = X.MotionToChild(v);
    v.ang += joints_[i].axis * zeta[6 + i];
    h = InertiaOf(parameters_.links[i]).Apply(v);
    energy += 0.5 * (v.lin.dot(h.lin) + v.ang.dot(h.ang));
    if (any_strip_) {
      p_EB_E += R_EB * X.p;
      R_EB = R_EB * X.R;
      if (!has_strip_[i]) continue;
      Vector3 v_f_E, a_f_E;
      current.At(p_EB_E + R_EB * flow_point_m_[i + 1], &v_f_E, &a_f_E);
      Vector6 v_r;
      v_r << v.lin - R_EB.transpose() * v_f_E, v.ang;
      strip_energy += 0.5 * v_r.dot(strips_[i].added_mass * v_r);
    }
  }
  Vector6 nu_r = zeta.head<6>();
  Vector3 v_c_E, a_c_E;
  current.At(xi.head<3>(), &v_c_E, &a_c_E);
  nu_r.head<3>() -= R_EV.transpose() * v_c_E;
  const double total = energy + 0.5 * nu_r.dot(parameters_.added_mass * nu_r);
  return any_strip_ ? total + strip_energy : total;
}

double UvmsModel::PotentialEnergy(const DofVector& xi) const {
  double energy = 0.0;
  for (int b = 0; b < num_bodies(); ++b) {
    Matrix3 R;
    Vector3 p;
    BodyPose(xi, b, &R, &p);
    const Body& body = bodies_[b];
    const double z_G = p.z() + R.row(2).dot(body.center_of_mass_m);
    const double z_B = p.z() + R.row(2).dot(body.center_of_buoyancy_m);
    energy += body.buoyancy_N * z_B - body.weight_N * z_G;
  }
  return energy;
}

void UvmsModel::BodyPose(const DofVector& xi, int body, Matrix3* R_EB, Vector3* p_EB_E) const {
  if (body < 0 || body >= num_bodies()) {
    throw std::out_of_range("body index " + std::to_string(body) + " not in [0, " +
                            std::to_string(num_joints_) + "]");
  }
  Matrix3 R = RotationZyx(xi[3], xi[4], xi[5]);
  Vector3 p = xi.head<3>();
  for (int i = 0; i < body; ++i) {
    p += R * joints_[i].origin_m;
    R = R * joints_[i].fixed_rotation * AxisRotation(joints_[i].axis, xi[6 + i]);
  }
  *R_EB = R;
  *p_EB_E = p;
}

void UvmsModel::EndEffectorPose(const DofVector& xi, Matrix3* R_EB, Vector3* p_EE_E) const {
  Vector3 origin;
  BodyPose(xi, num_joints_, R_EB, &origin);
  *p_EE_E = origin + *R_EB * parameters_.end_effector_m;
}

}  // namespace uvms
