// uvms_work_precision_rigid: the rigid case of the work-precision diagram (issue 14). The paper
// trial (studies/paper_helix.json, smc_eal, trial 0: 100 s at 100 Hz, no current, no noise) on
// the study's plant made rigid, the tree MuJoCo integrates, solved
//   - as the reference: by our RK4 at max_substep_s = 5e-5 s (200 substeps per 10 ms sample);
//   - by MuJoCo's RK4 (mjINT_RK4) at timesteps 10, 5, 2.5, 1.25, 0.625 and 0.3125 ms, and at
//     1 ms and 0.05 ms, the physics cross-check: provenance.cross_check compares each with our
//     RK4 at the same step (the reference itself at 0.05 ms);
//   - by MuJoCo's semi-implicit Euler (mjINT_EULER) from 10 ms down, halving, until its errors
//     are all below kEulerSmallRelativeError or a trial costs more than kEulerCostLimit times
//     MuJoCo's RK4 at the study's 2 substeps (5 ms);
//   - by our RK4 at 1, 2, 4 and 8 substeps per sample.
// MuJoCo's trials are peer::MujocoTrialRunner's (mujoco_trial.h: our controller at every sample
// from MuJoCo's state, tau held in the vehicle frame, or with --hold generalized as
// qfrc_applied); ours are TrialRunner::Run on the same rigid study. Each point records the median
// thread CPU time of a whole trial over --repeats runs (every repeat gives the same solution),
// the evaluations of the dynamics (ours: RHS; MuJoCo's: 4 per RK4 step, 1 per Euler step), the
// headline metrics and, for the tracking RMS, against the reference m_ref:
//   error            = |m - m_ref|,
//   relative_error   = |m - m_ref| / |m_ref|.
// The file has the shape of uvms_work_precision's results/work_precision.json (one case, plant
// "rigid"), so that one plotting script reads both.
//
//   uvms_work_precision_rigid [--out FILE] [--repeats N] [--hold body|generalized]
// Exit status: 0 on success, 2 on bad arguments or input.

#include <time.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/mujoco_trial.h"
#include "benchmarks/work_precision_table.h"
#include "common/input_error.h"
#include "studies/scaleout/arguments.h"
#include "studies/scaleout/provenance.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms {
namespace {

using work_precision::Headline;
using work_precision::kCompared;
using work_precision::Registry;
using work_precision::ThreadCpuSeconds;

constexpr char kStudyFile[] = "studies/paper_helix.json";
constexpr char kController[] = "smc_eal";
constexpr std::int64_t kTrial = 0;
constexpr double kReferenceStep_s = 5e-5;
constexpr int kReferenceSubsteps = 200;  // 5e-5 s in a 10 ms sample
// MuJoCo's RK4 at 1 ms and at the reference's 0.05 ms, against ours at the same steps.
constexpr std::array<int, 2> kCrossCheckSubsteps{10, kReferenceSubsteps};
constexpr int kMaxRk4Substeps = 32;  // MuJoCo's RK4 from 10 ms to 0.3125 ms
constexpr double kEulerSmallRelativeError = 1e-6;
constexpr double kEulerCostLimit = 20.0;
constexpr int kEulerMaxSubsteps = 4096;
// The shortest text that reads back as x: "0.01", "0.00125", "5e-05".
std::string Shortest(double x) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, x).ptr;
  return std::string(text, end);
}

struct Measured {
  TrialResult result;
  double wall_time_s = 0.0;  ///< median thread CPU time of a trial [s]
};

Measured Measure(int repeats, const std::function<TrialResult()>& run) {
  Measured m;
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const double start = ThreadCpuSeconds();
    m.result = run();
    times.push_back(ThreadCpuSeconds() - start);
  }
  std::sort(times.begin(), times.end());
  m.wall_time_s = times[times.size() / 2];
  return m;
}

