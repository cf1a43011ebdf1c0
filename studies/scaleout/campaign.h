#pragma once
// A campaign: every controller of a study on every trial (RunTrials), written as a result table,
// with what a long run needs around it. What `uvmsbench run` and the Python package's run() call:
//
//   - the inputs checked before any work: the study parsed, the output paths writable and none
//     of them one of the inputs (the study, its model file, the plugins);
//   - a checkpoint of finished trials (OUT.checkpoint.jsonl unless named), taken back with
//     `resume`, removed once the table is written;
//   - a stop (Interrupted, studies/simulation/interrupt.h): rank 0 writes the trials finished so
//     far, every rank's, as a valid table marked "complete": false, and rethrows;
//   - under MPI, rank 0 alone writes; with a rows path the rows stream to a JSON Lines file that
//     the table names instead of holding them.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "controllers/registry.h"

namespace uvms {

struct CampaignOptions {
  std::string study_path;              ///< the study file
  std::vector<std::string> overrides;  ///< `key=value` (JSON value), applied in order
  std::string out_path;                ///< the result table
  std::optional<std::string> rows_path;        ///< the rows as JSON Lines, named by the table
  std::optional<std::string> checkpoint_path;  ///< default out_path + ".checkpoint.jsonl"
  int threads = 1;
  bool resume = false;    ///< continue from the checkpoint (else an existing one is refused)
  bool progress = false;  ///< a progress line on stderr (rank 0)
  /// Where rank 0 says what it did ("resuming from", "wrote", "interrupted: wrote"); none when
  /// null.
  std::ostream* messages = nullptr;
  /// The plugin files loaded into the registry: inputs, and part of the checkpoint's identity.
  std::vector<std::string> plugins;
};

struct CampaignResult {
  std::size_t trials = 0;     ///< rows in the table
  double wall_time_s = 0.0;   ///< timing only [s]
  /// On rank 0, the table's "controllers" (statistics and failures per controller, as written);
  /// null on the other ranks.
  nlohmann::json controllers;
};

/// Runs the campaign and writes its table. Throws InputError (before any work) for bad input,
/// Interrupted after writing the incomplete table when a stop was requested.
CampaignResult RunCampaign(const CampaignOptions& options, const ControllerRegistry& registry);

/// The short summary a person reads after a run (`uvmsbench run` on a terminal, `uvmsbench
/// summarize`): for each controller of a result table's "controllers", the mean of the headline
/// tracking metrics with their confidence interval, and how many trials failed, with the first
/// failure's reason. `table` is a whole table or its head.
std::string SummaryText(const nlohmann::json& table);

}  // namespace uvms
