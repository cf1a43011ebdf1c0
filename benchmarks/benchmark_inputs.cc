// The benchmarks' shared models and input pool (benchmark_inputs.h).
#include "benchmarks/benchmark_inputs.h"

#include <cstring>
#include <filesystem>
#include <random>

namespace uvms::bench {
namespace {

// The vehicle's six bounds, then `joint` for every one of n joints.
DofVector Bounds(const Vector6& vehicle, double joint, int num_joints) {
  DofVector out(kVehicleDof + num_joints);
  out << vehicle, DofVector::Constant(num_joints, joint);
  return out;
}

}  // namespace

const std::vector<BenchmarkModel>& BenchmarkModels() {
  static const std::vector<BenchmarkModel> models = [] {
    std::vector<BenchmarkModel> out;
    for (const std::string& path : {DefaultModelPath(), std::string(UVMS_SOURCE_DIR) +
                                                            "/plant/models/bluerov2_alpha5.json"}) {
      out.push_back({std::filesystem::path(path).stem().string(), LoadModelParameters(path)});
    }
    return out;
  }();
  return models;
}

std::array<Sample, kPoolSize> MakePool(std::uint64_t seed, int num_joints) {
  const int num_dof = kVehicleDof + num_joints;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random = [&](const DofVector& bound) {
    DofVector x(bound.size());
    for (int i = 0; i < bound.size(); ++i) x(i) = bound(i) * unit(rng);
    return x;
  };
  std::array<Sample, kPoolSize> pool;
  for (Sample& s : pool) {
    s.xi = random(Bounds((Vector6() << 5, 5, 5, 3.14, 1.2, 3.14).finished(), 3.14, num_joints));
    s.zeta = random(Bounds(Vector6::Ones(), 2, num_joints));
    s.zeta_dot = random(Bounds((Vector6() << 1, 1, 1, 2, 2, 2).finished(), 5, num_joints));
    s.tau = random(DofVector::Constant(num_dof, 50.0));
    s.current.velocity_E = random(DofVector::Constant(num_dof, 0.5)).head<3>();
    s.current.acceleration_E = random(DofVector::Constant(num_dof, 0.2)).head<3>();
  }
  return pool;
}

ModelParameters RigidParameters(ModelParameters parameters) {
  parameters.rigid = true;
  return ApplyRigidSwitch(parameters);
}

#ifdef UVMS_WITH_MUJOCO
void MujocoInputs::Load(int i, const mjModel& m, mjData* d, bool inverse) const {
  std::memcpy(d->qpos, qpos[i].data(), sizeof(double) * m.nq);
  std::memcpy(d->qvel, qvel[i].data(), sizeof(double) * m.nv);
  if (inverse) {
    std::memcpy(d->qacc, qacc[i].data(), sizeof(double) * m.nv);
  } else {
    std::memcpy(d->qfrc_applied, qfrc_applied[i].data(), sizeof(double) * m.nv);
  }
}

MujocoInputs MapToMujoco(const std::array<Sample, kPoolSize>& pool, peer::MujocoPeer* peer) {
  const mjModel& m = peer->model();
  const mjData& d = peer->data();
  MujocoInputs inputs;
  for (int i = 0; i < kPoolSize; ++i) {
    const Sample& s = pool[i];
    peer->SetState(s.xi, s.zeta);
    peer->SetAcceleration(s.xi, s.zeta, s.zeta_dot);
    peer->SetAppliedForce(s.xi, s.tau);
    std::memcpy(inputs.qpos[i].data(), d.qpos, sizeof(double) * m.nq);
    std::memcpy(inputs.qvel[i].data(), d.qvel, sizeof(double) * m.nv);
    std::memcpy(inputs.qacc[i].data(), d.qacc, sizeof(double) * m.nv);
    std::memcpy(inputs.qfrc_applied[i].data(), d.qfrc_applied, sizeof(double) * m.nv);
  }
  return inputs;
}
#endif  // UVMS_WITH_MUJOCO

}  // namespace uvms::bench
