#pragma once
// Gain tuning with NLopt (docs/tuning.md: the method, the tune file and the output).
//
// A tune file names a study, the controller(s) to tune, the subset of their tunable parameters,
// the cost, a training and a held-out validation range of trial indices, and the NLopt
// algorithms. The tuner minimises
//
//   J(p) = (1/N) sum_{t in training} J_t(p),   J_t = sum_i w_i m_i,t(p) / m_i,ref
//
// where m_i,t is metric i of trial t, m_i,ref the mean of metric i under the default parameters
// on the training trials, and a failed trial costs J_t = failure_penalty (large, finite: NLopt
// never sees NaN). Trial t is the same current, noise and mismatch under every parameter set
// (common random numbers), so J is a deterministic function of p and the tuner never chases
// noise. Constraints mean(m_j) <= max_j go to NLopt natively (COBYLA, ISRES) or as a penalty.
//
// The layers, each testable on its own, each a .h/.cc pair in studies/tuning/:
//  optimizer     Minimize(): NLopt over the unit box with an injected objective (NLopt only).
//  search_space  SearchSpace: unit box <-> parameter values, a complete parameter object.
//  cost          CostModel: J_t, J and the constraint values from a parameter set's trials.
//  tune_file     TuneSpec: the tune file, read and checked before any trial runs.
//  tuner         TuneController() (this file): the cost over trials (an injected
//                TrialSetRunner, or the simulation), the held-out validation, the Pareto sweep.
//  report        The JSON of a tuning's result, and the Pareto front.
// Every rank of an MPI run drives NLopt identically, because every evaluation's trial results
// are gathered on every rank (parallel::DistributedMap) before the cost is formed.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "studies/scaleout/checkpoint.h"
#include "studies/simulation/study.h"
#include "studies/tuning/cost.h"
#include "studies/tuning/optimizer.h"
#include "studies/tuning/search_space.h"
#include "studies/tuning/tune_file.h"

namespace uvms::tuning {

/// Runs a parameter set (complete, resolved) on every trial of a range. Must be deterministic:
/// the same parameters and range give the same outcomes, on every rank.
using TrialSetRunner = std::function<std::vector<TrialOutcome>(const nlohmann::json& params,
                                                               const TrialRange& trials)>;

/// The simulation: `controller` with the given parameters in `study` (only the controller list
/// is replaced), its trials spread over `threads` threads and the MPI ranks, the results
/// gathered on every rank. With a checkpoint, each call is one of its maps, tagged with the
/// parameters and the trial range, so that a resumed tuning takes back the trials it finished.
/// `study`, `registry` and `checkpoint` must outlive the runner.
TrialSetRunner SimulationRunner(const Study& study, const ControllerRegistry& registry,
                                const std::string& controller,
                                const std::vector<std::string>& metrics, int threads,
                                Checkpoint* checkpoint = nullptr);

/// The one place a trial outcome leaves its type: the bytes parallel::DistributedMap carries
/// between ranks, so that every rank forms the cost from the same bytes. JSON text, because
/// nlohmann writes a double so that it reads back exactly; a NaN (or infinite) metric is
/// written as null and read back as NaN. The trial index does not travel: the receiver knows it.
std::string TrialOutcomeToBytes(const TrialOutcome& outcome);
TrialOutcome TrialOutcomeFromBytes(const std::string& bytes, std::int64_t trial);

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
/// the best on the validation trials, then the Pareto sweep if asked for. Throws InputError when
/// a weighted metric has no fixed reference and the default cannot produce it.
ControllerTuning TuneController(const TuneSpec& spec, const SearchSpace& space,
                                const TrialSetRunner& runner, bool pareto,
                                const EvaluationObserver& observer = {});

}  // namespace uvms::tuning
