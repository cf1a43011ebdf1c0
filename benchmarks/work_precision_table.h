#pragma once
// What the two work-precision programs share (uvms_work_precision, uvms_work_precision_rigid):
// the metrics compared with the reference, the thread CPU clock they time trials on, their common
// options (parsed by the programs' one parser, studies/scaleout/arguments.h) and the writing of a
// uvmsbench.work_precision/1 table (results/work_precision.schema.json).

#include <time.h>

#include <array>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "controllers/registry.h"
#include "studies/analysis/metrics.h"
#include "studies/scaleout/arguments.h"

namespace uvms::work_precision {

/// The built-in controllers, built once.
inline const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

/// The metrics compared against the reference: the tracking RMS of the three groups.
inline constexpr std::array<const char*, 3> kCompared{
    "rms_position_error_m", "rms_attitude_error_deg", "rms_joint_error_deg"};

/// kCompared, then the rest of the headline the tables publish (recorded, not compared).
inline nlohmann::json Headline(const TrialMetrics& m) {
  return {{"rms_position_error_m", m.position_error.rms},
          {"rms_attitude_error_deg", m.attitude_error.rms},
          {"rms_joint_error_deg", m.joint_error.rms},
          {"tv_tau_per_s", m.tv_total_per_s},
          {"mean_square_input_N2", m.mean_square_input_N2}};
}

/// CPU time of the calling thread [s]: the trial runs on this thread, and other processes on a
/// loaded machine do not count in it (they still evict caches and share the core's frequency).
inline double ThreadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// The options both programs take: `--out FILE` (default `default_out`) and `--repeats N`
/// (N >= 1, default 3). The program takes its own options from `args` before ExpectNoneLeft.
struct CommonOptions {
  std::string out;
  int repeats = 3;
};
inline CommonOptions ParseCommonOptions(Arguments& args, const std::string& default_out) {
  CommonOptions options{.out = args.Option("--out").value_or(default_out)};
  options.repeats = static_cast<int>(args.Integer("--repeats", {.lower = 1}).value_or(3));
  return options;
}

/// Writes {"schema": "uvmsbench.work_precision/1", "cases", "provenance"} to `path`; the exit
/// code: 0, or 2 with "PROGRAM: cannot write PATH" on stderr.
inline int WriteTable(const std::string& path, const nlohmann::json& cases,
                      const nlohmann::json& provenance, const std::string& program) {
  const nlohmann::json document = {
      {"schema", "uvmsbench.work_precision/1"}, {"cases", cases}, {"provenance", provenance}};
  std::ofstream file(path);
  file << document.dump(2) << "\n";
  if (!file) {
    std::cerr << program << ": cannot write " << path << "\n";
    return 2;
  }
  return 0;
}

}  // namespace uvms::work_precision
