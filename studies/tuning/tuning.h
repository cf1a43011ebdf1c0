#pragma once
// Gain tuning with NLopt (DESIGN.md section 6; docs/tuning.md is the user's guide).
//
// A tune file (schema uvmsbench.tune/1) names a study, the controller(s) to tune, the subset of
// their tunable parameters, the cost, a training and a held-out validation range of trial
// indices, and the NLopt algorithms. The tuner minimises
//
//   J(p) = (1/N) sum_{t in training} J_t(p),   J_t = sum_i w_i m_i,t(p) / m_i,ref
//
// where m_i,t is metric i of trial t, m_i,ref the mean of metric i under the default parameters
// on the training trials, and a failed trial costs J_t = failure_penalty (large, finite: NLopt
// never sees NaN). Trial t is the same current, noise and mismatch under every parameter set
// (common random numbers), so J is a deterministic function of p and the tuner never chases
// noise. Constraints mean(m_j) <= max_j go to NLopt natively (COBYLA, ISRES) or as a penalty.
//
// The layers, each testable on its own:
//  1. Minimize(): NLopt over the unit box with an injected objective. Evaluates the start (the
//     default parameters) first, then a global phase, then local polishing from the best point
//     so far, and keeps the best point it has seen: the result is never worse than the start.
//  2. SearchSpace: unit box <-> parameter values (log scale for positive gains) and a complete
//     parameter object the registry accepts.
//  3. TuneController(): the cost over trials (an injected TrialSetRunner, or the simulation),
//     the held-out validation and the Pareto sweep.
// Every rank of an MPI run drives NLopt identically, because every evaluation's trial results
// are gathered on every rank (parallel::DistributedMap) before the cost is formed.

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "studies/simulation/study.h"

