// Per-call cost of the plant's dynamics, beside MuJoCo's on the same rigid tree (loaded from our
// URDF export with a free joint on the vehicle), for two arms: the paper's 2-joint model and the
// 4-joint BlueROV2 + Reach Alpha 5. Each benchmark is named <group>/<call>/<model>, e.g.
// HydrodynamicPlant/ForwardDynamics/paper_uvms and MuJoCo/mj_forward/bluerov2_alpha5. Each one
// times its call alone, so its time depends on what ran before it (docs/performance.md): the
// ratios to MuJoCo are measured interleaved, in peer_benchmark.cc. Inputs: the shared pool of
// seeded random states (benchmark_inputs.h).

#include <benchmark/benchmark.h>

#include <array>
#include <string>

#include "benchmarks/benchmark_inputs.h"
#include "plant/uvms_model.h"

namespace uvms {
namespace {

using bench::BenchmarkModel;
using bench::BenchmarkModels;
using bench::kPoolSize;
using bench::MakePool;
using bench::RigidParameters;
using bench::Sample;

// Our plant: the model with hydrodynamics (added mass, Munk moment, drag, buoyancy, the current),
// or its rigid switch, which is the tree MuJoCo sees.
enum class Plant { kHydrodynamic, kRigid };
enum class Call { kMassMatrix, kInverseDynamics, kForwardDynamics, kBias };

template <Call call>
void TimePlant(benchmark::State& state, const BenchmarkModel* model, Plant plant) {
  // Set-up, untimed.
  const UvmsModel uvms(plant == Plant::kRigid ? RigidParameters(model->parameters)
                                              : model->parameters);
  const std::array<Sample, kPoolSize> pool = MakePool(2024, uvms.num_joints());
  int next = 0;
  for (auto _ : state) {
    next = (next + 1) & (kPoolSize - 1);
    const Sample& s = pool[next];
    if constexpr (call == Call::kMassMatrix) {
      benchmark::DoNotOptimize(uvms.MassMatrix(s.xi));
    } else if constexpr (call == Call::kInverseDynamics) {
      benchmark::DoNotOptimize(uvms.InverseDynamics(s.xi, s.zeta, s.zeta_dot, s.current));
    } else if constexpr (call == Call::kForwardDynamics) {
      benchmark::DoNotOptimize(uvms.ForwardDynamics(s.xi, s.zeta, s.tau, s.current));
    } else {
      benchmark::DoNotOptimize(uvms.Bias(s.xi, s.zeta, s.current));
    }
  }
  state.SetLabel(std::to_string(uvms.num_joints()) + " joints");
}

#ifdef UVMS_WITH_MUJOCO
// MuJoCo on the rigid tree. Its inputs (qpos, qvel, and qacc or qfrc_applied) are mapped from the
// same pool before the timed loop; the loop only copies them into mjData, as a MuJoCo user would
// hold them, and runs the call (mj_inverse or mj_forward).
void TimeMujoco(benchmark::State& state, const BenchmarkModel* model, bool inverse) {
  peer::MujocoPeer peer(RigidParameters(model->parameters));
  const mjModel& m = peer.model();
  mjData& d = peer.data();
  const bench::MujocoInputs inputs = bench::MapToMujoco(MakePool(2024, peer.num_joints()), &peer);
  void (*const call)(const mjModel*, mjData*) = inverse ? mj_inverse : mj_forward;
  const mjtNum* const output = inverse ? d.qfrc_inverse : d.qacc;
  int next = 0;
  for (auto _ : state) {
    next = (next + 1) & (kPoolSize - 1);
    inputs.Load(next, m, &d, inverse);
    call(&m, &d);
    benchmark::DoNotOptimize(output);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(peer.num_joints()) + " joints");
}
#endif  // UVMS_WITH_MUJOCO

// Registration is explicit and runs before benchmark_main's main(): every call on every model.
[[maybe_unused]] const bool kRegistered = [] {
  using Timer = void (*)(benchmark::State&, const BenchmarkModel*, Plant);
  struct Named {
    const char* name;
    Timer time;
  };
  const std::array<Named, 4> kCalls{{{"MassMatrix", TimePlant<Call::kMassMatrix>},
                                     {"InverseDynamics", TimePlant<Call::kInverseDynamics>},
                                     {"ForwardDynamics", TimePlant<Call::kForwardDynamics>},
                                     {"Bias", TimePlant<Call::kBias>}}};
  for (const BenchmarkModel& model : BenchmarkModels()) {
    for (const auto& [group, plant] : {std::pair{"HydrodynamicPlant", Plant::kHydrodynamic},
                                       std::pair{"RigidPlant", Plant::kRigid}}) {
      for (const Named& c : kCalls) {
        benchmark::RegisterBenchmark((std::string(group) + "/" + c.name + "/" + model.name).c_str(),
                                     c.time, &model, plant);
      }
    }
#ifdef UVMS_WITH_MUJOCO
    benchmark::RegisterBenchmark(("MuJoCo/mj_inverse/" + model.name).c_str(), TimeMujoco, &model,
                                 /*inverse=*/true);
    benchmark::RegisterBenchmark(("MuJoCo/mj_forward/" + model.name).c_str(), TimeMujoco, &model,
                                 /*inverse=*/false);
#endif
  }
  return true;
}();

}  // namespace
}  // namespace uvms
