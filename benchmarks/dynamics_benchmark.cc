// Per-call cost of the plant's dynamics, beside MuJoCo's on the same rigid tree (loaded from our
// URDF export with a free joint on the vehicle). Inputs are a pool of seeded random states built
// in SetUp and cycled through, so that no call sees the same input twice in a row (Pinocchio
// benchmark/model-fixture.hpp). scripts/benchmark_ratios.py turns the JSON output into the
// ratios ours / MuJoCo.

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>

#include "plant/model_parameters.h"
#include "plant/uvms_model.h"

#ifdef UVMS_WITH_MUJOCO
#include "benchmarks/mujoco_peer.h"
#endif

namespace uvms {
namespace {

constexpr int kPoolSize = 64;  // a power of two: the index wraps with a mask

struct Sample {
  Vector8 xi;
  Vector8 zeta;
  Vector8 zeta_dot;
  Vector8 tau;
  CurrentSample current;
};

// Working-range states: anywhere within 5 m, pitch within +-1.2 rad, velocities up to 1 m/s,
// 1 rad/s (vehicle) and 2 rad/s (joints), a current up to 0.5 m/s.
std::array<Sample, kPoolSize> MakePool(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random = [&](const Vector8& bound) {
    Vector8 x;
    for (int i = 0; i < kNumDof; ++i) x(i) = bound(i) * unit(rng);
    return x;
  };
  std::array<Sample, kPoolSize> pool;
  for (Sample& s : pool) {
    s.xi = random((Vector8() << 5, 5, 5, 3.14, 1.2, 3.14, 3.14, 3.14).finished());
    s.zeta = random((Vector8() << 1, 1, 1, 1, 1, 1, 2, 2).finished());
    s.zeta_dot = random((Vector8() << 1, 1, 1, 2, 2, 2, 5, 5).finished());
    s.tau = random(Vector8::Constant(50.0));
    s.current.velocity_E = random(Vector8::Constant(0.5)).head<3>();
    s.current.acceleration_E = random(Vector8::Constant(0.2)).head<3>();
  }
  return pool;
}

ModelParameters RigidParameters() {
  ModelParameters p = LoadModelParameters(DefaultModelPath());
  p.rigid = true;
  return ApplyRigidSwitch(p);
}

// Our plant: the paper's model with hydrodynamics (added mass, Munk moment, drag, buoyancy, the
// current), or its rigid switch, which is the tree MuJoCo sees.
class PlantFixture : public benchmark::Fixture {
 public:
  explicit PlantFixture(bool rigid) : rigid_(rigid) {}
  void SetUp(const benchmark::State&) override {
    model_ = std::make_unique<UvmsModel>(rigid_ ? RigidParameters()
                                                : LoadModelParameters(DefaultModelPath()));
    pool_ = MakePool(2024);
  }
  void TearDown(const benchmark::State&) override { model_.reset(); }

 protected:
  void TimeMassMatrix(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(model_->MassMatrix(Next().xi));
  }
  void TimeInverseDynamics(benchmark::State& state) {
    for (auto _ : state) {
      const Sample& s = Next();
      benchmark::DoNotOptimize(model_->InverseDynamics(s.xi, s.zeta, s.zeta_dot, s.current));
    }
  }
  void TimeForwardDynamics(benchmark::State& state) {
    for (auto _ : state) {
      const Sample& s = Next();
      benchmark::DoNotOptimize(model_->ForwardDynamics(s.xi, s.zeta, s.tau, s.current));
    }
  }

