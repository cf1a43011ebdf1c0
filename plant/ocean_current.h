#pragma once
// A 3-D ocean current in the earth frame E: spatially uniform, irrotational, time-varying.
//
// Fossen 2011 (Handbook of Marine Craft Hydrodynamics and Motion Control), sec. 8.3: the speed
// V, the horizontal direction beta and the vertical angle alpha give
//   v_c_E = V [cos(alpha) cos(beta), cos(alpha) sin(beta), sin(alpha)]
// (beta from north towards east, alpha positive downwards, as E is NED). This is the spherical
// form; Fossen's flow-axes form [cos(alpha) cos(beta), sin(beta), sin(alpha) cos(beta)] differs
// for alpha, beta both non-zero, and both have |v_c| = V. Each of V, alpha, beta is a
// Gauss-Markov process x with mean mu, stationary standard deviation sigma and time constant T,
// of first or second order as acceleration_time_constant_s (T_a) is 0 or not. Every process is
// started from its stationary law, so the statistics do not depend on t. docs/ocean_current.md
// has the derivations below written out, and the measured accelerations.
//
// First order (T_a = 0, the default):
//   dx = -(x - mu)/T dt + sigma sqrt(2/T) dW,
// an Ornstein-Uhlenbeck process, discretised exactly on a grid of step h:
//   x_{k+1} = mu + exp(-h/T)(x_k - mu) + sigma sqrt(1 - exp(-2h/T)) w_k,   w_k ~ N(0, 1),
// x_0 ~ N(mu, sigma^2). Its path has no derivative, so a_c comes from the spline slopes below
// and its RMS grows as the grid is refined, about sigma / sqrt(T h).
//
// Second order (T_a > 0): a first-order process y drives x, a cascade of two first-order
// shaping filters (Gelb 1974, Applied Optimal Estimation, sec. 3.8: shaping filters, and its
// Table 3.8-1 of correlation models, whose second-order Gauss-Markov entry is the case
// T = T_a below),
//   dx/dt = -(x - mu)/T + y,    dy = -y/T_a dt + s sqrt(2/T_a) dW,
// so x is C1 and its rate x_dot = -(x - mu)/T + y is a continuous process, white noise filtered
// twice with corner frequencies 1/T and 1/T_a [rad/s]: the spectrum of x_dot,
// 2 b s^2 omega^2 / ((omega^2 + a^2)(omega^2 + b^2)), is flat between them and falls as
// 1/omega^2 above the higher one. For T > T_a, as for a current, that is 1/T_a: the stated
// bandwidth of a_c.
// With z = [x - mu, y], a = 1/T, b = 1/T_a: dz = A z dt + G dW, A = [-a 1; 0 -b],
// G = [0; s sqrt(2b)]. The stationary covariance P solves A P + P A^T + G G^T = 0, whose three
// entries give in turn P_yy = s^2, P_xy = P_yy / (a + b), P_xx = P_xy / a, hence
//   Var(x) = s^2 / (a (a + b)) = s^2 T^2 T_a / (T + T_a),
// and Var(x) = sigma^2 fixes s = sigma sqrt(a (a + b)) = sigma sqrt((T + T_a) / (T^2 T_a)), so
//   P = sigma^2 [1, a; a, a (a + b)].
// The stationary autocovariance is e^{A tau} P (tau >= 0); its x entry and minus its second
// derivative are, for T != T_a,
//   R_x(tau)    = sigma^2 (T e^{-tau/T} - T_a e^{-tau/T_a}) / (T - T_a),
//   R_xdot(tau) = sigma^2 (T e^{-tau/T_a} - T_a e^{-tau/T}) / (T T_a (T - T_a)),
// and for T = T_a their limits sigma^2 (1 + tau/T) e^{-tau/T} (Gelb's second-order
// Gauss-Markov entry) and sigma^2 (1 - tau/T) e^{-tau/T} / T^2. Var(x_dot) = R_xdot(0)
// = sigma^2 / (T T_a): T_a, a physical time, takes the place of the grid step h.
//
// Exact discretisation of the 2-state SDE (Van Loan 1978, "Computing integrals involving the
// matrix exponential", IEEE TAC 23(3)): z_{k+1} = Phi z_k + L [w1; w2]_k, Phi = exp(A h), L the
// lower Cholesky factor of Q(h) = int_0^h exp(A u) G G^T exp(A^T u) du. With alpha = a h,
// beta = b h, D = beta - alpha, phi1(c) = (1 - e^{-c}) / c, psi(D) = (e^D - 1) / D:
//   Phi = [e^{-alpha}, h e^{-beta} psi(D); 0, e^{-beta}],
//   Q = q [h^3 J2, h^2 J1; h^2 J1, h phi1(2 beta)],   q = 2 b s^2,
//   J1 = int_0^1 e^{-2 beta u} p(u) du, J2 = int_0^1 e^{-2 beta u} p(u)^2 du,
//   p(u) = (e^{D u} - 1) / D,
// which in closed form are J1 = (phi1(alpha + beta) - phi1(2 beta)) / D and
// J2 = (phi1(2 alpha) - 2 phi1(alpha + beta) + phi1(2 beta)) / D^2. At T = T_a (D = 0) these
// have a removable singularity, and near it they cancel: for |D| <= 1 the integrals are summed
// as power series in u instead (all arguments are then at most 2 in modulus; exact at D = 0;
// within 1e-14 of a quadrature of the integral in the tests), and psi(D) is computed with expm1
// (1 at D = 0). x_0 is drawn from P:
// x_0 - mu = sigma w1, y_0 = sigma (a w1 + sqrt(a b) w2), so that x_dot_0 = sigma sqrt(a b) w2
// is independent of x_0, as it must be for a stationary process.
//
// Random draws, in the order they are taken from the stream: per node, the speed, then the
// direction, then the vertical angle; one N(0, 1) (w) per process in the first-order model, two
// (w1, w2) in the second-order one. Node k thus depends on the stream's first 6 (k + 1) words
// (first order) or 12 (k + 1) words (second order) only.
//
// Bounds: the speed fed to the plant is clamp(V, 0, max_speed); the latent process is left
// unclamped so that its statistics stay those above (clamping the state would make it stick to
// the bound and bias its mean). Where V is clamped its rate is taken as 0. The angles need no
// bound: the formula holds for any angle.
//
// Interpolation: the plant needs both v_c and a_c = d(v_c)/dt (the added-mass term), so between
// grid nodes the velocity is a cubic Hermite spline on each Cartesian component of v_c_E, and
// a_c is the exact derivative of the spline. Velocity and acceleration are then both continuous
// (C1), and the integrator sees a continuous, deterministic right-hand side. The first design
// asked for linear interpolation; that makes a_c piecewise constant, jumping at every grid node,
// which is a discontinuous right-hand side every grid step: rejected for that reason. The node
// slopes are
//  - first order: central differences (Catmull-Rom), (v_{k+1} - v_{k-1}) / 2h;
//  - second order: the exact derivative by the chain rule,
//      d(v_c_E)/dt = V_dot u + V (du/dbeta beta_dot + du/dalpha alpha_dot),
//    u = v_c_E / V, with V_dot, beta_dot, alpha_dot = -(x - mu)/T + y from the nodes' states.
//    Between nodes the spline then follows the C1 path to O(h / min(T, T_a)): the spectrum of
//    x_dot is symmetric in 1/T and 1/T_a, so its bandwidth is 1/min(T, T_a), and
//    ValidateOceanCurrentParameters requires h <= T_a / 10 and h <= T / 10 for every process.
//
// All samples are drawn at construction from the stream, covering [0, duration] plus two grid
// steps of margin on each side (an adaptive integrator may probe slightly beyond the end);
// beyond the margin the current is held with zero acceleration. Sample() allocates nothing and
// the object is immutable, so one current can be shared by threads.

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "common/input_keys.h"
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
  /// T_a: 0 selects the first-order model (a_c from the grid), > 0 the second-order model of
  /// every process, with a_c bandwidth 1/T_a [rad/s]; then grid_step_s <= T_a / 10 and <= every
  /// time constant / 10 [s]
  double acceleration_time_constant_s = 0.0;
  bool operator==(const OceanCurrentParameters&) const = default;
};