// One point of the diagram; its largest relative error over kCompared in *worst (inf if failed).
nlohmann::json Point(const std::string& family, const std::string& setting, const Measured& m,
                     const nlohmann::json& reference, double* worst) {
  nlohmann::json point = {{"family", family},
                          {"setting", setting},
                          {"wall_time_s", m.wall_time_s},
                          {"rhs_evaluations", m.result.solver.rhs_evaluations},
                          {"status", m.result.ok ? "ok" : "failed"}};
  *worst = INFINITY;
  if (m.result.ok) {
    const nlohmann::json metrics = Headline(m.result.metrics);
    nlohmann::json error, relative;
    *worst = 0.0;
    for (const char* name : kCompared) {
      const double value = metrics[name], ref = reference[name];
      error[name] = std::abs(value - ref);
      relative[name] = std::abs(value - ref) / std::abs(ref);
      *worst = std::max(*worst, relative[name].get<double>());
    }
    point["metrics"] = metrics;
    point["error"] = error;
    point["relative_error"] = relative;
  } else {
    point["failure_reason"] = m.result.failure_reason;
  }
  std::cerr << "  " << family << " " << setting << ": " << m.wall_time_s << " s, "
            << m.result.solver.rhs_evaluations << " evaluations, relative error " << *worst << "\n";
  return point;
}

struct Options {
  work_precision::CommonOptions common;
  peer::MujocoForceHold hold = peer::MujocoForceHold::kBodyFrame;
};

Options ParseOptions(int argc, char** argv) {
  Arguments args(argc, argv);
  Options options{.common = work_precision::ParseCommonOptions(
                      args, "results/work_precision_rigid.json")};
  const std::string hold = args.Option("--hold").value_or("body");
  if (hold != "body" && hold != "generalized") {
    throw InputError(FormatInputError("command line", "--hold", hold, "body or generalized"));
  }
  options.hold = hold == "body" ? peer::MujocoForceHold::kBodyFrame
                                : peer::MujocoForceHold::kGeneralizedForce;
  args.ExpectNoneLeft("uvms_work_precision_rigid",
                      "uvms_work_precision_rigid [--out FILE] [--repeats N] "
                      "[--hold body|generalized]");
  return options;
}

// The trials of the diagram: ours on the rigid study under overrides, MuJoCo's at a step.
class Trials {
 public:
  explicit Trials(const Options& options)
      : options_(options),
        path_(std::string(UVMS_SOURCE_DIR) + "/" + kStudyFile),
        rigid_(peer::LoadPeerStudy(path_, {}, true, Registry())),
        sample_period_s_(peer::LoadPeerStudy(path_, {}, false, Registry()).sample_period_s()) {}

  double sample_period_s() const { return sample_period_s_; }
  std::string Timestep(int substeps) const {
    return "timestep_s=" + Shortest(sample_period_s_ / substeps);
  }
  // Our rigid trial under `overrides`, `n` times.
  Measured Ours(const std::vector<std::string>& overrides, int n) const {
    const Study study = peer::LoadPeerStudy(path_, overrides, true, Registry());
    const TrialRunner runner(study, Registry());
    const std::size_t controller = study.ControllerIndex(kController);
    return Measure(n, [&] { return runner.Run(controller, kTrial); });
  }
  Measured OurRk4(int substeps, int n) const {
    return Ours(peer::Rk4Overrides(sample_period_s_, substeps), n);
  }
  // MuJoCo's trial at `substeps` per sample.
  Measured Theirs(peer::MujocoIntegrator integrator, int substeps) const {
    peer::MujocoTrialRunner runner(rigid_, Registry(), {integrator, substeps, options_.hold});
    const std::size_t controller = rigid_.ControllerIndex(kController);
    return Measure(options_.common.repeats, [&] { return runner.Run(controller, kTrial); });
  }

 private:
  const Options& options_;
  std::string path_;
  Study rigid_;
  double sample_period_s_;
};

// The physics cross-check: MuJoCo's RK4 and ours at the same small steps, 1 ms and 0.05 ms;
// MuJoCo's points are added to `points`.
nlohmann::json CrossCheck(const Trials& trials, const Measured& reference,
                          const nlohmann::json& reference_metrics, nlohmann::json* points,
                          double* worst) {
  nlohmann::json cross_check = nlohmann::json::object();
  for (const int substeps : kCrossCheckSubsteps) {
    const Measured m = trials.Theirs(peer::MujocoIntegrator::kRk4, substeps);
    points->push_back(
        Point("mujoco_rk4", trials.Timestep(substeps), m, reference_metrics, worst));
    const Measured o = substeps == kReferenceSubsteps ? reference : trials.OurRk4(substeps, 1);
    nlohmann::json relative;
    for (const char* name : kCompared) {
      const double a = Headline(o.result.metrics)[name], b = Headline(m.result.metrics)[name];
      relative[name] = std::abs(b - a) / std::abs(a);
    }
    cross_check[trials.Timestep(substeps)] = {{"ours", Headline(o.result.metrics)},
                                              {"mujoco", Headline(m.result.metrics)},
                                              {"relative_difference", relative}};
  }
  return cross_check;
}

