// The MuJoCo trial runner (benchmarks/mujoco_trial.h): its state map inverts MujocoPeer::SetState,
// its body-frame hold writes the generalised force MujocoPeer::SetAppliedForce does, and a short
// paper trial on MuJoCo's rigid tree agrees with ours on the rigid plant at a small step, sample by
// sample and in the tracking RMS.

#include "benchmarks/mujoco_trial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms::peer {
namespace mujoco_trial_test {
namespace {

constexpr double kPi = std::numbers::pi;

const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

std::string PaperStudy() { return std::string(UVMS_SOURCE_DIR) + "/studies/paper_helix.json"; }

ModelParameters RigidPaperModel() {
  ModelParameters p = LoadModelParameters(DefaultModelPath());
  p.rigid = true;
  return ApplyRigidSwitch(p);
}

// Seeded states anywhere within 5 m, |phi|, |psi| < pi, |theta| < 1.5 rad, joints within 3 rad,
// velocities up to 1 m/s, 1 rad/s and 2 rad/s.
std::vector<PlantState> RandomStates(int count, int num_dof) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<PlantState> states;
  for (int i = 0; i < count; ++i) {
    PlantState s = PlantState::Zero(num_dof);
    for (int j = 0; j < 3; ++j) s.xi(j) = 5.0 * unit(rng);
    s.xi(3) = 0.999 * kPi * unit(rng);
    s.xi(4) = 1.5 * unit(rng);
    s.xi(5) = 0.999 * kPi * unit(rng);
    for (int j = kVehicleDof; j < num_dof; ++j) s.xi(j) = 3.0 * unit(rng);
    for (int j = 0; j < num_dof; ++j) s.zeta(j) = (j < kVehicleDof ? 1.0 : 2.0) * unit(rng);
    states.push_back(s);
  }
  return states;
}

// Round-off of a map through a quaternion and a rotation: a few eps of the magnitudes (5 m, pi).
constexpr double kRoundTrip = 1e-13;

TEST(MujocoStateMap, InvertsSetState) {
  MujocoPeer peer(RigidPaperModel());
  const MujocoStateMap map(peer);
  for (const PlantState& s : RandomStates(200, peer.num_dof())) {
    peer.SetState(s.xi, s.zeta);
    const PlantState back = map.Read(peer.data());
    EXPECT_LT((back.xi - s.xi).cwiseAbs().maxCoeff(), kRoundTrip) << s.xi.transpose();
    EXPECT_LT((back.zeta - s.zeta).cwiseAbs().maxCoeff(), kRoundTrip) << s.zeta.transpose();
  }
}

TEST(MujocoStateMap, KeepsRollAndYawOnTheBranchOfThePreviousSample) {
  MujocoPeer peer(RigidPaperModel());
  const MujocoStateMap map(peer);
  for (const PlantState& s : RandomStates(50, peer.num_dof())) {
    peer.SetState(s.xi, s.zeta);
    // The previous sample one turn up in roll and one down in yaw, a little off.
    DofVector near = s.xi;
    near(3) += 2.0 * kPi + 0.3;
    near(5) -= 2.0 * kPi + 0.3;
    const PlantState back = map.Read(peer.data(), &near);
    EXPECT_NEAR(back.xi(3), s.xi(3) + 2.0 * kPi, kRoundTrip);
    EXPECT_NEAR(back.xi(5), s.xi(5) - 2.0 * kPi, kRoundTrip);
    EXPECT_NEAR(back.xi(4), s.xi(4), kRoundTrip);
  }
}

TEST(MujocoStateMap, BodyFrameForceIsTheAppliedForceOfThePeer) {
  MujocoPeer peer(RigidPaperModel());
  const MujocoStateMap map(peer);
  const int nv = peer.num_dof();
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> unit(-50.0, 50.0);
  for (const PlantState& s : RandomStates(50, nv)) {
    DofVector tau(nv);
    for (double& x : tau) x = unit(rng);
    peer.SetState(s.xi, s.zeta);
    mj_kinematics(&peer.model(), &peer.data());  // d.xmat at this state
    peer.SetAppliedForce(s.xi, tau);
    const std::vector<double> expected(peer.data().qfrc_applied, peer.data().qfrc_applied + nv);
    mju_zero(peer.data().qfrc_applied, nv);
    map.ApplyBodyFrameForce(tau, &peer.data());
    for (int i = 0; i < nv; ++i) {
      EXPECT_NEAR(peer.data().qfrc_applied[i], expected[i], 1e-12 * 50.0) << "dof " << i;
    }
  }
}

TEST(MujocoTrialRunner, RefusesWhatTheRigidTreeHasNot) {
  const Study hydrodynamic = LoadPeerStudy(PaperStudy(), {}, /*rigid=*/false, Registry());
  EXPECT_THROW(MujocoTrialRunner(hydrodynamic, Registry(), {}), std::invalid_argument);
  const Study rigid = LoadPeerStudy(PaperStudy(), {}, /*rigid=*/true, Registry());
  EXPECT_THROW(MujocoTrialRunner(rigid, Registry(), {MujocoIntegrator::kRk4, 0}),
               std::invalid_argument);
  const Study current =
      LoadPeerStudy(PaperStudy(), {"current.enabled=true"}, /*rigid=*/true, Registry());
  EXPECT_THROW(MujocoTrialRunner(current, Registry(), {}), std::invalid_argument);
}

// The paper's trial for 4 s (the offset start and its first second of tracking), on the rigid
// plant, at 0.1 ms (100 RK4 substeps per 10 ms sample) on both sides.
class RigidTrialAgreement : public ::testing::Test {
 protected:
  static constexpr int kSubsteps = 100;
  RigidTrialAgreement()
      : study_(LoadPeerStudy(PaperStudy(), Overrides(), /*rigid=*/true, Registry())) {}