namespace uvms::tuning {

// --- 1. The optimiser core --------------------------------------------------------------------

/// Which NLopt algorithms run, with their budgets and tolerances. "none" skips a phase.
struct AlgorithmSettings {
  /// Global phase: GN_DIRECT, GN_DIRECT_L, GN_DIRECT_L_RAND, GN_CRS2_LM, GN_ISRES, GN_ESCH, or
  /// "none". DIRECT-L is the default because it is deterministic and needs no seed.
  std::string global = "GN_DIRECT_L";
  /// Local phase: LN_SBPLX, LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, LN_PRAXIS, or "none".
  std::string local = "LN_SBPLX";
  int global_evaluations = 60;  ///< objective calls the global phase may make [-]
  int local_evaluations = 40;   ///< objective calls the local phase may make [-]
  /// Local stopping tolerances, relative, on the unit-box coordinates and on the cost. The
  /// global phase stops on its budget alone: a tolerance would end a stochastic search early.
  double xtol_rel = 1e-4;  ///< [-]
  double ftol_rel = 1e-6;  ///< [-]
  /// Initial step of the local phase, as a fraction of each variable's range: small, because
  /// after a global phase the local one polishes rather than explores [-].
  double local_initial_step = 0.1;
  std::uint64_t seed = 1;  ///< nlopt::srand before each phase: CRS2, ISRES, ESCH are random
  bool operator==(const AlgorithmSettings&) const = default;
};

/// The names Minimize accepts for each phase (without "none").
const std::vector<std::string>& GlobalAlgorithms();
const std::vector<std::string>& LocalAlgorithms();
/// Whether NLopt takes inequality constraints natively for this algorithm (else a penalty).
bool HandlesConstraints(const std::string& algorithm);

/// The value of one point: the cost (finite) and the constraint values g_j, feasible when every
/// g_j <= 0. g_j is normalised, (mean m_j - max_j) / max_j, so penalties compare across metrics.
struct PointValue {
  double cost = 0.0;
  std::vector<double> excess;
  /// sum_j max(0, g_j).
  double Violation() const;
  bool Feasible() const { return Violation() == 0.0; }
};

/// Strict order used to keep the best point: a feasible point beats an infeasible one; among
/// feasible points the lower cost wins, among infeasible ones the lower violation. Ties keep the
/// earlier point, so the default parameters stay best unless something is strictly better.
bool Better(const PointValue& a, const PointValue& b);

/// The objective: unit-box coordinates u in [0, 1]^n -> value. Must return a finite cost and a
/// fixed number of constraint values.
using PointFunction = std::function<PointValue(const std::vector<double>& u)>;

struct OptimizerPoint {
  std::vector<double> u;
  PointValue value;
  std::string phase;  ///< "start", "global" or "local": the phase that first asked for it
};

struct PhaseSummary {
  std::string phase;
  std::string algorithm;
  int calls = 0;       ///< objective calls NLopt made (repeats included)
  int new_points = 0;  ///< distinct points first evaluated in this phase
  bool native_constraints = false;
  /// NLopt's result ("MAXEVAL_REACHED", "XTOL_REACHED", ...), "ROUNDOFF_LIMITED",
  /// "FORCED_STOP", or "FAILURE: message". None of them loses the best point.
  std::string outcome;
};

struct OptimizerResult {
  std::vector<OptimizerPoint> points;  ///< distinct points, in the order first evaluated
  std::size_t best = 0;                ///< index into points
  std::vector<PhaseSummary> phases;
};

/// Minimises f over [0, 1]^dimension. `start` is evaluated first and may lie outside the box
/// (defaults need not satisfy tighter bounds); the global phase follows, then the local phase
/// from the best point so far (clamped into the box). A point asked for twice is evaluated once.
/// `constraint_penalty` multiplies the violation in the objective of a phase whose algorithm
/// takes no constraints. Throws std::invalid_argument for an unknown algorithm, a start of the
/// wrong size or a non-finite cost; rethrows whatever f throws.
OptimizerResult Minimize(const PointFunction& f, std::size_t dimension,
                         const std::vector<double>& start, const AlgorithmSettings& settings,
                         double constraint_penalty);

// --- The tune file ----------------------------------------------------------------------------

/// Trial indices [begin, end).
struct TrialRange {
  std::int64_t begin = 0;
  std::int64_t end = 0;
  std::int64_t size() const { return end - begin; }
  bool Overlaps(const TrialRange& other) const { return begin < other.end && other.begin < end; }
  bool operator==(const TrialRange&) const = default;
};

/// How a per-DOF parameter is searched.
enum class DofGrouping {
  kAll,     ///< one variable for all 8 DOFs (the default: fewest variables)
  kGroups,  ///< one per group: translation (x y z), rotation (phi theta psi), joints (q1 q2)
  kEach,    ///< one per DOF
};

/// One parameter to tune, with optional bounds tighter than the registry's [its unit].
struct ParameterChoice {
  std::string name;
  std::optional<double> lower;
  std::optional<double> upper;
};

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

/// --pareto: sweep the chattering weight (or a bound on it) and trace the front of tracking
/// error against chattering.
struct ParetoSettings {
  std::string metric = "tv_tau_per_s";  ///< whose weight or bound is swept; also the x axis
  std::string y_metric = "rms_position_error_m";
  std::vector<double> weights = {0.1, 0.3, 1.0, 3.0, 10.0};  ///< used unless bounds are given
  std::vector<double> bounds;  ///< constraint bounds on `metric` [its unit]
  int local_evaluations = 20;  ///< local polishing budget per sweep point [-]
};

struct TuneSpec {
  std::string source;             ///< the tune file, for messages
  nlohmann::json document;        ///< as read, echoed into the output
  std::string study_path;         ///< resolved against the tune file's folder
  nlohmann::json study_document;  ///< the study with study_overrides applied
  std::vector<std::string> controllers;
  std::map<std::string, std::vector<ParameterChoice>> parameters;  ///< per controller
  DofGrouping grouping = DofGrouping::kAll;
  CostSettings cost;
  TrialRange training{0, 8};
  TrialRange validation{1000, 1016};
  AlgorithmSettings algorithm;
  ParetoSettings pareto;
};

/// Checks a tune document completely, study included, before any trial runs; every refusal is an
/// InputError naming the file, the JSON path, the value and what was expected.
TuneSpec ParseTuneFile(const nlohmann::json& document, const std::string& source,
                       const ControllerRegistry& registry);
TuneSpec LoadTuneFile(const std::string& path, const ControllerRegistry& registry);
/// The spec with every default filled in, as the output echoes it.
nlohmann::json ToJson(const TuneSpec& spec);

/// The metrics a tuning records per trial: the cost's and constraints' metrics, the Pareto
/// axes and the headline tracking, chattering and effort metrics; sorted, no repeats.
std::vector<std::string> TrackedMetrics(const TuneSpec& spec);

// --- 2. The search space ----------------------------------------------------------------------

/// One search variable: a scalar parameter, or a per-DOF parameter over a set of DOFs. Over its
/// DOFs the value keeps the baseline's proportions, value_i = v ratio_i, with v the value on the
/// lead DOF (the first with a non-zero baseline), so a "per_dof": false tuning of PID gains
/// scales the default gains instead of flattening them; where the baseline is uniform v is
/// simply the value.
struct SearchVariable {
  std::string name;       ///< "eps", "eps[translation]", "kp[x]"
  std::string parameter;  ///< the registry's name
  std::vector<int> dofs;  ///< empty for a scalar parameter
  Vector8 ratio = Vector8::Ones();
  bool log_scale = false;
  double lower = 0.0;     ///< of v, so that every value_i is within the bounds [unit]
  double upper = 0.0;     ///< [unit]
  double baseline = 0.0;  ///< v of the baseline parameters [unit]
};

class SearchSpace {
 public:
  /// `baseline` is a resolved parameter object of `entry` (the study's or the registry's
  /// defaults). Throws InputError for an unknown, non-tunable or repeated parameter, bounds
  /// outside the registry's or empty, or an empty parameter set.
  SearchSpace(const ControllerEntry& entry, const nlohmann::json& baseline,
              const std::vector<ParameterChoice>& choices, DofGrouping grouping,
              const std::string& source, const std::string& json_path);

