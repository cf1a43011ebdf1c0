#pragma once
// A tuning campaign: every controller of a tune file tuned (TuneController, tuner.h) and
// written as a tune table (schema uvmsbench.tune/1, docs/results.md), with what a long tuning
// needs around it. What `uvmsbench tune` and the Python package's tune() call:
//
//   - the inputs checked before any work: the tune file and its study read, the output paths
//     writable and none of them one of the inputs (the tune file, the study, its model file, the
//     plugins);
//   - a checkpoint of finished evaluations' trials (OUT.checkpoint.jsonl unless named), taken
//     back with `resume`, removed once the table is written;
//   - a stop (Interrupted): rank 0 writes the controllers tuned so far and the evaluations of the
//     one being tuned, marked "complete": false, and rethrows.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "studies/tuning/cost.h"
#include "studies/tuning/optimizer.h"

namespace uvms::tuning {

struct TuneCampaignOptions {
  std::string tune_path;                       ///< the tune file
  std::string out_path;                        ///< the tune table
  std::optional<std::string> checkpoint_path;  ///< default out_path + ".checkpoint.jsonl"
  int threads = 1;
  bool pareto = false;  ///< the Pareto sweep after each tuning
  bool resume = false;  ///< continue from the checkpoint (else an existing one is refused)
  /// Rank 0's progress: "resuming from", one line per evaluation, one per tuned controller;
  /// none when null.
  std::ostream* progress = nullptr;
  /// Rank 0's line after a stop ("interrupted: wrote"); none when null.
  std::ostream* messages = nullptr;
  /// The plugin files loaded into the registry: inputs, and part of the checkpoint's identity.
  std::vector<std::string> plugins;
};

/// Runs the tuning and writes its table (rank 0). Throws InputError (before any work) for bad
/// input, Interrupted after writing the incomplete table when a stop was requested.
void RunTuneCampaign(const TuneCampaignOptions& options, const ControllerRegistry& registry);

/// How a point stands, for a person: "" when it is feasible, else "infeasible by V" (V the
/// summed normalised violation, sum_j max(0, g_j)), with the worst constraint named and its
/// excess in percent when `constraint_names` has one name per g_j; then "N failed" and "N
/// capped" trials from `tally`. E.g. "infeasible by 0.12 (settling_time_joint_s (max) +12 %),
/// 1 capped".
std::string DescribePoint(const PointValue& value, const std::vector<std::string>& constraint_names,
                          const CostTally& tally);

}  // namespace uvms::tuning