/// Writes every key, with its unit in the name; acceleration_time_constant_s only when it is not
/// 0, so that a first-order current echoes in result tables exactly as before the key existed.
void to_json(nlohmann::json& j, const OceanCurrentParameters& parameters);
/// Reads the keys present (a missing key keeps its default); throws InputError naming the key, the
/// value and the bound for an unknown key, a wrong type or an out-of-range value.
void from_json(const nlohmann::json& j, OceanCurrentParameters& parameters);
/// As from_json, with the file and the JSON path of the object in error messages.
/// The key table of a study's "current" object, which ParseOceanCurrentParameters reads
/// through (common/input_keys.h).
InputObject OceanCurrentInputObject();
OceanCurrentParameters ParseOceanCurrentParameters(const nlohmann::json& j,
                                                   const std::string& source,
                                                   const std::string& json_path);
/// Throws InputError (with `source` and `json_path` as in ParseOceanCurrentParameters) if a
/// value is out of its bound: the same bounds and messages as a file's, mean_speed_mps at most
/// max_speed_mps, and, when acceleration_time_constant_s is not 0, grid_step_s at most a tenth
/// of it and of each process's time constant.
void ValidateOceanCurrentParameters(const OceanCurrentParameters& parameters,
                                    const std::string& source, const std::string& json_path);

