// The thruster level of the sampled-data loop (plant/actuation.h, integrators/plant_ode.h,
// studies/simulation/trial.cc): without limits and dynamics it reproduces the generalised-force
// trial; a first-order thruster's state follows its analytic step response inside both
// integrators; the structured Jacobian covers the actuator states; a thruster-level trial
// records thrusts within the limits and names its thruster metrics.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "controllers/registry.h"
#include "integrators/plant_integrator.h"
#include "plant/actuation.h"
#include "plant/dof_vocabulary.h"
#include "studies/analysis/metric_names.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace thruster_trial_test {
namespace {

const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

// A vectored 8-thruster layout like the BlueROV2 Heavy's, scaled to the paper's vehicle: four
// horizontal thrusters at the corners, 45 deg to the centre line, and four vertical ones.
std::vector<ThrusterParameters> VectoredLayout(double limit_N, const ActuatorDynamics& dynamics) {
  std::vector<ThrusterParameters> thrusters;
  const double c = std::sqrt(0.5);
  const double corners[4][2] = {{0.6, 0.4}, {0.6, -0.4}, {-0.6, 0.4}, {-0.6, -0.4}};
  for (int i = 0; i < 4; ++i) {
    ThrusterParameters t;
    t.name = "h" + std::to_string(i + 1);
    t.position_m = Vector3(corners[i][0], corners[i][1], 0.05);
    // Front thrusters point out and forward, rear ones out and aft.
    t.direction = Vector3(corners[i][0] > 0 ? c : -c, corners[i][1] > 0 ? -c : c, 0.0);
    t.min_thrust_N = -limit_N;
    t.max_thrust_N = limit_N;
    t.dynamics = dynamics;
    thrusters.push_back(t);
  }
  for (int i = 0; i < 4; ++i) {
    ThrusterParameters t;
    t.name = "v" + std::to_string(i + 1);
    t.position_m = Vector3(0.8 * corners[i][0], 1.2 * corners[i][1], -0.1);
    t.direction = Vector3::UnitZ();
    t.min_thrust_N = -limit_N;
    t.max_thrust_N = limit_N;
    t.dynamics = dynamics;
    thrusters.push_back(t);
  }
  return thrusters;
}

// The paper's helix, shortened, on RK4.
Study PaperStudy(double duration_s) {
  nlohmann::json document =
      ReadStudyDocument(std::string(UVMS_SOURCE_DIR) + "/studies/paper_helix.json");
  document["duration_s"] = duration_s;
  document["integrator"] = {{"kind", "rk4"}};
  document["metrics"] = {{"transient_s", 0.5 * duration_s}, {"robustness_shift_s", 0.0}};
  return ParseStudy(document, std::string(UVMS_SOURCE_DIR) + "/studies/paper_helix.json",
                    Registry());
}

Study AtThrusterLevel(Study study, double limit_N, const ActuatorDynamics& dynamics) {
  study.plant.thrusters = VectoredLayout(limit_N, dynamics);
  study.plant.joint_actuators.clear();
  study.actuation.thrusters = true;
  return study;
}

double MaxDifference(const std::vector<DofVector>& a, const std::vector<DofVector>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    worst = std::max(worst, (a[k] - b[k]).cwiseAbs().maxCoeff());
  return worst;
}

// Without limits and dynamics the thrusters deliver B f = tau_v to rounding (the allocation is
// exact for a feasible demand), so the trajectory is the generalised-force one to 1e-12 over
// 20 s, for smooth and discontinuous laws alike.
TEST(ThrusterTrialTest, NoLimitsAndNoDynamicsReproduceTheGeneralisedForceTrial) {
  const Study generalised = PaperStudy(20.0);
  const Study thrusters = AtThrusterLevel(generalised, 1e9, ActuatorDynamics{});
  const TrialRunner a(generalised, Registry());
  const TrialRunner b(thrusters, Registry());
  ASSERT_NE(b.actuators(), nullptr);
  for (std::size_t c = 0; c < generalised.controllers.size(); ++c) {
    TrialRecording ra, rb;
    const TrialResult result_a = a.Run(c, 0, &ra);
    const TrialResult result_b = b.Run(c, 0, &rb);
    ASSERT_TRUE(result_a.ok && result_b.ok) << generalised.controllers[c].label;
    ASSERT_EQ(ra.trace.size(), rb.trace.size());
    EXPECT_LE(MaxDifference(ra.trace.xi, rb.trace.xi), 1e-12) << generalised.controllers[c].label;
    EXPECT_LE(MaxDifference(ra.trace.zeta, rb.trace.zeta), 1e-12)
        << generalised.controllers[c].label;
    // The wrench error is rounding only.
    for (double e : rb.trace.wrench_error) ASSERT_LE(e, 1e-9);
    EXPECT_NEAR(result_a.metrics.position_error.rms, result_b.metrics.position_error.rms, 1e-12);
  }
}

// A held command f through G(s) = 1 / (T s + 1) from rest: f (1 - exp(-t / T)), inside the plant
// ODE of either integrator, to 1e-10 N (RK4 at 1 ms, T = 0.2 s: local error (h/T)^5 / 120 per
// step) and 1e-7 N (CVODE at its default rtol 1e-10 on thrusts of ~10 N).
TEST(ThrusterTrialTest, AFirstOrderThrusterFollowsItsAnalyticStepResponse) {
  ModelParameters model = PaperStudy(1.0).plant;
  ActuatorDynamics lag;
  lag.kind = ActuatorDynamics::Kind::kFirstOrder;
  lag.time_constant_s = 0.2;
  model.thrusters = VectoredLayout(1e9, lag);
  const UvmsModel plant(model);
  const Actuators actuators(model, AllocationOptions{});
  ASSERT_EQ(actuators.num_states(), 8);
  DofVector tau = DofVector::Zero(plant.num_dof());
  tau << 20.0, -10.0, 15.0, 2.0, -3.0, 1.0, 0.5, -0.2;
  const ActuatorVector command = actuators.Command(tau);
  for (const IntegratorKind kind : {IntegratorKind::kRk4, IntegratorKind::kCvode}) {
    IntegratorOptions options;
    options.kind = kind;
    options.rk4.max_substep_s = 1e-3;
    const auto integrator = MakePlantIntegrator(options, plant, nullptr, &actuators);
    integrator->Reset(0.0, PlantState::Zero(plant.num_dof()));
    const double tolerance = kind == IntegratorKind::kRk4 ? 1e-10 : 1e-7;
    for (int k = 1; k <= 50; ++k) {
      const double t = 0.01 * k;
      ASSERT_TRUE(integrator->Advance(t, command, nullptr).ok);
      const ActuatorStateVector w = integrator->actuator_state();
      for (int i = 0; i < 8; ++i) {
        ASSERT_NEAR(w[i], command[i] * (1.0 - std::exp(-t / 0.2)), tolerance)
            << integrator->name() << " thruster " << i << " t = " << t;
      }
    }
  }
}

// The structured Jacobian with actuator states against the plain difference quotient, to the
// same bound as without them (integrators_test: 1e-5 relative to the column's scale).
TEST(ThrusterTrialTest, TheStructuredJacobianCoversTheActuatorStates) {
  ModelParameters model = PaperStudy(1.0).plant;
  ActuatorDynamics third;
  third.kind = ActuatorDynamics::Kind::kTransferFunction;
  third.numerator = {1000.0};
  third.denominator = {1.0, 30.0, 300.0, 1000.0};  // (s + 10)^3
  model.thrusters = VectoredLayout(60.0, third);
  const UvmsModel plant(model);
  const Actuators actuators(model, AllocationOptions{});
  const PlantOde ode(plant, nullptr, &actuators);
  ASSERT_EQ(ode.state_size(), 16 + 24);
  StateVector x(ode.state_size());
  for (int i = 0; i < x.size(); ++i) x[i] = 0.1 * std::sin(1.0 + i);
  DofVector tau = DofVector::Zero(plant.num_dof());
  tau << 20.0, -10.0, 15.0, 2.0, -3.0, 1.0, 0.5, -0.2;
  const ActuatorVector command = actuators.Command(tau);
  const StateVector f = ode.Derivative(0.0, x, command);
  StateMatrix structured, plain;
  ode.Jacobian(0.0, x, command, f, &structured);
  ode.DifferenceQuotientJacobian(0.0, x, command, f, &plain);
  ASSERT_EQ(structured.rows(), x.size());
  const double scale = plain.cwiseAbs().maxCoeff();
  EXPECT_LE((structured - plain).cwiseAbs().maxCoeff(), 1e-5 * scale);
}

// The sampled loop's steps at the thruster level allocate nothing: the allocation, and Advance
// of RK4 and of CVODE (Adams, and BDF with the structured Jacobian over the actuator states)
// with eight third-order thrusters that saturate.
TEST(ThrusterTrialTest, TheThrusterLevelAllocatesNothing) {
  ModelParameters model = PaperStudy(1.0).plant;
  ActuatorDynamics third;
  third.kind = ActuatorDynamics::Kind::kTransferFunction;
  third.numerator = {1000.0};
  third.denominator = {1.0, 30.0, 300.0, 1000.0};
  model.thrusters = VectoredLayout(60.0, third);
  const UvmsModel plant(model);
  const Actuators actuators(model, AllocationOptions{});
  DofVector tau = DofVector::Zero(plant.num_dof());
  tau << 200.0, -100.0, 150.0, 20.0, -30.0, 10.0, 0.5, -0.2;  // beyond the 60 N thrusters
  IntegratorOptions rk4;
  rk4.kind = IntegratorKind::kRk4;
  IntegratorOptions adams;
  IntegratorOptions bdf;
  bdf.cvode.method = CvodeMethod::kBdf;
  for (const IntegratorOptions& options : {rk4, adams, bdf}) {
    const auto integrator = MakePlantIntegrator(options, plant, nullptr, &actuators);
    integrator->Reset(0.0, PlantState::Zero(plant.num_dof()));
    PlantState state = PlantState::Zero(plant.num_dof());
    HeldInput command = actuators.Command(tau);
    ASSERT_TRUE(integrator->Advance(0.01, command, &state).ok);
    bool ok = true;
    ::uvms::testing::NoAllocationScope scope;
    for (int k = 2; k <= 30; ++k) {
      command = actuators.Command(tau);
      ok = ok && integrator->Advance(0.01 * k, command, &state).ok;
    }
    EXPECT_EQ(scope.Allocations(), 0u) << integrator->name();
    EXPECT_TRUE(ok) << integrator->name();
  }
}

// A thruster-level trial with limits below the demand and a lag: thrusts stay within the
// limits, the thruster metrics are present, finite and named by the thrusters.
TEST(ThrusterTrialTest, AThrusterLevelTrialRecordsThrustsWithinTheLimits) {
  ActuatorDynamics lag;
  lag.kind = ActuatorDynamics::Kind::kFirstOrder;
  lag.time_constant_s = 0.05;
  const Study study = AtThrusterLevel(PaperStudy(10.0), 150.0, lag);
  const TrialRunner runner(study, Registry());
  TrialRecording recording;
  const TrialResult result = runner.Run(0, 0, &recording);
  ASSERT_TRUE(result.ok) << result.failure_reason;
  ASSERT_EQ(recording.trace.thrust.size(), recording.trace.size());
  for (const ThrustVector& f : recording.trace.thrust) {
    ASSERT_EQ(f.size(), 8);
    ASSERT_LE(f.cwiseAbs().maxCoeff(), 150.0);
  }
  ASSERT_TRUE(result.metrics.thrusters.has_value());
  const ThrusterMetrics& th = *result.metrics.thrusters;
  EXPECT_EQ(th.num_thrusters, 8);
  EXPECT_GT(th.tv_total_per_s, 0.0);
  EXPECT_GE(th.limit_fraction_any, 0.0);
  EXPECT_LE(th.limit_fraction_any, 1.0);
  EXPECT_TRUE(std::isnan(th.mean_power_total_W));  // no thrust curves in this layout
  const nlohmann::json named = ToJson(result.metrics, study.Vocabulary());
  for (const char* name : {"thrust_tv_N_per_s", "thrust_tv_h1_N_per_s", "thrust_limit_fraction_v4",
                           "thrust_reversals_h3_per_s", "wrench_error_rms_N"}) {
    ASSERT_TRUE(named.contains(name)) << name;
  }
  EXPECT_TRUE(named.at("thrust_tv_h1_N_per_s").is_number());
  // The generalised level names no thruster metric, even on a model with thrusters.
  Study generalised = study;
  generalised.actuation.thrusters = false;
  const TrialResult plain = TrialRunner(generalised, Registry()).Run(0, 0);
  EXPECT_FALSE(plain.metrics.thrusters.has_value());
  EXPECT_FALSE(ToJson(plain.metrics, generalised.Vocabulary()).contains("thrust_tv_N_per_s"));
}

}  // namespace
}  // namespace thruster_trial_test
}  // namespace uvms
