#pragma once
// Reference trajectories xi_d(t) for the tracking studies, each with its first two derivatives in
// closed form, so that a controller's feed-forward xi_d_ddot is exact and not a finite difference.
//
// Three kinds, chosen in a study file by "type" (see docs of each struct for the formula):
//   helix      the seed paper's reference (Section 4): a descending circle at fixed attitude
//   setpoint   a step from one constant configuration to another at a given time
//   waypoints  rest-to-rest minimum-jerk (quintic) segments through timed configurations
//
// A Trajectory is an immutable value: Evaluate() is const, allocates nothing and may be called
// from any number of threads at once.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/input_keys.h"
#include "plant/reference.h"
#include "plant/types.h"

namespace uvms {

/// The arm's n joint angles [rad]; storage for kMaxJoints.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;

/// Seed paper, Section 4 (simulation): x = x0 + r cos(omega t), y = y0 + r sin(omega t),
/// z = z0 + w t, with omega = 2 pi / period; attitude and joints held constant. The paper's case
/// is r = 4 m, omega = 0.04 pi rad/s (period 50 s), w = 0.5 m/s (z is down: the helix descends),
/// attitude 0, q = (10, 20) deg (any n: one angle per joint). Derivatives: x' = -r omega sin, x'' = -r omega^2 cos,
/// y' = r omega cos, y'' = -r omega^2 sin, z' = w, z'' = 0.
struct HelixTrajectory {
  double radius_m = 4.0;                   ///< r [m], >= 0
  double period_s = 50.0;                  ///< 2 pi / omega [s], > 0
  double descent_rate_mps = 0.5;           ///< w, positive is down (NED) [m/s]
  Vector3 center_m = Vector3::Zero();      ///< (x0, y0, z0): the axis and the depth at t = 0 [m]
  Vector3 attitude_rad = Vector3::Zero();  ///< (phi, theta, psi), |theta| < pi/2 [rad]
  /// (q1 .. qn); by default the paper's (10, 20) deg for its 2 joints [rad]
  JointVector joints_rad = PaperJoints();

  /// The paper's (q1, q2) = (10, 20) deg [rad].
  static JointVector PaperJoints() {
    JointVector q(2);
    q << 0.17453292519943295, 0.3490658503988659;
    return q;
  }

  Reference Evaluate(double t_s) const;
  bool operator==(const HelixTrajectory&) const = default;
};

/// xi_d = initial for t < step_time, target for t >= step_time; both derivatives zero everywhere
/// (the step's impulse is deliberately not fed forward: a set-point test measures the feedback).
struct SetpointTrajectory {
  double step_time_s = 0.0;                ///< [s], >= 0
  DofVector initial = DofVector::Zero(8);  ///< xi_d before the step, 6 + n entries [m, rad]
  DofVector target = DofVector::Zero(8);   ///< xi_d from the step on, 6 + n entries [m, rad]

  Reference Evaluate(double t_s) const;
  bool operator==(const SetpointTrajectory&) const = default;
};

/// Rest-to-rest minimum-jerk segments (Flash & Hogan 1985, J. Neurosci. 5(7):1688): between
/// waypoints k and k+1, with T = t_{k+1} - t_k, u = (t - t_k) / T and d = xi_{k+1} - xi_k,
///   xi_d = xi_k + d (10 u^3 - 15 u^4 + 6 u^5),
///   xi_d' = d (30 u^2 - 60 u^3 + 30 u^4) / T,   xi_d'' = d (60 u - 180 u^2 + 120 u^3) / T^2,
/// so velocity and acceleration vanish at every waypoint and the reference is C^2. Before the
/// first waypoint and after the last the reference rests there. Every coordinate is interpolated
/// as it is written (angles are not wrapped), so a yaw from 170 to -170 deg turns through 0.
struct WaypointTrajectory {
  struct Waypoint {
    double time_s = 0.0;  ///< [s]
    DofVector xi;         ///< 6 + n entries, the same n for every waypoint [m, rad]
    bool operator==(const Waypoint&) const = default;
  };
  /// At least one; times >= 0 and strictly increasing.
  std::vector<Waypoint> waypoints;

  Reference Evaluate(double t_s) const;
  bool operator==(const WaypointTrajectory&) const = default;
};

/// One reference trajectory of any built-in kind. Default-constructed, it is the paper's helix.
class Trajectory {
 public:
  using Kind = std::variant<HelixTrajectory, SetpointTrajectory, WaypointTrajectory>;

  Trajectory() = default;
  /// Throws std::invalid_argument when the parameters break the bounds FromJson enforces or the
  /// sizes disagree (every pose 6 + n entries, n the same throughout).
  explicit Trajectory(Kind kind);

  /// Reads a study file's "trajectory" object for a model with num_joints = n joints. `source`
  /// (the file) and `json_path` (where the object sits, e.g. "/trajectory") name the place in
  /// every InputError. Missing keys take the defaults of the structs above (the helix's
  /// joints_rad: the paper's for n = 2, zeros otherwise); "type" defaults to "helix". An unknown
  /// key or type, a wrong type, a wrong array length (joints_rad: n, naming the model's n) or a
  /// value out of its bound is refused with an InputError that names the JSON path, the value
  /// and the bound.
  ///
  /// Keys (angles in rad; a pose is {"position_m": [3], "attitude_rad": [3], "joints_rad": [n]},
  /// each part defaulting to zeros):
  ///   helix:     radius_m, period_s, descent_rate_mps, center_m [3], attitude_rad [3],
  ///              joints_rad [n]
  ///   setpoint:  step_time_s, initial (pose), target (pose)
  ///   waypoints: waypoints (required): [{"time_s": t, ...pose keys...}, ...]
  static Trajectory FromJson(const nlohmann::json& object, int num_joints,
                             const std::string& source,
                             const std::string& json_path = "/trajectory");

  /// The kinds FromJson knows, sorted: "helix", "setpoint", "waypoints".
  static const std::vector<std::string_view>& KnownTypes();

  /// xi_d and its derivatives at time t [s]. Allocates nothing.
  Reference Evaluate(double t_s) const;

  /// "helix", "setpoint" or "waypoints".
  std::string_view type() const;
  /// n, the joints of the arm the trajectory is written for.
  int num_joints() const;
  const Kind& kind() const { return kind_; }

  bool operator==(const Trajectory&) const = default;

 private:
  Kind kind_;
};

/// The study-file form with every default filled in; FromJson(ToJson(t)) == t.
nlohmann::json ToJson(const Trajectory& trajectory);

/// The key tables of the trajectory types and of their poses and waypoints.
std::vector<InputObject> TrajectoryInputObjects();

}  // namespace uvms
