#pragma once
// A 3-D ocean current in the earth frame E: spatially uniform, irrotational, time-varying.
//
// Fossen 2011 (Handbook of Marine Craft Hydrodynamics and Motion Control), sec. 8.3: the speed
// V, the horizontal direction beta and the vertical angle alpha give
//   v_c_E = V [cos(alpha) cos(beta), cos(alpha) sin(beta), sin(alpha)]
// (beta from north towards east, alpha positive downwards, as E is NED). This is the spherical
// form; Fossen's flow-axes form [cos(alpha) cos(beta), sin(beta), sin(alpha) cos(beta)] differs
// for alpha, beta both non-zero, and both have |v_c| = V. Each of V, alpha, beta
// is a first-order Gauss-Markov process dx = -(x - mu)/T dt + sigma sqrt(2/T) dW, whose exact
// discretisation on a grid of step h is
//   x_{k+1} = mu + exp(-h/T)(x_k - mu) + sigma sqrt(1 - exp(-2h/T)) w_k,   w_k ~ N(0, 1)
// with sigma the stationary standard deviation (DESIGN.md sec. 2). x_0 is drawn from the
// stationary law N(mu, sigma^2), so the statistics do not depend on t.
//
// Bounds: the speed fed to the plant is clamp(V, 0, max_speed); the latent process is left
// unclamped so that its statistics stay those above (clamping the state would make it stick to
// the bound and bias its mean). The angles need no bound: the formula holds for any angle.
//
// Interpolation: the plant needs both v_c and a_c = d(v_c)/dt (the added-mass term), so between
// grid nodes the velocity is a cubic Hermite spline with central-difference slopes
// (Catmull-Rom) on each Cartesian component of v_c_E. Velocity and acceleration are then both
// continuous (C1), and the integrator sees a continuous, deterministic right-hand side. DESIGN.md
// asks for linear interpolation; that makes a_c piecewise constant, jumping at every grid node,
// which is a discontinuous right-hand side every grid step: rejected for that reason. The slope
// at a node is (v_{k+1} - v_{k-1}) / 2h, and a_c is the exact derivative of the spline.
//
// All samples are drawn at construction from the stream, covering [0, duration] plus two grid
// steps of margin on each side (an adaptive integrator may probe slightly beyond the end);
// beyond the margin the current is held with zero acceleration. Sample() allocates nothing and
// the object is immutable, so one current can be shared by threads.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "plant/random.h"
#include "plant/types.h"

namespace uvms {

struct OceanCurrentParameters {
  bool enabled = false;                           ///< off: Sample() returns zero
  double mean_speed_mps = 0.3;                    ///< mu_V [m/s]
  double speed_sigma_mps = 0.05;                  ///< stationary std of V [m/s]
  double speed_time_constant_s = 60.0;            ///< T_V [s]
  double mean_direction_rad = 0.0;                ///< mu_beta, horizontal, from north to east [rad]
  double direction_sigma_rad = 0.1;               ///< stationary std of beta [rad]
  double direction_time_constant_s = 120.0;       ///< T_beta [s]
  double mean_vertical_angle_rad = 0.0;           ///< mu_alpha, positive downwards [rad]
  double vertical_angle_sigma_rad = 0.02;         ///< stationary std of alpha [rad]
  double vertical_angle_time_constant_s = 120.0;  ///< T_alpha [s]
  double grid_step_s = 0.1;                       ///< h, the step of the process grid [s]
  double max_speed_mps = 2.0;  ///< the speed fed to the plant is clamped to this [m/s]
  bool operator==(const OceanCurrentParameters&) const = default;
};

/// Writes every key, with its unit in the name.
void to_json(nlohmann::json& j, const OceanCurrentParameters& parameters);
/// Reads the keys present (a missing key keeps its default); throws InputError naming the key, the
/// value and the bound for an unknown key, a wrong type or an out-of-range value.
void from_json(const nlohmann::json& j, OceanCurrentParameters& parameters);
/// As from_json, with the file and the JSON path of the object in error messages.
OceanCurrentParameters ParseOceanCurrentParameters(const nlohmann::json& j,
                                                   const std::string& source,
                                                   const std::string& json_path);
/// Throws InputError (with `source` and `json_path` as in ParseOceanCurrentParameters) if a
/// value is out of its bound: the same bounds and messages as a file's, and mean_speed_mps at
/// most max_speed_mps.
void ValidateOceanCurrentParameters(const OceanCurrentParameters& parameters,
                                    const std::string& source, const std::string& json_path);

/// A constant current: enabled, no variance [m/s, rad].
OceanCurrentParameters UniformCurrentParameters(double speed_mps, double direction_rad,
                                                double vertical_angle_rad = 0.0);

/// v_c_E = V [cos(alpha) cos(beta), cos(alpha) sin(beta), sin(alpha)] [m/s].
Vector3 CurrentVelocityFromSpeedAndAngles(double speed_mps, double direction_rad,
                                          double vertical_angle_rad);

class OceanCurrent {
 public:
  /// Draws the processes on [0, duration_s] from `stream` (normally the trial's
  /// RandomPurpose::kOceanCurrent stream). Throws InputError for parameters out of bound and
  /// std::invalid_argument for a negative or non-finite duration.
  OceanCurrent(const OceanCurrentParameters& parameters, double duration_s, RandomStream stream);

  const OceanCurrentParameters& parameters() const { return parameters_; }
  double duration_s() const { return duration_s_; }

  /// v_c_E(t) and a_c_E(t) [m/s, m/s^2]; continuous in t, allocation-free.
  CurrentSample Sample(double t) const;

  /// The grid: node k is at time first_node_time_s() + k * grid_step_s.
  double first_node_time_s() const { return t0_; }
  int num_nodes() const { return static_cast<int>(velocity_E_.size()); }
  /// The latent processes at the nodes (before the speed clamp) [m/s, rad, rad].
  const std::vector<double>& node_speed_mps() const { return speed_; }
  const std::vector<double>& node_direction_rad() const { return direction_; }
  const std::vector<double>& node_vertical_angle_rad() const { return vertical_angle_; }
  /// v_c_E at the nodes, after the clamp [m/s].
  const std::vector<Vector3>& node_velocity_E() const { return velocity_E_; }

 private:
  OceanCurrentParameters parameters_;
  double duration_s_ = 0.0;
  double t0_ = 0.0;
  double h_ = 1.0;
  std::vector<double> speed_;
  std::vector<double> direction_;
  std::vector<double> vertical_angle_;
  std::vector<Vector3> velocity_E_;
  std::vector<Vector3> slope_E_;  ///< Hermite slopes d(v_c_E)/dt at the nodes [m/s^2]
};

}  // namespace uvms
