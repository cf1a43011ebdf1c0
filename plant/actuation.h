#pragma once
// Thruster-level actuation: a controller's generalised demand tau_cmd is allocated to the
// vehicle's m thrusters, each thruster (and each joint actuator) follows its command through its
// own linear dynamics and saturates at its limits, and the plant receives
//
//   tau(t) = [ B f(t) ; tau_q(t) ],   B = [ d_1 ... d_m ; r_1 x d_1 ... r_m x d_m ]  (6 x m)
//
// (Fossen 2021, sec. 11.2, eq. 11.2: the thrust configuration matrix), with d_i the unit thrust
// direction and r_i the point of action of thruster i in V.
//
// The loop, per sample (studies/simulation/trial.h):
//   u_cmd = Command(tau_cmd) = [ f_cmd ; tau_q,cmd ]   allocation (below), joint limits
//   w_dot = A w + B_w u_cmd                             actuator states, held u_cmd
//   u     = sat(C w + D u_cmd)                          Output(): thrusts and joint torques
//   tau   = GeneralizedForce(u)                         what the body feels
//
// Every actuator's dynamics has unit DC gain (plant/model_parameters.h, ActuatorDynamics), so a
// held command is reached in steady state; an actuator with no dynamics has no state and
// u = sat(u_cmd). The actuator states w start at zero (at rest) and are integrated with the plant
// as extra ODE states (integrators/plant_ode.h).
//
// Allocation (AllocationMethod):
//  - kPseudoInverse: f_cmd = clamp(W^-1 B_s^T (B_s W^-1 B_s^T)^-1 S tau_v), the weighted
//    minimum-norm solution of S B f = S tau_v (W = diag of thruster weights, here I; S the
//    controlled DOFs), then clamped to each thruster's limits (Fossen 2021, eq. 11.26).
//  - kBoundedLeastSquares: f_cmd solves the minimal least-squares problem (Harkegard 2002,
//    "Efficient active set algorithms for solving constrained least squares problems in aircraft
//    control allocation", IEEE CDC, sec. 3):
//        F* = argmin_{f_min <= f <= f_max} || S (B f - tau_v) ||^2,
//        f_cmd = argmin_{f in F*} || f ||^2,
//    with S = diag(dof_weights), solved by an active-set method. A feasible demand is met
//    exactly (to rounding); an infeasible one is met best in the weighted sense, so that a DOF
//    with a larger weight is given up last (e.g. heave and attitude before surge).
//
// Immutable after construction, shareable between threads; no call after construction
// allocates.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "common/input_keys.h"
#include "plant/model_parameters.h"
#include "plant/types.h"

namespace uvms {

/// The held actuator command or output [f_1 .. f_m, tau_q1 .. tau_qn] [N, N m]; storage for
/// kMaxThrusters + kMaxJoints.
using ActuatorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxThrusters + kMaxJoints, 1>;
/// The actuators' ODE states w, stacked thruster by thruster, then joint by joint.
using ActuatorStateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxActuatorStates, 1>;

enum class AllocationMethod { kPseudoInverse, kBoundedLeastSquares };

/// How a study allocates (its "actuation": {"allocation": {...}} object).
struct AllocationOptions {
  AllocationMethod method = AllocationMethod::kBoundedLeastSquares;
  /// s_i >= 0 per vehicle DOF [Fx Fy Fz Wx Wy Wz]: the weight of that DOF's residual, its
  /// priority when the demand is infeasible; 0 = the DOF is not controlled and its demand is
  /// ignored [-].
  Vector6 dof_weights = Vector6::Ones();
  bool operator==(const AllocationOptions&) const = default;
};

/// The key table of a study's "actuation.allocation" object, which ParseAllocationOptions reads
/// through (common/input_keys.h).
InputObject AllocationInputObject();
/// {"method": "pseudo_inverse" | "bounded_least_squares", "dof_weights": [6 numbers >= 0, not all
/// 0]}; a missing key keeps its default. Throws InputError naming source, path, value, expected.
AllocationOptions ParseAllocationOptions(const nlohmann::json& j, const std::string& source,
                                         const std::string& json_path);
void to_json(nlohmann::json& j, const AllocationOptions& options);

/// B from the thrusters' geometry, 6 x m.
AllocationMatrix MakeAllocationMatrix(const std::vector<ThrusterParameters>& thrusters);

/// Throws InputError "SOURCE: JSON_PATH: VALUE: expected ..." when the allocation cannot serve
/// the study: no thrusters, or B without full rank on the controlled DOFs (the rows with
/// dof_weights > 0); VALUE names the rank and the DOFs.
void ValidateAllocation(const std::vector<ThrusterParameters>& thrusters,
                        const AllocationOptions& options, const std::string& source,
                        const std::string& json_path);

/// Why `dynamics` cannot be realised, as the WHAT of an input error ("expected WHAT"), or ""
/// when it can: kFirstOrder needs a finite T > 0; kTransferFunction needs 1 <= k <=
/// kMaxActuatorOrder, 1 <= m + 1 <= k + 1 coefficients, all finite, a_0 != 0, every pole in the
/// open left half-plane (Routh-Hurwitz: after dividing by a_0, every a_i > 0 and, for k = 3,
/// a_1 a_2 > a_3; Franklin, Powell, Emami-Naeini, Feedback Control of Dynamic Systems, sec.
/// 3.6.3) and unit DC gain |b_m / a_k - 1| <= 1e-9. Shared by the model-file parser and
/// Actuators' constructor.
std::string ActuatorDynamicsProblem(const ActuatorDynamics& dynamics);

/// The bounded least-squares allocation with its solver's account (for tests and diagnostics).
struct BoundedAllocation {
  ThrustVector thrust;        ///< f_cmd [N]
  int stage1_iterations = 0;  ///< active-set iterations of the fit [-]
  int stage2_iterations = 0;  ///< active-set iterations of the minimum norm [-]
  bool converged = false;     ///< false: an iteration cap was hit, thrust is the last iterate
};

class Actuators {
 public:
  /// From the model's thrusters and joint actuators (a model without joint actuators passes the
  /// joint torques through, unlimited and without lag). Throws std::invalid_argument where
  /// ValidateAllocation would throw.
  Actuators(const ModelParameters& model, const AllocationOptions& options);

