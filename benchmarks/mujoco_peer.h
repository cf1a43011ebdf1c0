#pragma once
// The UVMS's rigid multibody in MuJoCo, built from our own URDF export, for cross-checks and peer
// benchmarks. MuJoCo sees the vehicle on a free joint and the arm's two hinges.
//
// Coordinates. Our zeta = [v_V; omega_V; qdot] is the vehicle's body velocity, both parts in V.
// MuJoCo's free joint takes qvel = [v in the world frame; omega in the body frame], so with
// R = R_EV and the world frame taken as our E (NED, gravity +z):
//
//   qvel = T zeta,  T = blockdiag(R, I_3, I_2),
//   qacc = T zeta_dot + Tdot zeta,  Tdot zeta = [R (omega x v); 0],
//   generalised forces by power:  tau = T^T qfrc,
//
// so that MuJoCo's  M_mj qacc + qfrc_bias = qfrc  reads, in our coordinates,
//
//   M = T^T M_mj T,   bias = T^T (qfrc_bias + M_mj Tdot zeta).
//
// qpos is [p_EV_E; quaternion (w, x, y, z) of R; q1; q2].

#include <mujoco/mujoco.h>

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
  const mjModel& model() const { return *model_; }
  mjModel& mutable_model() { return *model_; }
  mjData& data() { return *data_; }

  /// Writes qpos and qvel for our (xi, zeta).
  void SetState(const Vector8& xi, const Vector8& zeta);
  /// Writes qacc for our zeta_dot, at the state last set.
  void SetAcceleration(const Vector8& xi, const Vector8& zeta, const Vector8& zeta_dot);

  /// mj_forward at (xi, zeta) with no applied force, then M and bias in zeta coordinates.
  void MassMatrixAndBias(const Vector8& xi, const Vector8& zeta, Matrix8* mass, Vector8* bias);
  /// mj_inverse, mapped back to tau = T^T qfrc_inverse [N, N m].
  Vector8 InverseDynamics(const Vector8& xi, const Vector8& zeta, const Vector8& zeta_dot);
  /// mj_forward with qfrc_applied = T^-T tau, mapped back to zeta_dot [m/s^2, rad/s^2].
  Vector8 ForwardDynamics(const Vector8& xi, const Vector8& zeta, const Vector8& tau);

  /// MuJoCo's inertia of body b (1 vehicle, 2 link 1, 3 link 2; 0 is the world) reassembled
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

  std::string urdf_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  int vehicle_qpos_ = 0;  ///< qpos address of the free joint
  int vehicle_dof_ = 0;   ///< qvel address of the free joint
  int joint_qpos_[kNumJoints] = {0, 0};
  int joint_dof_[kNumJoints] = {0, 0};
};

}  // namespace uvms::peer