// Every point of the diagram, in the order of the file comment; the cross-check in *cross_check.
nlohmann::json Points(const Trials& trials, const Measured& reference, int repeats,
                      nlohmann::json* cross_check) {
  const nlohmann::json reference_metrics = Headline(reference.result.metrics);
  nlohmann::json points = nlohmann::json::array();
  double worst = 0.0;
  double rk4_cost_s = 0.0;  // MuJoCo's RK4 at the study's 2 substeps
  for (int substeps = 1; substeps <= kMaxRk4Substeps; substeps *= 2) {
    const Measured m = trials.Theirs(peer::MujocoIntegrator::kRk4, substeps);
    if (substeps == 2) rk4_cost_s = m.wall_time_s;
    points.push_back(Point("mujoco_rk4", trials.Timestep(substeps), m, reference_metrics, &worst));
  }
  *cross_check = CrossCheck(trials, reference, reference_metrics, &points, &worst);
  for (int substeps = 1; substeps <= kEulerMaxSubsteps; substeps *= 2) {
    const Measured m = trials.Theirs(peer::MujocoIntegrator::kEuler, substeps);
    points.push_back(
        Point("mujoco_euler", trials.Timestep(substeps), m, reference_metrics, &worst));
    if (worst < kEulerSmallRelativeError || m.wall_time_s > kEulerCostLimit * rk4_cost_s) break;
  }
  for (const int substeps : {1, 2, 4, 8}) {
    points.push_back(Point("rk4", "substeps=" + std::to_string(substeps),
                           trials.OurRk4(substeps, repeats), reference_metrics, &worst));
  }
  return points;
}

nlohmann::json RigidProvenance(const Options& options, const nlohmann::json& cross_check) {
  nlohmann::json provenance = BuildProvenance();
  provenance["repeats"] = options.common.repeats;
  provenance["timing"] =
      "median thread CPU time of a whole trial (TrialRunner::Run, "
      "peer::MujocoTrialRunner::Run) [s]";
  provenance["mujoco_version"] = mj_version();
  provenance["mujoco_force_hold"] =
      options.hold == peer::MujocoForceHold::kBodyFrame
          ? "body: tau held in the vehicle frame, written at every evaluation (mjcb_control)"
          : "generalized: qfrc_applied = T^-T tau held over the sample";
  provenance["cross_check"] = cross_check;
  provenance["mujoco_euler_stop"] = "halving from 10 ms until every relative error < " +
                                    Shortest(kEulerSmallRelativeError) + " or a trial costs > " +
                                    Shortest(kEulerCostLimit) + "x MuJoCo's RK4 at 5 ms";
  return provenance;
}

int Main(int argc, char** argv) {
  const Options options = ParseOptions(argc, argv);
  const Trials trials(options);
  std::cerr << "reference: our rigid RK4 at " << kReferenceStep_s << " s\n";
  const Measured reference = trials.Ours(
      {"integrator.kind=rk4", "integrator.rk4.max_substep_s=" + Shortest(kReferenceStep_s)}, 1);
  if (!reference.result.ok) {
    std::cerr << "uvms_work_precision_rigid: the reference failed: "
              << reference.result.failure_reason << "\n";
    return 2;
  }
  nlohmann::json cross_check;
  const nlohmann::json points = Points(trials, reference, options.common.repeats, &cross_check);
  const nlohmann::json the_case = {
      {"name", std::string("paper_helix_rigid/") + kController + "/trial" + std::to_string(kTrial)},
      {"study", kStudyFile},
      {"controller", kController},
      {"trial", kTrial},
      {"plant", "rigid"},
      {"reference",
       {{"family", "rk4"},
        {"setting", "max_substep_s=" + Shortest(kReferenceStep_s)},
        {"rhs_evaluations", reference.result.solver.rhs_evaluations},
        {"metrics", Headline(reference.result.metrics)}}},
      {"points", points}};
  return work_precision::WriteTable(options.common.out, nlohmann::json::array({the_case}),
                                    RigidProvenance(options, cross_check),
                                    "uvms_work_precision_rigid");
}

}  // namespace
}  // namespace uvms

int main(int argc, char** argv) {
  try {
    return uvms::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "uvms_work_precision_rigid: " << e.what() << "\n";
    return 2;
  }
}