  int num_thrusters() const { return num_thrusters_; }
  int num_joints() const { return num_joints_; }
  /// m + n, the size of a command or an output.
  int num_inputs() const { return num_thrusters_ + num_joints_; }
  /// The number of actuator ODE states, the sum of the dynamics' orders.
  int num_states() const { return num_states_; }
  const AllocationMatrix& matrix() const { return matrix_; }
  const AllocationOptions& options() const { return options_; }

  /// The held command for the generalised demand tau_cmd (6 + n): the allocated thrusts f_cmd,
  /// within the thrusters' limits, then the joint torques clamped to the joint limits.
  ActuatorVector Command(const DofVector& tau_cmd) const;
  /// The thrusts alone for a vehicle wrench [N, N m]: the allocation.
  ThrustVector Allocate(const Vector6& wrench) const;
  /// The kBoundedLeastSquares allocation of `wrench` whatever options().method, with the
  /// iteration counts; Allocate's answer under that method.
  BoundedAllocation AllocateBounded(const Vector6& wrench) const;

  /// w_dot = A w + B_w u_cmd.
  ActuatorStateVector StateDerivative(const ActuatorStateVector& w,
                                      const ActuatorVector& command) const;
  /// u = sat(C w + D u_cmd): the thrusts and joint torques actually produced.
  ActuatorVector Output(const ActuatorStateVector& w, const ActuatorVector& command) const;
  /// [B f; tau_q] for an output u, 6 + n entries.
  DofVector GeneralizedForce(const ActuatorVector& output) const;

  /// Thruster i's lower and upper thrust limits [N].
  double min_thrust(int i) const { return lower_[i]; }
  double max_thrust(int i) const { return upper_[i]; }
  /// Whether thruster i has a thrust curve; its electrical power and command at thrust f,
  /// interpolated linearly (NaN without a curve) [W], [V].
  bool has_curve(int i) const;
  double Power(int i, double thrust_N) const;
  double CommandVoltage(int i, double thrust_N) const;

 private:
  // One actuator's realisation, in controllable canonical form (Chen 1999, Linear System Theory
  // and Design, sec. 4.4) with a_0 normalised to 1.
  struct Realisation {
    int order = 0;
    int first_state = 0;                            ///< index of its first state in w
    Eigen::Matrix<double, kMaxActuatorOrder, 1> a;  ///< a_1 .. a_k (a_0 = 1)
    Eigen::Matrix<double, kMaxActuatorOrder, 1> c;  ///< output row, the strictly proper part
    double d = 1.0;                                 ///< direct feed-through
    double input_gain = 1.0;  ///< w_1' = -a . w + input_gain u (1/T for a first-order lag)
  };

  // The constructor's stages. The realisation of one actuator's dynamics (refused with `who`
  // when it has none), its states placed after those before it.
  void AddRealisation(const ActuatorDynamics& dynamics, const std::string& who);
  // Thruster i's checks, limits and curve, then its realisation.
  void AddThruster(const ThrusterParameters& thruster, int i);
  // Joint j's limit and its (at most first-order) lag.
  void AddJointActuator(const JointActuatorParameters& joint, int j);
  // The pseudo-inverse on the controlled rows and the row basis of S B, from matrix_.
  void FactorAllocation();

  int num_thrusters_ = 0;
  int num_joints_ = 0;
  int num_states_ = 0;
  AllocationOptions options_;
  AllocationMatrix matrix_;
  AllocationMatrix weighted_;  ///< S B
  /// B_c^+ scattered into the controlled columns (zero columns for the others), m x 6.
  Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxThrusters, 6> pseudo_inverse_;
  /// An orthonormal basis of the row space of S B, r x m: S B f = S B g <=> E f = E g.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxThrusters> row_basis_;
  ThrustVector lower_;
  ThrustVector upper_;
  Eigen::Matrix<double, kMaxJoints, 1> joint_limit_;   ///< +inf without a joint actuator
  std::vector<Realisation> realisations_;              ///< m + n
  std::vector<std::vector<ThrustCurvePoint>> curves_;  ///< m
};

}  // namespace uvms