  const std::string& controller() const { return entry_->name; }
  std::size_t dimension() const { return variables_.size(); }
  const std::vector<SearchVariable>& variables() const { return variables_; }
  const nlohmann::json& baseline() const { return baseline_; }

  /// v of every variable at the baseline.
  std::vector<double> BaselineValues() const;
  /// v -> u in the unit box (log-spaced for a log-scale variable); outside [0, 1] when v is
  /// outside the variable's bounds.
  std::vector<double> ToUnit(const std::vector<double>& values) const;
  /// u -> v, u clamped into [0, 1] first.
  std::vector<double> FromUnit(const std::vector<double>& u) const;
  /// The baseline with the variables set to `values`: a complete, resolved parameter object.
  nlohmann::json Parameters(const std::vector<double>& values) const;
  /// {variable name: v}.
  nlohmann::json VariablesJson(const std::vector<double>& values) const;
  /// The variables as the output describes them.
  nlohmann::json ToJson() const;

 private:
  const ControllerEntry* entry_;
  nlohmann::json baseline_;
  std::vector<SearchVariable> variables_;
};

// --- 3. Tuning one controller -----------------------------------------------------------------

/// One trial of one parameter set: ok or failed, and the tracked metrics in TrackedMetrics()
/// order (NaN where the trial failed).
struct TrialOutcome {
  std::int64_t trial = 0;
  bool ok = true;
  std::string failure_reason;
  std::vector<double> metrics;
};

/// Runs a parameter set (complete, resolved) on every trial of a range. Must be deterministic:
/// the same parameters and range give the same outcomes, on every rank.
using TrialSetRunner = std::function<std::vector<TrialOutcome>(const nlohmann::json& params,
                                                               const TrialRange& trials)>;

/// The simulation: `controller` with the given parameters in `study` (only the controller list
/// is replaced), its trials spread over `threads` threads and the MPI ranks, the results
/// gathered on every rank. `study` and `registry` must outlive the runner.
TrialSetRunner SimulationRunner(const Study& study, const ControllerRegistry& registry,
                                const std::string& controller,
                                const std::vector<std::string>& metrics, int threads);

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

/// One parameter set the tuner ran on the training trials.
struct Evaluation {
  std::size_t index = 0;
  std::string phase;           ///< "default", "global", "local", "pareto:<k>:local"
  std::vector<double> u;       ///< its point in the unit box
  std::vector<double> values;  ///< v of every search variable
  std::vector<TrialOutcome> trials;
  PointValue value;          ///< under the tuning's cost
  double wall_time_s = 0.0;  ///< timing only [s]
};

/// A trial set's per-trial cost and metrics, for default-against-tuned statistics.
struct TrialSetResult {
  TrialRange range;
  std::vector<TrialOutcome> trials;
};

struct ParetoPoint {
  double swept = 0.0;          ///< the weight or the bound
  std::size_t evaluation = 0;  ///< the sweep's best, an index into evaluations
  int evaluations_used = 0;    ///< new evaluations this sweep point ran [-]
  TrialSetResult validation;
};

struct ControllerTuning {
  std::string controller;
  std::vector<std::string> metrics;  ///< TrackedMetrics order
  CostSettings cost;
  /// m_i,ref of every tracked metric (NaN where the default cannot produce it).
  std::map<std::string, double> references;
  std::vector<Evaluation> evaluations;  ///< evaluation 0 is the default
  std::vector<PhaseSummary> phases;
  std::size_t best = 0;
  int search_evaluations = 0;  ///< evaluations of the main search, the default included [-]
  TrialSetResult validation_default;
  TrialSetResult validation_tuned;
  std::vector<ParetoPoint> pareto;  ///< empty without --pareto
  double wall_time_s = 0.0;
};

/// Reports each evaluation as it finishes (for progress on stderr).
using EvaluationObserver =
    std::function<void(const Evaluation& evaluation, const Evaluation& best)>;

/// Tunes one controller: the default first (it sets m_ref), then Minimize, then the default and
/// the best on the validation trials, then the Pareto sweep if asked for.
ControllerTuning TuneController(const TuneSpec& spec, const SearchSpace& space,
                                const TrialSetRunner& runner, bool pareto,
                                const EvaluationObserver& observer = {});

/// The deterministic part of a tuning's output (no wall times): search space, references,
/// every evaluation, the best parameters and the study entry, default against tuned on the
/// training and validation sets with paired confidence intervals, and the Pareto front.
nlohmann::json ToJson(const TuneSpec& spec, const SearchSpace& space,
                      const ControllerTuning& tuning, bool pareto);
/// Wall times of a tuning.
nlohmann::json TimingJson(const ControllerTuning& tuning);

/// The study-file controller entry {"name", "label", "params"} of the tuned parameters.
nlohmann::json TunedControllerEntry(const SearchSpace& space, const ControllerTuning& tuning);

/// The baseline of `controller` in a study: its entry's parameters when the study lists it
/// (by label, then by name), else the registry's defaults; resolved either way.
nlohmann::json BaselineParameters(const Study& study, const ControllerRegistry& registry,
                                  const std::string& controller);

}  // namespace uvms::tuning
