// Interleaved peer benchmarks: our call and MuJoCo's on the same inputs, alternating in one
// process, so that their ratio does not depend on where in the suite it runs. Timed alone, each
// call's time moves with what ran before it (issue 14; docs/performance.md), so a ratio of two
// separately timed benchmarks moves too.
//
// One benchmark per pair and model, "Interleaved/<ours>-vs-<theirs>/<model>", e.g.
// Interleaved/HydrodynamicPlant.ForwardDynamics-vs-mj_forward/paper_uvms. It runs one untimed
// warm-up round, then kRounds rounds; a round times one block of kCallsPerBlock calls of ours and
// one of MuJoCo's, ours first on even rounds and MuJoCo's first on odd ones, on the thread's CPU
// clock (as the other benchmarks' cpu_time: time the thread spends preempted on a shared machine
// is not counted). Each block walks the shared pool of seeded random states (benchmark_inputs.h)
// from its first entry, kCallsPerBlock / kPoolSize times, so both sides see the same inputs in
// the same order: ours in our coordinates, MuJoCo's mapped by the peer (mujoco_peer.h) beforehand
// and copied into mjData per call. MuJoCo runs on the rigid tree (URDF export, free joint);
// ours is the hydrodynamic plant or its rigid switch; a controller's step uses the hydrodynamic
// model as its nominal one, with a reference near the state.
//
// Counters (Google Benchmark's JSON): ratio, the median over the rounds of ours / MuJoCo's block
// time; ratio_q1 and ratio_q3, its quartiles; ratio_min and ratio_max; ours_ns and theirs_ns, the
// median time per call [ns]; ours_min_ns and theirs_min_ns, the fastest block's time per call
// (the least disturbed by other load); rounds and calls_per_block; target, the ratio the issues
// ask for, where they set one (ours / MuJoCo's <= target). The benchmark's own time is the whole
// measurement, not a call. scripts/benchmark_ratios.py reads these counters.

#include <benchmark/benchmark.h>

#ifdef UVMS_WITH_MUJOCO

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "benchmarks/benchmark_inputs.h"
#include "benchmarks/interleaved_timing.h"
#include "benchmarks/mujoco_peer.h"
#include "controllers/registry.h"
#include "plant/uvms_model.h"

namespace uvms {
namespace {

using bench::BenchmarkModel;
using bench::kPoolSize;
using bench::Sample;

constexpr int kRounds = 31;  // odd: the median is one round's ratio
constexpr int kCallsPerBlock = 8 * kPoolSize;
static_assert(kCallsPerBlock % kPoolSize == 0, "a block walks the whole pool");
constexpr std::uint64_t kPoolSeed = 2024;  // the seed of the dynamics benchmarks' pool
constexpr std::uint64_t kReferenceSeed = 2025;

// Targets: issue 2 asks ID <= 1/4 of mj_inverse and FD below 1/2 of mj_forward (kept for the rigid
// FD, checked as <=); issue 14 asks the hydrodynamic FD <= 0.35 of mj_forward and every
// sliding-mode step <= 0.25 of mj_inverse. ctc and pid have none: they are timed for comparison.
constexpr double kForwardDynamicsTarget = 0.35;
constexpr double kRigidForwardDynamicsTarget = 0.5;
constexpr double kInverseDynamicsTarget = 0.25;
constexpr double kSlidingModeStepTarget = 0.25;

// Runs the rounds (benchmarks/interleaved_timing.h) and writes the counters. Each block runs
// kCallsPerBlock calls.
template <typename OursBlock, typename TheirsBlock>
void Interleave(benchmark::State& state, OursBlock ours, TheirsBlock theirs,
                std::optional<double> target) {
  for (auto _ : state) {
    bench::WriteInterleavedCounters(state, bench::Interleave(kRounds, ours, theirs), kCallsPerBlock,
                                    target);
  }
}

// MuJoCo's block: mj_inverse (inverse) or mj_forward over the pool, on the rigid tree.
class MujocoBlock {
 public:
  MujocoBlock(const BenchmarkModel& model, const std::array<Sample, kPoolSize>& pool, bool inverse)
      : peer_(std::make_unique<peer::MujocoPeer>(bench::RigidParameters(model.parameters))),
        inputs_(bench::MapToMujoco(pool, peer_.get())),
        inverse_(inverse) {}

  void operator()() {
    const mjModel& m = peer_->model();
    mjData& d = peer_->data();
    void (*const call)(const mjModel*, mjData*) = inverse_ ? mj_inverse : mj_forward;
    const mjtNum* const output = inverse_ ? d.qfrc_inverse : d.qacc;
    for (int c = 0; c < kCallsPerBlock; ++c) {
      inputs_.Load(c & (kPoolSize - 1), m, &d, inverse_);
      call(&m, &d);
      benchmark::DoNotOptimize(output);
      benchmark::ClobberMemory();
    }
  }