  static std::vector<std::string> Overrides() {
    std::vector<std::string> o = Rk4Overrides(0.01, kSubsteps);
    for (const char* s : {"duration_s=4", "metrics.transient_s=1", "metrics.tracking_duration_s=0",
                          "metrics.robustness_shift_s=0"}) {
      o.push_back(s);
    }
    return o;
  }

  Study study_;
};

// Runs the trial of `controller` on both sides with MuJoCo's force held as `hold`.
struct BothTrials {
  TrialResult ours, theirs;
  double max_xi_error = 0.0;    ///< over the trace [m, rad]
  double max_zeta_error = 0.0;  ///< [m/s, rad/s]
  /// |m_MuJoCo - m_ours| / |m_ours| of the tracking RMS, the largest of position, attitude and
  /// joints [-].
  double rms_relative_error = 0.0;
};
std::string Scientific(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", x);
  return text;
}

BothTrials RunBoth(const Study& study, const std::string& controller, MujocoForceHold hold,
                   int substeps) {
  const std::size_t index = study.ControllerIndex(controller);
  TrialRecording ours_recording, theirs_recording;
  BothTrials both;
  both.ours = TrialRunner(study, Registry()).Run(index, 0, &ours_recording);
  MujocoTrialRunner runner(study, Registry(), {MujocoIntegrator::kRk4, substeps, hold});
  both.theirs = runner.Run(index, 0, &theirs_recording);
  const Trace& a = ours_recording.trace;
  const Trace& b = theirs_recording.trace;
  if (a.size() != b.size()) throw std::logic_error("traces of different lengths");
  for (std::size_t k = 0; k < a.size(); ++k) {
    both.max_xi_error = std::max(both.max_xi_error, (a.xi[k] - b.xi[k]).cwiseAbs().maxCoeff());
    both.max_zeta_error =
        std::max(both.max_zeta_error, (a.zeta[k] - b.zeta[k]).cwiseAbs().maxCoeff());
  }
  const TrialMetrics& m = both.ours.metrics;
  const TrialMetrics& n = both.theirs.metrics;
  for (const auto& [x, reference] : {std::pair{n.position_error.rms, m.position_error.rms},
                                     std::pair{n.attitude_error.rms, m.attitude_error.rms},
                                     std::pair{n.joint_error.rms, m.joint_error.rms}}) {
    both.rms_relative_error =
        std::max(both.rms_relative_error, std::abs(x - reference) / std::abs(reference));
  }
  ::testing::Test::RecordProperty("max_xi_error", Scientific(both.max_xi_error));
  ::testing::Test::RecordProperty("max_zeta_error", Scientific(both.max_zeta_error));
  ::testing::Test::RecordProperty("rms_relative_error", Scientific(both.rms_relative_error));
  return both;
}

// Both integrate the same ODE by RK4 at the same step, in different coordinates (our Euler angles
// and body velocities, MuJoCo's quaternion and world velocity), so they differ by RK4's
// truncation error at 0.1 ms and round-off. Measured: 3.3e-12 in xi and 3.1e-12 in zeta at most
// over the trace under either law, the tracking RMS equal to 1e-13 relative. smc_eal's sgn(s)
// would turn a difference that flips the sign of an s_i near 0 into a jump of 2 eps in the
// commanded acceleration and the traces would part at the chattering's amplitude; that it does
// not is part of what is checked (sample 0 is the exact initial state on both sides for that
// reason, mujoco_trial.cc). The bounds leave a factor ~300 for other compilers and libm.
constexpr double kStateTolerance = 1e-9;        // [m, rad; m/s, rad/s]
constexpr double kRmsRelativeTolerance = 1e-9;  // [-]

TEST_F(RigidTrialAgreement, MujocoAndOursAgreeSampleBySampleAndInTheTrackingRms) {
  for (const char* controller : {"smc_bl", "smc_eal"}) {
    SCOPED_TRACE(controller);
    const BothTrials both = RunBoth(study_, controller, MujocoForceHold::kBodyFrame, kSubsteps);
    ASSERT_TRUE(both.ours.ok) << both.ours.failure_reason;
    ASSERT_TRUE(both.theirs.ok) << both.theirs.failure_reason;
    EXPECT_EQ(both.theirs.solver.steps, both.ours.solver.steps);
    EXPECT_EQ(both.theirs.solver.rhs_evaluations, both.ours.solver.rhs_evaluations);
    EXPECT_LT(both.max_xi_error, kStateTolerance);
    EXPECT_LT(both.max_zeta_error, kStateTolerance);
    EXPECT_LT(both.rms_relative_error, kRmsRelativeTolerance);
  }
}

// Holding qfrc_applied (the world-frame force) instead of tau in V is a different ODE: its error
// does not shrink with MuJoCo's step. In this trial, whose vehicle turns at up to ~0.4 rad/s, it
// is measured at 2.8e-4 in xi under smc_bl, 1e8 times the body-frame hold's.
TEST_F(RigidTrialAgreement, HoldingTheWorldFrameForceIsADifferentSampledSystem) {
  const BothTrials both = RunBoth(study_, "smc_bl", MujocoForceHold::kGeneralizedForce, kSubsteps);
  ASSERT_TRUE(both.ours.ok && both.theirs.ok);
  EXPECT_GT(both.max_xi_error, 1e4 * kStateTolerance);
}

}  // namespace
}  // namespace mujoco_trial_test
}  // namespace uvms::peer
