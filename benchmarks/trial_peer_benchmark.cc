// A whole trial of ours against the same trial on MuJoCo's rigid tree (issue 14, "A whole trial
// against MuJoCo's"): the paper's 100 s case (studies/paper_helix.json, smc_eal, trial 0) at
// 100 Hz, our controller computing tau at every sample from the engine's state, RK4 with S
// substeps per sample on both sides, no current, no noise. MuJoCo's side is
// peer::MujocoTrialRunner (mujoco_trial.h: mj_step with mjINT_RK4 at h / S, tau held in the
// vehicle frame as our plant holds it); ours is TrialRunner::Run on
//  - RigidPlant: the study's plant made rigid, the tree MuJoCo integrates, or
//  - HydrodynamicPlant: the study's plant as published (added mass, drag, buoyancy).
// Each side's time is the whole of Run(): the controller's construction, S steps of the engine
// per sample, the trace and the metrics, as `uvmsbench run` spends it.
//
// Interleaved as peer_benchmark.cc's per-call pairs (interleaved_timing.h): one untimed trial of
// each, then kRounds rounds of one trial each, alternating which goes first, on the thread's CPU
// clock. Named "Interleaved/Trial.<ours>.RK4x<S>-vs-Trial.MuJoCo.RK4x<S>/paper_helix" with the
// counters of interleaved_timing.h (ours_ns and theirs_ns per trial), so that
// scripts/benchmark_ratios.py lists them beside the per-call ratios; target 0.5 (ours <= 0.5x
// MuJoCo's, hydrodynamics included). Also: ours_rhs_evaluations and theirs_rhs_evaluations, the
// evaluations of the dynamics per trial (MuJoCo's: 4 per RK4 step).

#include <benchmark/benchmark.h>

#ifdef UVMS_WITH_MUJOCO

#include <string>
#include <vector>

#include "benchmarks/interleaved_timing.h"
#include "benchmarks/mujoco_trial.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms {
namespace {

constexpr int kRounds = 11;           // odd: the median is one round's ratio
constexpr double kTrialTarget = 0.5;  // issue 14: ours <= 0.5x MuJoCo's
constexpr char kController[] = "smc_eal";

const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

std::string StudyPath() { return std::string(UVMS_SOURCE_DIR) + "/studies/paper_helix.json"; }

enum class Plant { kRigid, kHydrodynamic };

void TimeTrial(benchmark::State& state, Plant plant, int substeps) {
  const double sample_period_s =
      peer::LoadPeerStudy(StudyPath(), {}, false, Registry()).sample_period_s();
  const std::vector<std::string> rk4 = peer::Rk4Overrides(sample_period_s, substeps);
  const Study ours_study =
      peer::LoadPeerStudy(StudyPath(), rk4, plant == Plant::kRigid, Registry());
  const Study mujoco_study = peer::LoadPeerStudy(StudyPath(), rk4, true, Registry());
  const TrialRunner ours(ours_study, Registry());
  peer::MujocoTrialRunner theirs(
      mujoco_study, Registry(),
      {peer::MujocoIntegrator::kRk4, substeps, peer::MujocoForceHold::kBodyFrame});
  const std::size_t controller = ours_study.ControllerIndex(kController);

  TrialResult ours_result, theirs_result;
  bench::InterleavedTimes times;
  for (auto _ : state) {
    times = bench::Interleave(
        kRounds, [&] { ours_result = ours.Run(controller, 0); },
        [&] { theirs_result = theirs.Run(controller, 0); });
  }
  if (!ours_result.ok || !theirs_result.ok) {
    state.SkipWithError((ours_result.ok ? theirs_result : ours_result).failure_reason.c_str());
    return;
  }
  bench::WriteInterleavedCounters(state, times, 1, kTrialTarget);
  state.counters["ours_rhs_evaluations"] = static_cast<double>(ours_result.solver.rhs_evaluations);
  state.counters["theirs_rhs_evaluations"] =
      static_cast<double>(theirs_result.solver.rhs_evaluations);
  state.SetLabel(std::string(kController) + ", 100 s at 100 Hz, " + std::to_string(substeps) +
                 " RK4 substeps per sample");
}

[[maybe_unused]] const bool kRegistered = [] {
  for (const int substeps : {2, 1}) {
    for (const auto& [plant, name] : {std::pair{Plant::kRigid, "RigidPlant"},
                                      std::pair{Plant::kHydrodynamic, "HydrodynamicPlant"}}) {
      const std::string rk4 = ".RK4x" + std::to_string(substeps);
      benchmark::RegisterBenchmark(("Interleaved/Trial." + std::string(name) + rk4 +
                                    "-vs-Trial.MuJoCo" + rk4 + "/paper_helix")
                                       .c_str(),
                                   TimeTrial, plant, substeps)
          ->Iterations(1)
          ->Repetitions(1)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
}  // namespace uvms

#endif  // UVMS_WITH_MUJOCO
