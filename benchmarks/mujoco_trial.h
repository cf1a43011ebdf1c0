#pragma once
// A whole trial on MuJoCo's rigid tree, driven by our controller (issue 14, "A whole trial
// against MuJoCo's"): the sampled-data loop of studies/simulation/trial.h with MuJoCo's mj_step
// in place of our integrator, so that a trial of ours on the study's plant made rigid
// (TrialRunner) and MuJoCo's differ only in the engine that integrates between the samples.
//
// clang-format off
//   for k = 0 .. N-1, t_k = k h (h = 1 / control rate):
//     (xi_k, zeta_k) = FromMujoco(qpos, qvel)           the inverse of MujocoPeer::SetState;
//                                                       the study's initial state at k = 0
//     tau_k = controller.Step(t_k, (xi_k, zeta_k), xi_d(t_k))
//     u_k   = clamp(tau_k, -tau_max, tau_max)           if the study saturates
//     hold u_k on [t_k, t_k+1): S calls of mj_step, opt.timestep = h / S,
//                               opt.integrator = mjINT_RK4 (4 evaluations of the dynamics per
//                               step) or mjINT_EULER (semi-implicit Euler, 1 evaluation)
// clang-format on
//
// The state map (mujoco_peer.h): qpos = [p_EV_E; quaternion of R = R_EV; q], qvel = [R v_V;
// omega_V; qdot]. Back in our coordinates, with R from the quaternion and R = Rz(psi) Ry(theta)
// Rx(phi) (plant/kinematics.h), whose entries are R_31 = -sin(theta), R_32 = cos(theta) sin(phi),
// R_33 = cos(theta) cos(phi), R_21 = cos(theta) sin(psi), R_11 = cos(theta) cos(psi):
//
//   phi = atan2(R_32, R_33),  theta = atan2(-R_31, sqrt(R_32^2 + R_33^2)),  psi = atan2(R_21, R_11),
//   p = qpos[0:3],  v_V = R^T qvel[0:3],  omega_V = qvel[3:6],  q and qdot as they are.
//
// (theta by atan2 rather than -asin(R_31): it keeps full precision near +-90 deg.) phi and psi
// are defined modulo 2 pi; each is taken on the branch nearest the previous sample's, so that an
// angle that crosses +-pi stays continuous, as the Euler angles our plant integrates do.
//
// The hold. Our plant holds tau = [F_V; W_V; tau_q] in V over the sample. MuJoCo's free joint
// takes the generalised force qfrc = T^-T tau = [R F_V; W_V; tau_q], whose force turns with the
// vehicle. MujocoForceHold::kBodyFrame writes qfrc_applied from the held tau at every
// evaluation of MuJoCo's dynamics (the mjcb_control callback, at every RK4 stage), with R there:
// the ODE that our plant integrates. kGeneralizedForce writes it once per sample
// (MujocoPeer::SetAppliedForce) and MuJoCo holds the world-frame force, a different ODE whose
// solution differs from ours by O(|omega| h) over a sample, however small MuJoCo's step.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "benchmarks/mujoco_peer.h"
#include "controllers/registry.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms::peer {

enum class MujocoIntegrator { kEuler, kRk4 };
enum class MujocoForceHold { kBodyFrame, kGeneralizedForce };

struct MujocoTrialOptions {
  MujocoIntegrator integrator = MujocoIntegrator::kRk4;
  int substeps = 2;  ///< S >= 1, mj_step calls per control sample [-]
  MujocoForceHold hold = MujocoForceHold::kBodyFrame;
};

/// MuJoCo's evaluations of the dynamics per mj_step: 4 for RK4, 1 for Euler [-].
int EvaluationsPerStep(MujocoIntegrator integrator);

/// Where our (xi, zeta) live in a peer's qpos and qvel, found from the peer's bodies.
class MujocoStateMap {
 public:
  explicit MujocoStateMap(const MujocoPeer& peer);

  /// Our state from d's qpos and qvel (see the top of this file). `near`, when given, is the
  /// previous xi: phi and psi are then the branch within pi of its angles.
  PlantState Read(const mjData& d, const DofVector* near = nullptr) const;

  /// Writes qfrc_applied = [R F_V; W_V; tau_q] for tau [N, N m], R = d's rotation of the vehicle
  /// body (d.xmat, computed by MuJoCo's position stage).
  void ApplyBodyFrameForce(const DofVector& tau, mjData* d) const;

  int num_joints() const { return num_joints_; }

 private:
  int num_joints_ = 0;
  int vehicle_body_ = 0;  ///< MuJoCo's body of the vehicle
  int vehicle_qpos_ = 0;  ///< qpos address of the free joint
  int vehicle_dof_ = 0;   ///< qvel address of the free joint
  std::array<int, kMaxJoints> joint_qpos_{};
  std::array<int, kMaxJoints> joint_dof_{};
};

/// The trials of a study on MuJoCo's tree with the study's controllers, reference, initial
/// state, metrics and saturation. The study's plant must be rigid (ModelParameters::rigid: what
/// URDF carries) and still water, without noise, delay, model mismatch or thrusters; the
/// controller's nominal model is the study's plant, as in TrialRunner without mismatch.
///
/// Not thread-safe: Run() writes the peer's mjData and, with kBodyFrame, installs MuJoCo's global
/// mjcb_control for its duration (the previous callback is restored): one MuJoCo trial at a time
/// per process.
class MujocoTrialRunner {
 public:
  /// `study` and `registry` must outlive the runner. Throws std::invalid_argument naming the
  /// study's file and what it has that MuJoCo's tree has not, or bad options.
  MujocoTrialRunner(const Study& study, const ControllerRegistry& registry,
                    const MujocoTrialOptions& options);
  ~MujocoTrialRunner();
  MujocoTrialRunner(const MujocoTrialRunner&) = delete;
  MujocoTrialRunner& operator=(const MujocoTrialRunner&) = delete;

  /// Runs trial `trial` of controller `controller` (an index into Study::controllers) and
  /// fills `recording`'s trace if non-null. The result reads as TrialRunner::Run()'s: failed
  /// with its time and reason on a controller's exception, a non-finite state or a sanity
  /// bound; solver.steps counts mj_step calls and solver.rhs_evaluations MuJoCo's evaluations
  /// of the dynamics (EvaluationsPerStep per step).
  TrialResult Run(std::size_t controller, std::int64_t trial, TrialRecording* recording = nullptr);

  const Study& study() const { return study_; }
  const MujocoTrialOptions& options() const { return options_; }
  MujocoPeer& peer() { return *peer_; }
  const MujocoStateMap& state_map() const { return *map_; }

 private:
  const Study& study_;
  const ControllerRegistry& registry_;
  MujocoTrialOptions options_;
  std::shared_ptr<const UvmsModel> nominal_;
  std::unique_ptr<MujocoPeer> peer_;
  std::unique_ptr<MujocoStateMap> map_;
};

/// The overrides that select RK4 with S equal substeps per sample of period h [s]:
/// integrator.kind=rk4 and integrator.rk4.max_substep_s = h / S.
std::vector<std::string> Rk4Overrides(double sample_period_s, int substeps);

/// The study file at `path` with `overrides` applied (ApplyOverride) and parsed; with `rigid`,
/// its plant made rigid (ModelParameters::rigid, ApplyRigidSwitch): the tree MuJoCo sees.
Study LoadPeerStudy(const std::string& path, const std::vector<std::string>& overrides, bool rigid,
                    const ControllerRegistry& registry);

}  // namespace uvms::peer