 private:
  const Sample& Next() {
    next_ = (next_ + 1) & (kPoolSize - 1);
    return pool_[next_];
  }
  std::unique_ptr<UvmsModel> model_;
  bool rigid_;
  std::array<Sample, kPoolSize> pool_;
  int next_ = 0;
};

class HydrodynamicPlant : public PlantFixture {
 public:
  HydrodynamicPlant() : PlantFixture(false) {}
};
class RigidPlant : public PlantFixture {
 public:
  RigidPlant() : PlantFixture(true) {}
};

BENCHMARK_F(HydrodynamicPlant, MassMatrix)(benchmark::State& state) { TimeMassMatrix(state); }
BENCHMARK_F(HydrodynamicPlant, InverseDynamics)(benchmark::State& state) {
  TimeInverseDynamics(state);
}
BENCHMARK_F(HydrodynamicPlant, ForwardDynamics)(benchmark::State& state) {
  TimeForwardDynamics(state);
}
BENCHMARK_F(RigidPlant, MassMatrix)(benchmark::State& state) { TimeMassMatrix(state); }
BENCHMARK_F(RigidPlant, InverseDynamics)(benchmark::State& state) { TimeInverseDynamics(state); }
BENCHMARK_F(RigidPlant, ForwardDynamics)(benchmark::State& state) { TimeForwardDynamics(state); }

#ifdef UVMS_WITH_MUJOCO
// MuJoCo on the rigid tree. Its inputs (qpos, qvel, qacc or qfrc_applied) are mapped from the
// same pool in SetUp; the timed loop only copies them into mjData, as a MuJoCo user would hold
// them, and runs the call.
class MuJoCo : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State&) override {
    peer_ = std::make_unique<peer::MujocoPeer>(RigidParameters());
    const mjModel& m = peer_->model();
    mjData& d = peer_->data();
    const std::array<Sample, kPoolSize> pool = MakePool(2024);
    for (int i = 0; i < kPoolSize; ++i) {
      const Sample& s = pool[i];
      peer_->SetState(s.xi, s.zeta);
      peer_->SetAcceleration(s.xi, s.zeta, s.zeta_dot);
      std::memcpy(qpos_[i].data(), d.qpos, sizeof(double) * m.nq);
      std::memcpy(qvel_[i].data(), d.qvel, sizeof(double) * m.nv);
      std::memcpy(qacc_[i].data(), d.qacc, sizeof(double) * m.nv);
    }
  }
  void TearDown(const benchmark::State&) override { peer_.reset(); }

 protected:
  // Loads the next sample's position and velocity (and acceleration) into mjData.
  void Load(bool with_acceleration) {
    next_ = (next_ + 1) & (kPoolSize - 1);
    mjData& d = peer_->data();
    std::memcpy(d.qpos, qpos_[next_].data(), sizeof(double) * (kNumDof + 1));
    std::memcpy(d.qvel, qvel_[next_].data(), sizeof(double) * kNumDof);
    if (with_acceleration) std::memcpy(d.qacc, qacc_[next_].data(), sizeof(double) * kNumDof);
  }
  // Times `call` (mj_inverse or mj_forward) on the pool; `output` is what it writes.
  void Time(benchmark::State& state, bool inverse, void (*call)(const mjModel*, mjData*),
            const mjtNum* output) {
    const mjModel& m = peer_->model();
    mjData& d = peer_->data();
    for (auto _ : state) {
      Load(inverse);
      call(&m, &d);
      benchmark::DoNotOptimize(output);
      benchmark::ClobberMemory();
    }
  }
  std::unique_ptr<peer::MujocoPeer> peer_;

 private:
  std::array<std::array<double, kNumDof + 1>, kPoolSize> qpos_;
  std::array<std::array<double, kNumDof>, kPoolSize> qvel_;
  std::array<std::array<double, kNumDof>, kPoolSize> qacc_;
  int next_ = 0;
};

BENCHMARK_F(MuJoCo, mj_inverse)(benchmark::State& state) {
  Time(state, /*inverse=*/true, mj_inverse, peer_->data().qfrc_inverse);
}
BENCHMARK_F(MuJoCo, mj_forward)(benchmark::State& state) {
  Time(state, /*inverse=*/false, mj_forward, peer_->data().qacc);
}
#endif  // UVMS_WITH_MUJOCO

}  // namespace
}  // namespace uvms
