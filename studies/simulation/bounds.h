#pragma once
// The matched-disturbance bound a sliding-mode design needs, and the noise level of s, along a
// study's reference (`uvmsbench bounds`; docs/bounds.md).
//
// Why J Mhat^-1. Let the true plant be M zeta_dot + b = tau and the controller's nominal model
// Mhat zeta_dot + bhat, with ID(a) = M a + b and IDhat(a) = Mhat a + bhat its inverse dynamics at
// the same (xi, zeta). The sliding-mode law (controllers/sliding_mode.h) applies
// tau = IDhat(zeta_dot_ref), zeta_dot_ref = J^-1 (xi_dd_ref - J_dot zeta). Then
//   Mhat zeta_dot_ref + bhat = M zeta_dot + b   <=>   zeta_dot = zeta_dot_ref - Mhat^-1 Delta,
//   Delta = ID(zeta_dot) - IDhat(zeta_dot) = tau_true - tau_nominal at the actual acceleration,
// so xi_ddot = J zeta_dot + J_dot zeta = xi_dd_ref - J Mhat^-1 Delta and, with
// xi_dd_ref = xi_d_ddot + c e_dot + r(s),
//   s_dot = c e_dot + xi_d_ddot - xi_ddot = -r(s) + d,     d = J Mhat^-1 (tau_true - tau_nominal).
// In xi coordinates this is the d = Mhat_xi^-1 J^-T (tau_true - tau_nominal) with
// Mhat_xi = J^-T Mhat J^-1 (seed paper eq. 4): Mhat_xi^-1 J^-T = J Mhat^-1 J^T J^-T = J Mhat^-1.
// d is an acceleration in xi coordinates [m/s^2 | rad/s^2], the units of the switching gain eps;
// the law keeps s on the surface where eps_i > |d_i|.
//
// Approximation: d is evaluated along the reference (xi = xi_d, zeta = zeta_d =
// J^-1 xi_d_dot, zeta_dot = zeta_dot_d = J^-1 (xi_d_ddot - J_dot zeta_d)), which is where the
// closed loop sits once it slides, and with Mhat (the controller's own inertia) as derived above.
// tau_true is the true plant's inverse dynamics with the trial's ocean current (velocity and
// acceleration) and waves, tau_nominal the trial's nominal model without current (controllers never see it).
//
// Noise level of s. With measurement noise n_xi ~ N(0, sigma_xi^2), n_zeta ~ N(0, sigma_zeta^2),
// independent per DOF, the controller's s = c (xi_d - xi_m) + xi_d_dot - J(xi_m) zeta_m has, to
// first order about the reference,
//   sigma_s,i^2 = sum_k (c_i delta_ik + d(J zeta_d)_i / d xi_k)^2 sigma_xi,k^2
//                 + sum_j J_ij^2 sigma_zeta,j^2.
// d(J zeta_d)/d xi is the attitude noise turning the measured velocity (k = phi, theta, psi). At
// rest it vanishes and this is sigma_s,i^2 = c_i^2 sigma_xi,i^2 + sum_j J_ij^2 sigma_zeta,j^2;
// on the paper's helix it adds a few per cent to sigma_s of x, y, z.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "plant/ocean_current.h"
#include "plant/reference.h"
#include "plant/uvms_model.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms {

/// The noise level of s for one surface slope c.
struct SurfaceNoise {
  std::string label;  ///< the controller's label, or "c=1"
  DofVector c;        ///< sliding-surface slope, 6 + n entries [1/s]
  DofVector p50;      ///< median of sigma_s over the samples [m/s | rad/s]
  DofVector max;      ///< largest sigma_s over the samples [m/s | rad/s]
};

struct DisturbanceBounds {
  std::string study;   ///< the study's name
  std::string source;  ///< its file
  std::int64_t trials = 0;
  std::int64_t samples_per_trial = 0;
  DofVocabulary dofs;  ///< the study model's DOFs, naming the rows
  /// Quantiles (type 7) and maximum of |d_i| pooled over every sample of every trial
  /// [m/s^2 | rad/s^2].
  DofVector d_abs_p50;
  DofVector d_abs_p99;
  DofVector d_abs_max;
  /// max_k |d_i(t_k)| of each trial, in trial order [m/s^2 | rad/s^2].
  std::vector<DofVector> d_abs_max_per_trial;
  /// One entry per controller of the study whose parameters hold a per-DOF "c", in study order,
  /// then "c=1". Zero when noise is off.
  std::vector<SurfaceNoise> sigma_s;
};

/// The units of d for a model of num_dof = 6 + n DOFs ("m/s^2" | "rad/s^2"), ordered like xi:
/// the "units" of ToJson (its "dofs" are DisturbanceBounds::dofs' names).
std::vector<std::string> DisturbanceUnits(int num_dof);

/// zeta_d = J^-1 xi_d_dot [m/s, rad/s] and zeta_dot_d = J^-1 (xi_d_ddot - J_dot zeta_d)
/// [m/s^2, rad/s^2] of one reference point.
struct BodyReference {
  DofVector zeta;
  DofVector zeta_dot;
};
BodyReference BodyReferenceOf(const Reference& reference);

/// d = J Mhat^-1 (tau_true - tau_nominal) at one reference point: `plant` with `current`,
/// `nominal` without [m/s^2 | rad/s^2]. Throws std::domain_error at the Euler singularity.
DofVector MatchedDisturbance(const UvmsModel& plant, const UvmsModel& nominal,
                             const Reference& reference, const CurrentSample& current);

/// d at every control sample t_k = k / control_rate_hz of the study's reference, k = 0..K-1,
/// for the given models; `current` may be null (no current), `waves` null (no waves): the waves'
/// flow is sampled at each body along the reference, as the plant samples it.
std::vector<DofVector> DisturbanceAlongReference(const Study& study, const UvmsModel& plant,
                                                 const UvmsModel& nominal,
                                                 const OceanCurrent* current,
                                                 const FlowField* waves = nullptr);

/// sigma_s at one reference point for slope c and the noise levels (formula above)
/// [m/s | rad/s].
DofVector SurfaceNoiseStd(const Reference& reference, const DofVector& c,
                          const DofVector& xi_noise_std, const DofVector& zeta_noise_std);

/// |d| of trial `trial` at every control sample, with its ocean current (as TrialRunner::Run
/// draws it) and its nominal model (TrialRunner::NominalParameters): num_dof raw doubles per
/// sample, so that threads and ranks hand back exact bits (ComputeDisturbanceBounds,
/// studies/scaleout/disturbance_trials.h, runs the trials). Throws std::domain_error if the
/// reference meets the Euler singularity.
std::string TrialDisturbanceBytes(const Study& study, const TrialRunner& runner,
                                  std::int64_t trial);

/// The bounds of trials 0..K-1 from their TrialDisturbanceBytes, in trial order, and sigma_s of
/// every controller with a per-DOF "c" along the study's reference.
DisturbanceBounds PoolDisturbanceBounds(const Study& study,
                                        const std::vector<std::string>& per_trial);

/// Schema "uvmsbench.bounds/1": schema, study, source, trials, samples_per_trial, dofs, units,
/// d_abs {p50, p99, max}, d_abs_max_per_trial, sigma_s {label: {c, p50, max}}, formula.
nlohmann::json ToJson(const DisturbanceBounds& bounds);

/// The table `uvmsbench bounds` prints: a header line, then one row per DOF with the unit,
/// p50, p99 and max of |d| and the median sigma_s of the first sliding-mode controller.
std::string FormatDisturbanceBounds(const DisturbanceBounds& bounds);

}  // namespace uvms