 private:
  std::unique_ptr<peer::MujocoPeer> peer_;
  bench::MujocoInputs inputs_;
  bool inverse_;
};

enum class Plant { kHydrodynamic, kRigid };

void TimeDynamics(benchmark::State& state, const BenchmarkModel* model, Plant plant, bool inverse,
                  double target) {
  const UvmsModel uvms(plant == Plant::kRigid ? bench::RigidParameters(model->parameters)
                                              : model->parameters);
  const std::array<Sample, kPoolSize> pool = bench::MakePool(kPoolSeed, uvms.num_joints());
  const auto ours = [&] {
    for (int c = 0; c < kCallsPerBlock; ++c) {
      const Sample& s = pool[c & (kPoolSize - 1)];
      if (inverse) {
        benchmark::DoNotOptimize(uvms.InverseDynamics(s.xi, s.zeta, s.zeta_dot, s.current));
      } else {
        benchmark::DoNotOptimize(uvms.ForwardDynamics(s.xi, s.zeta, s.tau, s.current));
      }
    }
  };
  Interleave(state, ours, MujocoBlock(*model, pool, inverse), target);
  state.SetLabel(std::to_string(uvms.num_joints()) + " joints");
}

// A reference near each sample's state: within 0.5 m and 0.2 rad of it, rates and accelerations
// up to 1 (as controller_benchmark.cc's), drawn from its own seed so the pool stays the dynamics'.
std::array<Reference, kPoolSize> MakeReferences(const std::array<Sample, kPoolSize>& pool) {
  const int num_dof = static_cast<int>(pool[0].xi.size());
  DofVector error_range(num_dof);
  error_range << 0.5, 0.5, 0.5, 0.2, 0.2, 0.2, DofVector::Constant(num_dof - kVehicleDof, 0.2);
  std::mt19937_64 rng(kReferenceSeed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto draw = [&] {
    DofVector u(num_dof);
    for (double& x : u) x = unit(rng);
    return u;
  };
  std::array<Reference, kPoolSize> references;
  for (int i = 0; i < kPoolSize; ++i) {
    references[i].xi_d = pool[i].xi + error_range.cwiseProduct(draw());
    references[i].xi_d_dot = draw();
    references[i].xi_d_ddot = draw();
  }
  return references;
}

void TimeControllerStep(benchmark::State& state, const BenchmarkModel* model,
                        const std::string& name, std::optional<double> target) {
  const auto nominal = std::make_shared<const UvmsModel>(model->parameters);
  const std::unique_ptr<Controller> controller =
      ControllerRegistry::BuiltIn().Create(name, nullptr, nominal);
  const std::array<Sample, kPoolSize> pool = bench::MakePool(kPoolSeed, nominal->num_joints());
  const std::array<Reference, kPoolSize> references = MakeReferences(pool);
  std::array<PlantState, kPoolSize> measured;
  for (int i = 0; i < kPoolSize; ++i) measured[i] = {pool[i].xi, pool[i].zeta};
  double t = 0.0;  // 10 ms per step, as at 100 Hz
  const auto ours = [&] {
    for (int c = 0; c < kCallsPerBlock; ++c) {
      const int i = c & (kPoolSize - 1);
      benchmark::DoNotOptimize(controller->Step(t, measured[i], references[i]));
      t += 0.01;
    }
  };
  Interleave(state, ours, MujocoBlock(*model, pool, /*inverse=*/true), target);
  state.SetLabel(std::to_string(nominal->num_joints()) + " joints");
}

// Registration is explicit and runs before benchmark_main's main().
[[maybe_unused]] const bool kRegistered = [] {
  const auto configure = [](benchmark::internal::Benchmark* b) {
    b->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);
  };
  for (const BenchmarkModel& model : bench::BenchmarkModels()) {
    const auto name = [&](const std::string& ours, const std::string& theirs) {
      return "Interleaved/" + ours + "-vs-" + theirs + "/" + model.name;
    };
    struct Dynamics {
      const char* ours;
      Plant plant;
      bool inverse;
      double target;
    };
    for (const Dynamics& d : {
             Dynamics{"HydrodynamicPlant.ForwardDynamics", Plant::kHydrodynamic, false,
                      kForwardDynamicsTarget},
             Dynamics{"RigidPlant.ForwardDynamics", Plant::kRigid, false,
                      kRigidForwardDynamicsTarget},
             Dynamics{"HydrodynamicPlant.InverseDynamics", Plant::kHydrodynamic, true,
                      kInverseDynamicsTarget},
             Dynamics{"RigidPlant.InverseDynamics", Plant::kRigid, true, kInverseDynamicsTarget},
         }) {
      configure(benchmark::RegisterBenchmark(
          name(d.ours, d.inverse ? "mj_inverse" : "mj_forward").c_str(), TimeDynamics, &model,
          d.plant, d.inverse, d.target));
    }
    for (const std::string& controller : ControllerRegistry::BuiltIn().Names()) {
      const std::optional<double> target =
          controller.starts_with("smc_") ? std::optional(kSlidingModeStepTarget) : std::nullopt;
      configure(
          benchmark::RegisterBenchmark(name("ControllerStep." + controller, "mj_inverse").c_str(),
                                       TimeControllerStep, &model, controller, target));
    }
  }
  return true;
}();

}  // namespace
}  // namespace uvms

#endif  // UVMS_WITH_MUJOCO
