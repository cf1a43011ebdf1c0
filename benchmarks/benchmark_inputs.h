#pragma once
// The inputs that the dynamics benchmarks (dynamics_benchmark.cc) and the interleaved peer
// benchmarks (peer_benchmark.cc) share, so that ours and MuJoCo's run on the same states: the two
// models (the paper's 2-joint model and the 4-joint BlueROV2 + Reach Alpha 5) and a pool of seeded
// random working-range states, built before any timed loop and cycled through so that no call sees
// the same input twice in a row (Pinocchio benchmark/model-fixture.hpp).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "plant/model_parameters.h"
#include "plant/types.h"

#ifdef UVMS_WITH_MUJOCO
#include "benchmarks/mujoco_peer.h"
#endif

namespace uvms::bench {

inline constexpr int kPoolSize = 64;  // a power of two: the index wraps with a mask

/// One model the benchmarks run on, named by its file's stem.
struct BenchmarkModel {
  std::string name;
  ModelParameters parameters;
};

/// The paper's 2-joint model and the 4-joint one, each read once.
const std::vector<BenchmarkModel>& BenchmarkModels();

/// One input of the dynamics: a state, an acceleration, a generalised force and the current.
struct Sample {
  DofVector xi;        ///< [m, rad]
  DofVector zeta;      ///< [m/s, rad/s]
  DofVector zeta_dot;  ///< [m/s^2, rad/s^2]
  DofVector tau;       ///< [N, N m]
  CurrentSample current;
};

/// Working-range states: anywhere within 5 m, pitch within +-1.2 rad, velocities up to 1 m/s,
/// 1 rad/s (vehicle) and 2 rad/s (joints), a current up to 0.5 m/s. Entries are drawn in index
/// order, so the paper's 2-joint pool is the one the dynamics benchmarks always used.
std::array<Sample, kPoolSize> MakePool(std::uint64_t seed, int num_joints);

/// The rigid switch of the model: the tree MuJoCo sees.
ModelParameters RigidParameters(ModelParameters parameters);

#ifdef UVMS_WITH_MUJOCO
/// The pool in MuJoCo's coordinates, mapped by the peer before any timed loop (mujoco_peer.h), as
/// a MuJoCo user would hold it; fixed capacity (nq = 7 + n and nv = 6 + n for n <= kMaxJoints).
struct MujocoInputs {
  std::array<std::array<double, kMaxDof + 1>, kPoolSize> qpos, qvel, qacc, qfrc_applied;

  /// Copies sample i's qpos and qvel into d, and its qacc (for mj_inverse) or else its
  /// qfrc_applied (for mj_forward).
  void Load(int i, const mjModel& m, mjData* d, bool inverse) const;
};
MujocoInputs MapToMujoco(const std::array<Sample, kPoolSize>& pool, peer::MujocoPeer* peer);
#endif  // UVMS_WITH_MUJOCO

}  // namespace uvms::bench
