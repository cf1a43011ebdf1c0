// Closed-loop properties on the nominal plant: the controller's model is the plant, there is no
// current and no disturbance, the controller runs at 100 Hz with zero-order hold and RK4 at 1 ms
// integrates between samples (controller_testing.h). The initial state and the reference are the
// seed paper's (Section 4): xi0 = [2 2 0 10deg 20deg 0 0 0], zeta0 = 0, the helix; then
// s(0) = [2, -1.50, 0.5, -0.175, -0.349, 0, 0.175, 0.349] for c = 1. One case runs on a 4-joint
// arm instead (ControllerFourJointTest).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "controllers/registry.h"
#include "plant/kinematics.h"
#include "tests/controllers/controller_testing.h"

namespace uvms {
namespace closed_loop_test {
namespace {

using testing::ClosedLoopOptions;
using testing::ClosedLoopTrace;
using testing::PaperHelix;
using testing::PaperInitialState;
using testing::PaperModel;
using testing::SimulateClosedLoop;
using testing::TestRegistry;

constexpr int kPaperDof = 8;  // the paper's arm: 6 + 2

// smc_eal's defaults, which these tests are about.
constexpr double kK = 20.0;                       // [1/s]
constexpr double kEps = 0.05;                     // [m/s^2 | rad/s^2]
const DofVector kC = DofVector::Ones(kPaperDof);  // [1/s]

ClosedLoopTrace RunPaperCase(const std::string& name, const nlohmann::json& params,
                             double duration_s, double sample_period_s = 0.01, int substeps = 10,
                             bool record_substeps = false) {
  auto controller = TestRegistry().Create(name, params, PaperModel());
  const ClosedLoopOptions options{.duration_s = duration_s,
                                  .sample_period_s = sample_period_s,
                                  .substeps = substeps,
                                  .record_substeps = record_substeps};
  return SimulateClosedLoop(*controller, *PaperModel(), PaperHelix, PaperInitialState(), options);
}

// The reaching-law envelope and its sampling allowance.
//
// Continuous time, on the nominal plant, smc_eal gives s_dot = -eps sgn(s) - k s exactly, and
// |s_i(t)| follows (|s_i(0)| + eps/k) e^(-kt) - eps/k until t_r. Sampled with zero-order hold,
// s_dot_i(t) = -eps sgn(s_i) - k s_i(t) + d_i(t) inside each sample, with two sources of d:
//  - the held reaching term -eps sgn(s_n) - k s_n instead of -eps sgn(s) - k s(t). While |s_i|
//    falls this only helps (|s(t)| < |s_n|), which is why ZOH alone reaches faster (it is the
//    tangent of a convex curve); near the surface it leaves Gao's quasi-sliding band
//    |s_i| <= eps T / (1 - kT) (Gao, Wang & Homaifa, IEEE TIE 42(2), 1995);
//  - the held tau: velocity-dependent forces (the vehicle's added-mass Coriolis and Munk moment,
//    the arm's coupling) move within the sample while tau does not, so xi_ddot drifts from the
//    commanded xi_dd_ref. On the paper's start, with k s(0) = 40 m/s^2 in surge, this is large
//    on the light DOFs: the vehicle's attitude and, through it, the arm.
// With D_i = sup sgn(s_i) d_i over the reaching phase (the part that pushes |s_i| up), the
// comparison lemma gives |s_i| <= envelope + D_i / k, so the test's allowance is
//   delta_i = eps T / (1 - kT) + D_i / k,
// with D_i measured from the simulated state and the held tau (xi_ddot from the plant under
// tau_n against what the reaching law asks for). It is not a fudge factor: a second run at 1 kHz
// shows D_i, the allowance and the actual excess all fall about tenfold, i.e. they are
// first-order sampling effects, and the heavy translational DOFs need no allowance beyond the
// band at all. Figures at 100 Hz: delta = 0.13 rad/s on q2 (s(0) = 0.35), 0.05 rad/s on roll and
// pitch; the measured excess there is 0.040 and 0.015 rad/s.
struct ReachingCheck {
  DofVector d_max = DofVector::Zero(kPaperDof);  ///< D_i [m/s^2 | rad/s^2]
  DofVector delta = DofVector::Zero(kPaperDof);  ///< allowance [m/s | rad/s]
  /// max of |s_i| - envelope_i [m/s | rad/s]
  DofVector excess = DofVector::Constant(kPaperDof, -1e9);
  double band = 0.0;  ///< eps T / (1 - kT) [m/s | rad/s]
};

ReachingCheck CheckReachingLaw(double sample_period_s, int substeps) {
  const double T = sample_period_s;
  const ClosedLoopTrace trace = RunPaperCase("smc_eal", nullptr, 0.4, T, substeps, true);
  const DofVector s0 = testing::SlidingVariable(kC, trace.state_fine.front(), PaperHelix(0.0));
  ReachingCheck out;
  out.band = kEps * T / (1.0 - kK * T);
  for (int i = 0; i < kPaperDof; ++i) {
    const double a0 = std::abs(s0[i]);
    if (a0 == 0.0) continue;  // psi starts on its surface
    const double t_r = std::log((kK * a0 + kEps) / kEps) / kK;
    // The reaching phase: up to t_r or until s_i first enters its quasi-sliding band.
    std::vector<std::size_t> window;
    for (std::size_t m = 0; m + 1 < trace.t_fine.size() && trace.t_fine[m] <= t_r; ++m) {
      const PlantState& x = trace.state_fine[m];
      const Reference r = PaperHelix(trace.t_fine[m]);
      const double s = testing::SlidingVariable(kC, x, r)[i];
      if (std::abs(s) <= out.band) break;
      window.push_back(m);
      const DofVector& tau = trace.tau[m / substeps];
      const double s_dot = (kC.cwiseProduct(r.xi_d_dot - XiDot(x.xi, x.zeta)) + r.xi_d_ddot -
                            testing::XiDdot(*PaperModel(), x, tau))[i];
      const double sign = s > 0.0 ? 1.0 : -1.0;
      out.d_max[i] = std::max(out.d_max[i], sign * (s_dot + kEps * sign + kK * s));
    }
    out.delta[i] = out.band + out.d_max[i] / kK;
    for (std::size_t m : window) {
      const double t = trace.t_fine[m];
      const double s = testing::SlidingVariable(kC, trace.state_fine[m], PaperHelix(t))[i];
      const double envelope = (a0 + kEps / kK) * std::exp(-kK * t) - kEps / kK;
      out.excess[i] = std::max(out.excess[i], std::abs(s) - envelope);
    }
  }
  return out;
}

TEST(ControllerReachingLawTest, EverySlidingVariableFallsAtLeastAsFastAsTheReachingLaw) {
  const ReachingCheck at_100_hz = CheckReachingLaw(0.01, 10);
  const ReachingCheck at_1_khz = CheckReachingLaw(0.001, 10);
  std::cout << "100 Hz: D      = " << at_100_hz.d_max.transpose()
            << "\n        delta  = " << at_100_hz.delta.transpose()
            << "\n        excess = " << at_100_hz.excess.transpose()
            << "\n1 kHz:  D      = " << at_1_khz.d_max.transpose()
            << "\n        delta  = " << at_1_khz.delta.transpose()
            << "\n        excess = " << at_1_khz.excess.transpose() << "\n";
  for (int i = 0; i < kPaperDof; ++i) {
    if (i == 5) continue;  // psi: s(0) = 0, nothing to reach
    EXPECT_LE(at_100_hz.excess[i], at_100_hz.delta[i]) << "DOF " << i << " at 100 Hz";
    EXPECT_LE(at_1_khz.excess[i], at_1_khz.delta[i]) << "DOF " << i << " at 1 kHz";
    // Where the held-tau drift, not the band, sets the allowance, it is a sampling effect: ten
    // times the rate, at least five times less.
    if (at_100_hz.d_max[i] / kK > at_100_hz.band) {
      EXPECT_LE(at_1_khz.d_max[i], 0.2 * at_100_hz.d_max[i]) << "DOF " << i;
      EXPECT_LE(at_1_khz.excess[i], 0.2 * at_100_hz.excess[i]) << "DOF " << i;
    }
  }
  // The heavy translational DOFs fall at least as fast as the law to within the band.
  for (int i = 0; i < 3; ++i) EXPECT_LE(at_100_hz.excess[i], at_100_hz.band) << "DOF " << i;
}

// V = s^T s / 2 decreases while s is outside the band where sampling can hold it up: by the
// argument above, dV/dt = sum_i (-eps |s_i| - k s_i^2 + s_i d_i) < 0 once |s| > |delta| (both
// 2-norms over the DOFs). Checked at the control instants from s(0) until |s| first falls
// below that radius (0.16 at 100 Hz); the run shows V actually keeps falling down to
// |s| ~ 7e-3, where the arm's sampling disturbance takes over.
TEST(ControllerReachingLawTest, LyapunovFunctionDecreasesOutsideTheQuasiSlidingBand) {
  for (const auto& [T, substeps] : {std::pair{0.01, 10}, std::pair{0.001, 10}}) {
    const double radius = CheckReachingLaw(T, 10).delta.norm();
    const ClosedLoopTrace trace = RunPaperCase("smc_eal", nullptr, 1.0, T, substeps);
    std::size_t n = 0;
    for (; n + 1 < trace.t.size() && trace.s[n].norm() > radius; ++n) {
      const DofVector s_n = testing::SlidingVariable(kC, trace.state[n], PaperHelix(trace.t[n]));
      const DofVector s_next =
          testing::SlidingVariable(kC, trace.state[n + 1], PaperHelix(trace.t[n + 1]));
      ASSERT_LT(s_next.squaredNorm(), s_n.squaredNorm())
          << "T = " << T << " s: V increased at t = " << trace.t[n] << " s, |s| = " << s_n.norm();
    }
    EXPECT_GT(n, 0u);
    std::cout << "T = " << T << " s: V = s^T s/2 fell monotonically from "
              << 0.5 * trace.s.front().squaredNorm() << " for " << n
              << " samples until |s| <= " << radius << "\n";
  }
}

TEST(ControllerHelixTrackingTest, SmcEalAndCtcTrackThePaperHelixWithinOneMillimetre) {
  for (const char* name : {"smc_eal", "ctc"}) {
    const ClosedLoopTrace trace = RunPaperCase(name, nullptr, 21.0);
    double position = 0.0, attitude = 0.0, joints = 0.0;
    for (std::size_t n = 0; n < trace.t.size(); ++n) {
      if (trace.t[n] < 20.0) continue;
      const DofVector e = PaperHelix(trace.t[n]).xi_d - trace.state[n].xi;
      position = std::max(position, e.head<3>().norm());
      attitude = std::max(attitude, e.segment<3>(3).cwiseAbs().maxCoeff());
      joints = std::max(joints, e.tail(2).cwiseAbs().maxCoeff());
    }
    std::cout << name << " after 20 s: max position error " << position << " m, attitude "
              << attitude << " rad, joints " << joints << " rad\n";
    EXPECT_LT(position, 1e-3) << name;
  }
}

// The paper's claim, measured: at equal reaching speed a constant-rate law chatters more than
// the exponential one, and a boundary layer chatters less than both. Chattering is the total
// variation of tau per second over [1 s, 6 s], after every controller has reached its surface.
TEST(ControllerChatteringTest, ConstantRateChattersMoreAtEqualReachingSpeedAndBoundaryLayerLess) {
  const ClosedLoopTrace eal = RunPaperCase("smc_eal", nullptr, 6.0);
  const double t_eal = testing::ReachingTime(eal);
  ASSERT_LT(t_eal, 0.5);
  // Raise smc_cr's eps in 25 % steps from smc_eal's until it reaches s = 0 as fast.
  double eps_cr = kEps;
  while (testing::ReachingTime(RunPaperCase("smc_cr", {{"eps", eps_cr}}, t_eal + 0.1)) > t_eal) {
    eps_cr *= 1.25;
    ASSERT_LT(eps_cr, 100.0);
  }
  const ClosedLoopTrace cr = RunPaperCase("smc_cr", {{"eps", eps_cr}}, 6.0);
  const ClosedLoopTrace bl = RunPaperCase("smc_bl", nullptr, 6.0);
  const double tv_eal = testing::TotalVariationPerSecond(eal, 1.0, 6.0);
  const double tv_cr = testing::TotalVariationPerSecond(cr, 1.0, 6.0);
  const double tv_bl = testing::TotalVariationPerSecond(bl, 1.0, 6.0);
  std::cout << "reaching time: smc_eal " << t_eal << " s, smc_cr " << testing::ReachingTime(cr)
            << " s at eps = " << eps_cr << "\ntotal variation of tau [N/s]: smc_cr " << tv_cr
            << ", smc_eal " << tv_eal << ", smc_bl " << tv_bl << "\n";
  EXPECT_LE(testing::ReachingTime(cr), t_eal);
  EXPECT_GT(tv_cr, tv_eal);
  EXPECT_LT(tv_bl, tv_eal);
  EXPECT_LT(tv_bl, tv_cr);
}

// Any arm: ctc on the 4-joint BlueROV2 + Alpha 5 (plant/models/bluerov2_alpha5.json, nominal =
// plant) holds the vehicle at its set point while every joint follows a step of e0 = 0.1 rad
// from the stretched arm (q = 0, at rest). In continuous time feedback linearisation makes every
// DOF's error obey e_ddot + kd e_dot + kp e = 0 exactly; with the defaults (kp = 25 1/s^2,
// kd = 10 1/s: a double pole at -omega, omega = 5 rad/s)
//   e_joint(t) = e0 (1 + omega t) e^(-omega t),   e_vehicle(t) = 0.
// Sampling with zero-order hold is the only departure from that: tau is computed for the state at
// t_n and held while the arm moves, which leaves the arm's reaction on the vehicle and its own
// coupling uncancelled for up to T. Those are first-order effects in omega T, so
//  - at 100 Hz (omega T = 0.05) the joints stay within omega T e0 = 5 mrad of the continuous
//    solution and the vehicle within 1e-5 m and 1e-4 rad of its set point (measured: 2.5 mrad,
//    1.2e-6 m, 4.5e-5 rad, the largest on the light wrist rotate q4 and in roll);
//  - at 1 kHz all three fall at least fivefold (measured: tenfold, as first order predicts);
//  - after 3 s every joint error is below 1e-4 e0: the continuous loop is at 5e-6 e0 there
//    (4.9e-7 rad), the sampled one decays like its slower pole, e^(-4.4 t) for a held
//    acceleration at 100 Hz, and the arm's coupling within a sample moves that rate a little
//    (measured: 1.9e-6 rad at most).
// RK4 at 1 ms in both runs, so only the sampling differs.
struct StepResponse {
  double joint_deviation = 0.0;   ///< max |e_j(t_n) - e_c(t_n)| over joints and samples [rad]
  double vehicle_position = 0.0;  ///< max |e_xyz(t_n)| [m]
  double vehicle_attitude = 0.0;  ///< max |e_phi,theta,psi(t_n)| [rad]
  DofVector final_joint_error;    ///< e_q at the last sample [rad]
};

StepResponse RunFourJointStep(double sample_period_s, int substeps, double e0) {
  const std::shared_ptr<const UvmsModel> model = testing::FourJointModel();
  const int num_dof = model->num_dof();
  Reference set_point = Reference::Zero(num_dof);
  set_point.xi_d.tail(model->num_joints()).setConstant(e0);
  auto controller = TestRegistry().Create("ctc", nullptr, model);
  const ClosedLoopOptions options{
      .duration_s = 3.0, .sample_period_s = sample_period_s, .substeps = substeps};
  const ClosedLoopTrace trace = SimulateClosedLoop(
      *controller, *model, [&](double) { return set_point; }, PlantState::Zero(num_dof), options);
  constexpr double kOmega = 5.0;  // sqrt(kp) = kd / 2 [rad/s]
  StepResponse out;
  for (std::size_t n = 0; n < trace.t.size(); ++n) {
    const DofVector e = set_point.xi_d - trace.state[n].xi;
    const double t = trace.t[n];
    const double e_c = e0 * (1.0 + kOmega * t) * std::exp(-kOmega * t);
    out.joint_deviation =
        std::max(out.joint_deviation, (e.tail(model->num_joints()).array() - e_c).abs().maxCoeff());
    out.vehicle_position = std::max(out.vehicle_position, e.head<3>().norm());
    out.vehicle_attitude = std::max(out.vehicle_attitude, e.segment<3>(3).cwiseAbs().maxCoeff());
  }
  out.final_joint_error = (set_point.xi_d - trace.state.back().xi).tail(model->num_joints());
  return out;
}

TEST(ControllerFourJointTest, CtcHoldsTheVehicleWhileTheJointsFollowAStep) {
  constexpr double kE0 = 0.1;       // [rad]
  constexpr double kOmegaT = 0.05;  // omega T at 100 Hz
  const StepResponse at_100_hz = RunFourJointStep(0.01, 10, kE0);
  const StepResponse at_1_khz = RunFourJointStep(0.001, 1, kE0);
  for (const auto& [rate, r] : {std::pair{"100 Hz", at_100_hz}, std::pair{"1 kHz", at_1_khz}}) {
    std::cout << rate << ": joints within " << r.joint_deviation
              << " rad of the continuous response, vehicle within " << r.vehicle_position
              << " m and " << r.vehicle_attitude << " rad; final joint errors "
              << r.final_joint_error.transpose() << " rad\n";
  }
  EXPECT_LT(at_100_hz.joint_deviation, kOmegaT * kE0);
  EXPECT_LT(at_100_hz.vehicle_position, 1e-5);
  EXPECT_LT(at_100_hz.vehicle_attitude, 1e-4);
  EXPECT_LT(at_1_khz.joint_deviation, 0.2 * at_100_hz.joint_deviation);
  EXPECT_LT(at_1_khz.vehicle_position, 0.2 * at_100_hz.vehicle_position);
  EXPECT_LT(at_1_khz.vehicle_attitude, 0.2 * at_100_hz.vehicle_attitude);
  ASSERT_EQ(at_100_hz.final_joint_error.size(), 4);
  EXPECT_LT(at_100_hz.final_joint_error.cwiseAbs().maxCoeff(), 1e-4 * kE0);
  EXPECT_LT(at_1_khz.final_joint_error.cwiseAbs().maxCoeff(), 1e-4 * kE0);
}

// Every registered controller, with its defaults, stays stable on the paper's case.
class ControllerPaperCaseTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ControllerPaperCaseTest, DefaultsStayStableAndConvergeOnThePaperCase) {
  const ClosedLoopTrace trace = RunPaperCase(GetParam(), nullptr, 20.0);
  const DofVector e = PaperHelix(trace.t.back()).xi_d - trace.state.back().xi;
  std::cout << GetParam() << " at 20 s: position error " << e.head<3>().norm() << " m, attitude "
            << e.segment<3>(3).cwiseAbs().maxCoeff() << " rad, joints "
            << e.tail(2).cwiseAbs().maxCoeff() << " rad; chattering "
            << testing::TotalVariationPerSecond(trace, 1.0, 20.0) << " N/s\n";
  EXPECT_LT(e.head<3>().norm(), 0.1);  // from 2.8 m
  EXPECT_LT(e.tail(5).cwiseAbs().maxCoeff(), 0.5);
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredController, ControllerPaperCaseTest,
                         ::testing::ValuesIn(testing::RegisteredNames()), testing::NameOfParam);

}  // namespace
}  // namespace closed_loop_test
}  // namespace uvms