/// A constant current: enabled, no variance [m/s, rad].
OceanCurrentParameters UniformCurrentParameters(double speed_mps, double direction_rad,
                                                double vertical_angle_rad = 0.0);

/// v_c_E = V [cos(alpha) cos(beta), cos(alpha) sin(beta), sin(alpha)] [m/s].
Vector3 CurrentVelocityFromSpeedAndAngles(double speed_mps, double direction_rad,
                                          double vertical_angle_rad);

/// The exact discretisation on a grid of step h of one second-order process z = [x - mu, y]
/// (the class comment of OceanCurrent): z_{k+1} = transition z_k + noise_factor [w1; w2].
struct SecondOrderGaussMarkovStep {
  Eigen::Matrix2d transition;        ///< Phi = exp(A h) [-, s; -, -]
  Eigen::Matrix2d noise_covariance;  ///< Q(h) [x^2, x^2/s; x^2/s, x^2/s^2], x the unit of sigma
  Eigen::Matrix2d noise_factor;      ///< lower Cholesky factor L of Q(h), L L^T = Q [x, x/s]
};

/// Phi, Q(h) and L for stationary std sigma [x], time constants T and T_a [s] and step h [s].
/// Requires sigma >= 0, T > 0, T_a > 0 and 0 < h <= T_a (the series that makes T = T_a exact
/// assumes it); throws std::invalid_argument otherwise.
SecondOrderGaussMarkovStep DiscretiseSecondOrderGaussMarkov(double sigma, double time_constant_s,
                                                            double acceleration_time_constant_s,
                                                            double h);

/// The stationary covariance of z = [x - mu, y]: sigma^2 [1, 1/T; 1/T, (1/T)(1/T + 1/T_a)]
/// [x^2, x^2/s; x^2/s, x^2/s^2].
Eigen::Matrix2d SecondOrderGaussMarkovStationaryCovariance(double sigma, double time_constant_s,
                                                           double acceleration_time_constant_s);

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
  /// The rates x_dot = -(x - mu)/T + y of the latent processes at the nodes (second-order model
  /// only; empty in the first-order one, whose paths have no derivative) [m/s^2, rad/s, rad/s].
  const std::vector<double>& node_speed_rate_mps2() const { return speed_rate_; }
  const std::vector<double>& node_direction_rate_radps() const { return direction_rate_; }
  const std::vector<double>& node_vertical_angle_rate_radps() const { return vertical_angle_rate_; }
  /// d(v_c_E)/dt at the nodes: the spline's slopes [m/s^2].
  const std::vector<Vector3>& node_acceleration_E() const { return slope_E_; }

 private:
  OceanCurrentParameters parameters_;
  double duration_s_ = 0.0;
  double t0_ = 0.0;
  double h_ = 1.0;
  std::vector<double> speed_;
  std::vector<double> direction_;
  std::vector<double> vertical_angle_;
  std::vector<double> speed_rate_;
  std::vector<double> direction_rate_;
  std::vector<double> vertical_angle_rate_;
  std::vector<Vector3> velocity_E_;
  std::vector<Vector3> slope_E_;  ///< Hermite slopes d(v_c_E)/dt at the nodes [m/s^2]

  void DrawFirstOrder(RandomStream& stream, int n);
  void DrawSecondOrder(RandomStream& stream, int n);
};

}  // namespace uvms
