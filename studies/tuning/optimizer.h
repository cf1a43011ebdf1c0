#pragma once
// Layer 1 of the tuner (studies/tuning/tuner.h has the overview): NLopt over the unit box with an
// injected objective. Evaluates the start (the default parameters) first, then a global phase,
// then local polishing from the best point so far, and keeps the best point it has seen: the
// result is never worse than the start.
//
// Depends on NLopt and the standard library only, so that its tests run on objectives with a
// known optimum without a plant, a study or a JSON file (the build keeps it so: the target
// uvms_tuning_optimizer links nothing else).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace uvms::tuning {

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

}  // namespace uvms::tuning
