#pragma once
// Layer 3 of the tuner (studies/tuning/tuner.h has the overview): the cost of a parameter set
// from its trials,
//
//   J = (1/N) sum_t J_t,   J_t = sum_i w_i m_i,t / m_i,ref,
//
// a failed trial costing J_t = failure_penalty (large, finite: NLopt never sees NaN), and the
// normalised constraint values g_j = (mean_t m_j,t - max_j) / max_j.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "studies/tuning/optimizer.h"

namespace uvms::tuning {

struct MetricConstraint {
  std::string metric;
  double max = 0.0;  ///< > 0, in the metric's unit
};

struct CostSettings {
  /// metric -> weight w_i >= 0 (at least one positive). Default: RMS position and attitude
  /// error and chattering (TV of tau per second) 1 each, effort 0.5, because part of the effort
  /// (weight in water, the current) is set by the task and cannot be tuned away.
  std::map<std::string, double> weights = {{"rms_position_error_m", 1.0},
                                           {"rms_attitude_error_deg", 1.0},
                                           {"tv_tau_per_s", 1.0},
                                           {"effort_N2_s", 0.5}};
  std::vector<MetricConstraint> constraints;
  double failure_penalty = 1e3;     ///< J_t of a failed trial [-]
  double constraint_penalty = 1e2;  ///< per unit of normalised violation, for penalty phases [-]
  /// Fixed m_i,ref instead of the default parameters' means (e.g. to compare tunings) [unit].
  std::map<std::string, double> references;
};

/// One trial of one parameter set: ok or failed, and the tracked metrics in TrackedMetrics()
/// order (NaN where the trial failed or could not produce the metric).
struct TrialOutcome {
  std::int64_t trial = 0;
  bool ok = true;
  std::string failure_reason;
  std::vector<double> metrics;
};

/// Mean of metric i over the trials that did not fail and produced it; NaN if none did.
double MeanOfFinite(const std::vector<TrialOutcome>& trials, std::size_t i);

/// The cost of a parameter set from its trials: J_t per trial and J = mean_t J_t, with the
/// constraint values g_j = (mean_t m_j,t - max_j) / max_j over the trials that did not fail.
class CostModel {
 public:
  /// `references` holds m_i,ref > 0 for every metric with a positive weight; `metrics` is the
  /// order of TrialOutcome::metrics. std::invalid_argument otherwise.
  CostModel(CostSettings settings, std::vector<std::string> metrics,
            std::map<std::string, double> references);
  /// J_t: failure_penalty for a failed trial or one missing a weighted metric, and never more.
  double TrialCost(const TrialOutcome& trial) const;
  std::vector<double> TrialCosts(const std::vector<TrialOutcome>& trials) const;
  PointValue Value(const std::vector<TrialOutcome>& trials) const;

 private:
  CostSettings settings_;
  std::vector<std::string> metrics_;
  std::map<std::string, double> references_;
  std::vector<std::pair<std::size_t, double>> weighted_;     ///< metric index, w_i / m_i,ref
  std::vector<std::pair<std::size_t, double>> constrained_;  ///< metric index, max_j
};

}  // namespace uvms::tuning
