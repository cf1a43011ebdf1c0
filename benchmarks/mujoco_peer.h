#pragma once
// The UVMS's rigid multibody in MuJoCo, built from our own URDF export, for cross-checks and peer
// benchmarks. MuJoCo sees the vehicle on a free joint and the arm's n hinges,
// 1 <= n <= kMaxJoints.
//
// Coordinates. Our zeta = [v_V; omega_V; qdot] is the vehicle's body velocity, both parts in V.
// MuJoCo's free joint takes qvel = [v in the world frame; omega in the body frame], so with
// R = R_EV and the world frame taken as our E (NED, gravity +z):
//
//   qvel = T zeta,  T = blockdiag(R, I_3, I_n),
//   qacc = T zeta_dot + Tdot zeta,  Tdot zeta = [R (omega x v); 0],
//   generalised forces by power:  tau = T^T qfrc,
//
// so that MuJoCo's  M_mj qacc + qfrc_bias = qfrc  reads, in our coordinates,
//
//   M = T^T M_mj T,   bias = T^T (qfrc_bias + M_mj Tdot zeta).
//
// Inertias. MuJoCo keeps each body's inertia in principal form (eigenvalues body_inertia, axes
// body_iquat), found when it compiles the URDF by mju_eig3, whose Jacobi iterations stop at
// ~1e-6 of the tensor once the principal axes are not the body axes (measured up to 7e-7 on the
// random test arms; 2.4e-11 on the paper's vehicle; exact on a diagonal tensor). That would hide
// any disagreement below it in the cross-checks, so the peer replaces each principal form with
// Eigen's decomposition of the same tensor, read from the same URDF text (a few eps), after
// recording how far MuJoCo's was (principal_inertia_rounding()). Masses, centres of mass, joint
// frames and axes stay as MuJoCo read them.
//
// qpos is [p_EV_E; quaternion (w, x, y, z) of R; q1; ..; qn]. MuJoCo's dofs are mapped to ours by
// a permutation found from the tree (they coincide for the exported chain).

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>

#include "plant/model_parameters.h"
#include "plant/types.h"

namespace uvms::peer {

class MujocoPeer {
 public:
  /// Loads ExportUrdf(parameters) with a free joint on the root link and gravity +z. Only the
  /// rigid-body tree reaches MuJoCo (URDF has no hydrodynamics), so compare against
  /// UvmsModel(ApplyRigidSwitch(parameters)). Throws std::runtime_error with MuJoCo's message.
  explicit MujocoPeer(const ModelParameters& parameters);
  ~MujocoPeer();
  MujocoPeer(const MujocoPeer&) = delete;
  MujocoPeer& operator=(const MujocoPeer&) = delete;

  /// The URDF text as loaded: our export plus a world link, a floating joint to the root link
  /// and MuJoCo's compiler options.
  const std::string& urdf() const { return urdf_; }
  /// n, the arm's hinges.
  int num_joints() const { return num_joints_; }
  /// 6 + n, MuJoCo's nv.
  int num_dof() const { return kVehicleDof + num_joints_; }
  const mjModel& model() const { return *model_; }
  mjModel& mutable_model() { return *model_; }
  mjData& data() { return *data_; }

  /// Writes qpos and qvel for our (xi, zeta).
  void SetState(const DofVector& xi, const DofVector& zeta);
  /// Writes qacc for our zeta_dot, at the state last set.
  void SetAcceleration(const DofVector& xi, const DofVector& zeta, const DofVector& zeta_dot);
  /// Writes qfrc_applied = T^-T tau for our tau [N, N m] at the configuration xi.
  void SetAppliedForce(const DofVector& xi, const DofVector& tau);

  /// mj_forward at (xi, zeta) with no applied force, then M and bias in zeta coordinates.
  void MassMatrixAndBias(const DofVector& xi, const DofVector& zeta, DofMatrix* mass,
                         DofVector* bias);
  /// mj_inverse, mapped back to tau = T^T qfrc_inverse [N, N m].
  DofVector InverseDynamics(const DofVector& xi, const DofVector& zeta, const DofVector& zeta_dot);
  /// mj_forward with qfrc_applied = T^-T tau, mapped back to zeta_dot [m/s^2, rad/s^2].
  DofVector ForwardDynamics(const DofVector& xi, const DofVector& zeta, const DofVector& tau);

  /// How far MuJoCo's own principal form of the inertias, as it read them from the URDF, was
  /// from our tensors: the largest entry of the difference over the largest entry of the tensor,
  /// over all bodies [-]. See the comment at the top: the peer then replaced it.
  double principal_inertia_rounding() const { return principal_inertia_rounding_; }

  /// MuJoCo's index of our body b (0 the vehicle, i link i), found from the joints' bodies.
  int body_id(int body) const;

  /// MuJoCo's inertia of body b (1 vehicle, 1 + i link i; 0 is the world) reassembled
  /// from its principal form: mass [kg], CoM in the body frame [m], full tensor about the CoM in
  /// body axes [kg m^2].
  void BodyInertia(int body, double* mass_kg, Vector3* center_of_mass_m,
                   Matrix3* inertia_kgm2) const;

  /// Adds what MuJoCo needs to our URDF: a <mujoco><compiler .../></mujoco> block that keeps the
  /// inertias as written, a `world` link (MuJoCo's world body) and a floating joint from it to
  /// the root link (MuJoCo compiles it to a free joint). Throws std::runtime_error when the text
  /// has no <robot> element or no unique root link.
  static std::string AddFloatingBase(const std::string& urdf);

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };

  // Replaces each body's principal inertia (body_inertia, body_iquat) by an accurate
  // decomposition of the tensor the URDF text gives it; sets principal_inertia_rounding_.
  void ReplacePrincipalInertias();

  std::string urdf_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  int vehicle_qpos_ = 0;  ///< qpos address of the free joint
  int vehicle_dof_ = 0;   ///< qvel address of the free joint
  int num_joints_ = 0;
  double principal_inertia_rounding_ = 0.0;
  std::array<int, kMaxBodies> body_ids_{};    ///< MuJoCo body of our body b
  std::array<int, kMaxJoints> joint_qpos_{};  ///< qpos address of hinge i (joint i + 1)
  std::array<int, kMaxJoints> joint_dof_{};   ///< qvel address of hinge i
};

}  // namespace uvms::peer
