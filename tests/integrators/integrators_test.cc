// The plant integrators (integrators/): the ODE and its Jacobian, RK4's order, CVODE against an
// analytic solution and against a fine RK4 under a sampled-data input, bitwise reproducibility,
// failure reporting and the absence of heap allocation.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "integrators/cvode_integrator.h"
#include "integrators/plant_integrator.h"
#include "integrators/rk4_integrator.h"
#include "plant/kinematics.h"
#include "plant/waves.h"
#include "tests/integrators/integrator_testing.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace integrators_test {
namespace {

using testing::MaxPositionError;
using testing::PdLaw;
using testing::RunSampled;

constexpr double kSample = 0.01;  // 100 Hz [s]

const UvmsModel& PaperModel() {
  static const UvmsModel model(testing::PaperModelParameters());
  return model;
}

const UvmsModel& FourJointModel() {
  static const UvmsModel model(testing::FourJointModelParameters());
  return model;
}

// A state with every coordinate away from zero, and an input that keeps it moving.
PlantState NontrivialState() {
  PlantState s = PlantState::Zero(8);
  s.xi << 0.5, -0.3, 1.2, 0.2, -0.15, 0.7, 0.4, -0.3;
  s.zeta << 0.3, -0.2, 0.1, 0.05, -0.08, 0.1, 0.3, -0.2;
  return s;
}
DofVector NontrivialInput() {
  DofVector tau(8);
  tau << 40, -20, 30, 2, -3, 4, 0.5, -0.8;
  return tau;
}

// The same for the 4-joint arm; joint torques scaled to its light links (~0.1-0.4 kg).
PlantState FourJointNontrivialState() {
  PlantState s = PlantState::Zero(10);
  s.xi << 0.5, -0.3, 1.2, 0.2, -0.15, 0.7, 0.4, -0.3, 0.6, -0.2;
  s.zeta << 0.3, -0.2, 0.1, 0.05, -0.08, 0.1, 0.3, -0.2, 0.25, -0.1;
  return s;
}
DofVector FourJointNontrivialInput() {
  DofVector tau(10);
  tau << 8, -4, 6, 0.4, -0.6, 0.8, 0.05, -0.08, 0.04, -0.02;
  return tau;
}

OceanCurrentParameters SomeCurrent() {
  OceanCurrentParameters p;
  p.enabled = true;
  p.mean_speed_mps = 0.4;
  p.speed_sigma_mps = 0.1;
  p.speed_time_constant_s = 5.0;
  p.direction_sigma_rad = 0.3;
  p.direction_time_constant_s = 10.0;
  p.vertical_angle_sigma_rad = 0.05;
  p.grid_step_s = 0.1;
  return p;
}

CvodeOptions Cvode(CvodeMethod method, ZohStrategy zoh, double rtol, double atol) {
  CvodeOptions o;
  o.method = method;
  o.zoh_strategy = zoh;
  o.relative_tolerance = rtol;
  o.absolute_tolerance = atol;
  return o;
}

// --- The ODE.

TEST(PlantOdeTest, DerivativeIsKinematicsAndDynamics) {
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(PaperModel(), &current);
  const PlantState s = NontrivialState();
  const StateVector f = ode.Derivative(3.3, s.Stacked(), NontrivialInput());
  ASSERT_EQ(f.size(), 16);
  EXPECT_EQ(f.head(8), XiDot(s.xi, s.zeta));
  EXPECT_EQ(f.tail(8),
            PaperModel().ForwardDynamics(s.xi, s.zeta, NontrivialInput(), current.Sample(3.3)));
}

TEST(PlantOdeTest, StructuredJacobianMatchesDifferenceQuotient) {
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(PaperModel(), &current);
  RandomStream rng(2, 0, RandomPurpose::kTuning);
  for (int trial = 0; trial < 20; ++trial) {
    PlantState s = PlantState::Zero(8);
    for (int i = 0; i < 8; ++i) s.xi[i] = 2.0 * rng.NextUniform() - 1.0;
    for (int i = 0; i < 8; ++i) s.zeta[i] = 2.0 * rng.NextUniform() - 1.0;
    const StateVector x = s.Stacked();
    const double t = 9.0 * rng.NextUniform();
    const StateVector f = ode.Derivative(t, x, NontrivialInput());
    StateMatrix structured, plain;
    ode.Jacobian(t, x, NontrivialInput(), f, &structured);
    ode.DifferenceQuotientJacobian(t, x, NontrivialInput(), f, &plain);
    // Both are forward differences of step ~1.5e-8: they agree to O(sqrt(eps)) of the scale.
    const double scale = std::max(1.0, plain.cwiseAbs().maxCoeff());
    EXPECT_LT((structured - plain).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial;
    // The position columns are exactly zero: the plant does not depend on where it is.
    EXPECT_EQ(plain.leftCols<3>().cwiseAbs().maxCoeff(), 0.0);
  }
}

// In waves the plant depends on where it is: the structured Jacobian then differences the
// position columns too, and still matches the plain difference quotient. Waves of 2 m and 4 s
// near the surface (z ~ 1 m), so that the position columns are large; the arm's strips and the
// Froude-Krylov force on, as a wave study has them. The same bound as without waves.
TEST(PlantOdeTest, StructuredJacobianMatchesDifferenceQuotientInWaves) {
  ModelParameters parameters = testing::PaperModelParameters();
  parameters.arm_hydrodynamics = true;
  parameters.froude_krylov = true;
  const UvmsModel model(parameters);
  WaveParameters wave_parameters;
  wave_parameters.enabled = true;
  wave_parameters.significant_height_m = 2.0;
  wave_parameters.peak_period_s = 4.0;
  const WaveField waves(wave_parameters, parameters.gravity_mps2,
                        RandomStream(1, 0, RandomPurpose::kWaves));
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(model, &current, nullptr, &waves);
  RandomStream rng(3, 0, RandomPurpose::kTuning);
  for (int trial = 0; trial < 20; ++trial) {
    PlantState s = PlantState::Zero(8);
    for (int i = 0; i < 8; ++i) s.xi[i] = 2.0 * rng.NextUniform() - 1.0;
    for (int i = 0; i < 8; ++i) s.zeta[i] = 2.0 * rng.NextUniform() - 1.0;
    s.xi[2] += 1.5;  // 0.5 .. 2.5 m deep
    const StateVector x = s.Stacked();
    const double t = 9.0 * rng.NextUniform();
    const StateVector f = ode.Derivative(t, x, NontrivialInput());
    CurrentSample fluid = current.Sample(t);
    fluid.field = &waves;
    fluid.time_s = t;
    EXPECT_EQ(f.tail(8), model.ForwardDynamics(s.xi, s.zeta, NontrivialInput(), fluid));
    StateMatrix structured, plain;
    {
      testing::NoAllocationScope scope;
      ode.Jacobian(t, x, NontrivialInput(), f, &structured);
      EXPECT_EQ(scope.Allocations(), 0u);
    }
    ode.DifferenceQuotientJacobian(t, x, NontrivialInput(), f, &plain);
    const double scale = std::max(1.0, plain.cwiseAbs().maxCoeff());
    EXPECT_LT((structured - plain).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial;
    // The position columns are not zero: the orbital flow varies with x, y and depth.
    EXPECT_GT(plain.block(8, 0, 8, 3).cwiseAbs().maxCoeff(), 1e-3) << "trial " << trial;
  }
}

// Derivative and Jacobian of `model` at (x, tau) under the counter.
void ExpectOdeAllocatesNothing(const UvmsModel& model, const PlantState& state,
                               const DofVector& tau) {
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(model, &current);
  const StateVector x = state.Stacked();
  StateVector f = StateVector::Zero(x.size());
  StateMatrix jacobian;
  testing::NoAllocationScope scope;
  for (int i = 0; i < 100; ++i) f += ode.Derivative(0.01 * i, x, tau);
  ode.Jacobian(0.5, x, tau, f, &jacobian);
  EXPECT_EQ(scope.Allocations(), 0u);
  EXPECT_EQ(jacobian.rows(), x.size());
  EXPECT_TRUE(f.allFinite());
}

TEST(PlantOdeTest, DerivativeAndJacobianAllocateNothing) {
  ExpectOdeAllocatesNothing(PaperModel(), NontrivialState(), NontrivialInput());
}

TEST(PlantOdeTest, DerivativeAndJacobianAllocateNothingForFourJoints) {
  ExpectOdeAllocatesNothing(FourJointModel(), FourJointNontrivialState(),
                            FourJointNontrivialInput());
}

// The structured Jacobian's assumptions (positions enter nowhere, M depends on q only) hold for
// any arm: against the plain difference quotient on the 4-joint model.
TEST(PlantOdeTest, StructuredJacobianMatchesDifferenceQuotientForFourJoints) {
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(FourJointModel(), &current);
  RandomStream rng(2, 0, RandomPurpose::kTuning);
  for (int trial = 0; trial < 10; ++trial) {
    PlantState s = PlantState::Zero(10);
    for (int i = 0; i < 10; ++i) s.xi[i] = 2.0 * rng.NextUniform() - 1.0;
    for (int i = 0; i < 10; ++i) s.zeta[i] = 2.0 * rng.NextUniform() - 1.0;
    const StateVector x = s.Stacked();
    const double t = 9.0 * rng.NextUniform();
    const StateVector f = ode.Derivative(t, x, FourJointNontrivialInput());
    StateMatrix structured, plain;
    ode.Jacobian(t, x, FourJointNontrivialInput(), f, &structured);
    ode.DifferenceQuotientJacobian(t, x, FourJointNontrivialInput(), f, &plain);
    ASSERT_EQ(structured.rows(), 20);
    ASSERT_EQ(structured.cols(), 20);
    const double scale = std::max(1.0, plain.cwiseAbs().maxCoeff());
    EXPECT_LT((structured - plain).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial;
    EXPECT_EQ(plain.leftCols<3>().cwiseAbs().maxCoeff(), 0.0);
  }
}

// --- RK4.

// Error of one 1 s open-loop sample from a nontrivial state, with substep h, against 0.3125 ms.
std::vector<double> Rk4Errors(const OceanCurrent* current, const std::vector<double>& steps) {
  auto run = [&](double substep) {
    Rk4Integrator rk4(PaperModel(), current, Rk4Options{substep});
    rk4.Reset(0.0, NontrivialState());
    PlantState s;
    EXPECT_TRUE(rk4.Advance(1.0, NontrivialInput(), &s).ok);
    return s.Stacked();
  };
  const StateVector reference = run(0.0003125);
  std::vector<double> errors;
  for (double h : steps) errors.push_back((run(h) - reference).cwiseAbs().maxCoeff());
  return errors;
}

// Successive errors for halved steps fall by 2^4 = 16 (within [14, 18.5]).
void ExpectFourthOrder(const std::vector<double>& errors) {
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    ::testing::Test::RecordProperty("ratio_" + std::to_string(i), std::to_string(ratio));
    EXPECT_GT(ratio, 14.0) << "halving " << i;
    EXPECT_LT(ratio, 18.5) << "halving " << i;
  }
}

TEST(Rk4Test, FourthOrderConvergenceOnThePlant) {
  // Global error O(h^4): ratio 16 per halving of the substep.
  ExpectFourthOrder(Rk4Errors(nullptr, {0.04, 0.02, 0.01, 0.005}));
}

TEST(Rk4Test, FourthOrderConvergenceInAVaryingCurrent) {
  // The current's spline is C1: its acceleration has kinks at the grid nodes (0.1 s). Substeps
  // that divide the grid step never straddle a kink, and RK4 keeps its order.
  const OceanCurrent current(SomeCurrent(), 2.0, RandomStream(3, 0, RandomPurpose::kOceanCurrent));
  ExpectFourthOrder(Rk4Errors(&current, {0.025, 0.0125, 0.00625}));
}

TEST(Rk4Test, EqualSubstepsLandOnTheSample) {
  Rk4Integrator rk4(PaperModel(), nullptr, Rk4Options{1e-3});
  rk4.Reset(0.0, NontrivialState());
  PlantState s;
  for (int k = 1; k <= 100; ++k) ASSERT_TRUE(rk4.Advance(k * kSample, NontrivialInput(), &s).ok);
  EXPECT_EQ(rk4.time(), 100 * kSample);
  EXPECT_EQ(rk4.statistics().steps, 1000);  // exactly 10 substeps per 10 ms sample
  EXPECT_EQ(rk4.statistics().rhs_evaluations, 4000);
  EXPECT_EQ(rk4.statistics().advances, 100);
  // 3 ms substeps do not divide 10 ms: 4 equal substeps of 2.5 ms.
  Rk4Integrator coarse(PaperModel(), nullptr, Rk4Options{3e-3});
  coarse.Reset(0.0, NontrivialState());
  ASSERT_TRUE(coarse.Advance(kSample, NontrivialInput(), &s).ok);
  EXPECT_EQ(coarse.statistics().steps, 4);
}

// 50 RK4 samples of `model` from (x0, tau) under the counter.
void ExpectRk4AllocatesNothing(const UvmsModel& model, const PlantState& x0, const DofVector& tau) {
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  Rk4Integrator rk4(model, &current, Rk4Options{1e-3});
  rk4.Reset(0.0, x0);
  PlantState s = x0;  // sized before the scope: Advance writes into it
  bool ok = true;
  testing::NoAllocationScope scope;
  for (int k = 1; k <= 50; ++k) ok = ok && rk4.Advance(k * kSample, tau, &s).ok;
  EXPECT_EQ(scope.Allocations(), 0u);
  EXPECT_TRUE(ok);
}

TEST(Rk4Test, AdvanceAllocatesNothing) {
  ExpectRk4AllocatesNothing(PaperModel(), NontrivialState(), NontrivialInput());
}

TEST(Rk4Test, AdvanceAllocatesNothingForFourJoints) {
  ExpectRk4AllocatesNothing(FourJointModel(), FourJointNontrivialState(),
                            FourJointNontrivialInput());
}

// A successful Advance allocates nothing on our side (callbacks, statistics, result), with
// either method and strategy. The counter sees operator new only: SUNDIALS's own C malloc calls
// are not counted (CVODE sizes its workspace in CVodeInit, before this scope).
void ExpectCvodeAllocatesNothing(const UvmsModel& model, const PlantState& x0,
                                 const DofVector& tau) {
  const OceanCurrent current(SomeCurrent(), 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  for (CvodeMethod method : {CvodeMethod::kAdams, CvodeMethod::kBdf}) {
    for (ZohStrategy zoh : {ZohStrategy::kReinitEachSample, ZohStrategy::kStopTime}) {
      CvodeIntegrator cvode(model, &current, Cvode(method, zoh, 1e-9, 1e-11));
      cvode.Reset(0.0, x0);
      PlantState s;
      ASSERT_TRUE(cvode.Advance(kSample, tau, &s).ok);
      bool ok = true;
      testing::NoAllocationScope scope;
      for (int k = 2; k <= 50; ++k) ok = ok && cvode.Advance(k * kSample, tau, &s).ok;
      EXPECT_EQ(scope.Allocations(), 0u) << cvode.name() << " " << static_cast<int>(zoh);
      EXPECT_TRUE(ok);
    }
  }
}

TEST(CvodeTest, AdvanceAllocatesNothing) {
  ExpectCvodeAllocatesNothing(PaperModel(), NontrivialState(), NontrivialInput());
}

TEST(CvodeTest, AdvanceAllocatesNothingForFourJoints) {
  ExpectCvodeAllocatesNothing(FourJointModel(), FourJointNontrivialState(),
                              FourJointNontrivialInput());
}

// --- Every integrator on the same checks.

struct IntegratorCase {
  const char* name;
  IntegratorOptions options;
};
// Names, not bytes, in the test listing.
void PrintTo(const IntegratorCase& c, std::ostream* os) { *os << c.name; }

IntegratorOptions Rk4Case(double substep) {
  IntegratorOptions o;
  o.kind = IntegratorKind::kRk4;
  o.rk4.max_substep_s = substep;
  return o;
}
IntegratorOptions CvodeCase(CvodeMethod method, ZohStrategy zoh, double rtol = 1e-10,
                            double atol = 1e-12,
                            CvodeIteration iteration = CvodeIteration::kDefault) {
  IntegratorOptions o;
  o.kind = IntegratorKind::kCvode;
  o.cvode = Cvode(method, zoh, rtol, atol);
  o.cvode.iteration = iteration;
  return o;
}

const IntegratorCase kCases[] = {
    {"Rk4", Rk4Case(5e-3)},
    {"AdamsReinit", CvodeCase(CvodeMethod::kAdams, ZohStrategy::kReinitEachSample)},
    {"AdamsStopTime", CvodeCase(CvodeMethod::kAdams, ZohStrategy::kStopTime)},
    {"AdamsNewton", CvodeCase(CvodeMethod::kAdams, ZohStrategy::kReinitEachSample, 1e-10, 1e-12,
                              CvodeIteration::kNewton)},
    {"BdfReinit", CvodeCase(CvodeMethod::kBdf, ZohStrategy::kReinitEachSample)},
    {"BdfStopTime", CvodeCase(CvodeMethod::kBdf, ZohStrategy::kStopTime)},
};

class EveryIntegratorTest : public ::testing::TestWithParam<IntegratorCase> {};

INSTANTIATE_TEST_SUITE_P(All, EveryIntegratorTest, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_P(EveryIntegratorTest, PassiveNeutralVehicleDriftsWithAUniformCurrent) {
  // Weight and buoyancy cancel at every body; started with nu_r = 0 the vehicle needs no force to
  // move with the water, so nu_r stays 0, the attitude and joints stay put and the position
  // advances with the current: p(t) = p0 + v_c t (an exact solution, drag and added-mass terms
  // being functions of nu_r).
  const UvmsModel model(testing::NeutralParameters());
  const OceanCurrent current(UniformCurrentParameters(0.5, 0.6, 0.2), 20.0,
                             RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const Vector3 v_c = current.Sample(0.0).velocity_E;
  PlantState x0 = PlantState::Zero(8);
  x0.xi << 1.0, 2.0, 3.0, 0.3, -0.2, 1.1, 0.5, -0.4;
  x0.zeta.head<3>() = RotationZyx(x0.xi[3], x0.xi[4], x0.xi[5]).transpose() * v_c;
  auto integrator = MakePlantIntegrator(GetParam().options, model, &current);
  const auto run = RunSampled(*integrator, x0, 20.0, kSample,
                              [](double, const PlantState&) { return DofVector::Zero(8).eval(); });
  ASSERT_TRUE(run.last.ok) << run.last.reason;
  for (std::size_t k = 0; k < run.states.size(); k += 100) {
    const double t = k * kSample;
    const PlantState& s = run.states[k];
    EXPECT_LT((s.xi.head<3>() - (x0.xi.head<3>() + v_c * t)).norm(), 1e-9) << "t = " << t;
    EXPECT_LT((s.xi.tail(5) - x0.xi.tail(5)).cwiseAbs().maxCoeff(), 1e-10) << "t = " << t;
    Vector6 nu_r = s.zeta.head<6>();
    nu_r.head<3>() -= RotationZyx(s.xi[3], s.xi[4], s.xi[5]).transpose() * v_c;
    EXPECT_LT(nu_r.norm(), 1e-10) << "t = " << t;
    EXPECT_LT(s.zeta.tail(2).norm(), 1e-10) << "t = " << t;
  }
}

TEST_P(EveryIntegratorTest, SameSeedGivesABitwiseIdenticalTrajectory) {
  const auto make = [&](std::uint64_t trial) {
    return std::make_unique<OceanCurrent>(SomeCurrent(), 3.0,
                                          RandomStream(77, trial, RandomPurpose::kOceanCurrent));
  };
  const auto current_a = make(4), current_b = make(4), current_c = make(5);
  const PdLaw pd(PaperModel(), testing::SlowHelixStart().xi, 1.0);
  auto law = [&](double t, const PlantState& s) { return pd(testing::SlowHelix(t), s); };
  auto a = MakePlantIntegrator(GetParam().options, PaperModel(), current_a.get());
  auto b = MakePlantIntegrator(GetParam().options, PaperModel(), current_b.get());
  auto c = MakePlantIntegrator(GetParam().options, PaperModel(), current_c.get());
  const auto run_a = RunSampled(*a, testing::SlowHelixStart(), 3.0, kSample, law);
  const auto run_b = RunSampled(*b, testing::SlowHelixStart(), 3.0, kSample, law);
  // The same integrator again after Reset(): nothing of the first run may survive.
  const auto run_a_again = RunSampled(*a, testing::SlowHelixStart(), 3.0, kSample, law);
  const auto run_c = RunSampled(*c, testing::SlowHelixStart(), 3.0, kSample, law);
  ASSERT_EQ(run_a.states.size(), 301u);
  ASSERT_EQ(run_b.states.size(), run_a.states.size());
  ASSERT_EQ(run_a_again.states.size(), run_a.states.size());
  for (std::size_t k = 0; k < run_a.states.size(); ++k) {
    const StateVector xa = run_a.states[k].Stacked();
    const StateVector xb = run_b.states[k].Stacked();
    const StateVector xa2 = run_a_again.states[k].Stacked();
    ASSERT_EQ(xa.size(), 16);
    ASSERT_EQ(xb.size(), xa.size());
    ASSERT_EQ(xa2.size(), xa.size());
    ASSERT_EQ(std::memcmp(xa.data(), xb.data(), sizeof(double) * xa.size()), 0) << k;
    ASSERT_EQ(std::memcmp(xa.data(), xa2.data(), sizeof(double) * xa.size()), 0) << k;
  }
  EXPECT_EQ(a->statistics(), b->statistics());
  // Another trial's current moves the vehicle differently.
  EXPECT_GT(MaxPositionError(run_a.states, run_c.states), 1e-6);
}

TEST_P(EveryIntegratorTest, StatisticsAreCumulativeAndResetByReset) {
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  integrator->Reset(0.0, NontrivialState());
  PlantState s;
  for (int k = 1; k <= 20; ++k)
    ASSERT_TRUE(integrator->Advance(k * kSample, NontrivialInput(), &s).ok);
  const SolverStatistics after_20 = integrator->statistics();
  for (int k = 21; k <= 40; ++k)
    ASSERT_TRUE(integrator->Advance(k * kSample, NontrivialInput(), &s).ok);
  const SolverStatistics after_40 = integrator->statistics();
  EXPECT_EQ(after_20.advances, 20);
  EXPECT_EQ(after_40.advances, 40);
  EXPECT_GE(after_20.steps, 20);
  EXPECT_GT(after_40.steps, after_20.steps);
  EXPECT_GT(after_40.rhs_evaluations, after_20.rhs_evaluations);
  EXPECT_GE(after_40.rhs_evaluations, after_40.steps);
  if (GetParam().options.kind == IntegratorKind::kCvode) {
    const bool reinit = GetParam().options.cvode.zoh_strategy == ZohStrategy::kReinitEachSample;
    EXPECT_EQ(after_40.reinitializations, reinit ? 40 : 1);
  }
  integrator->Reset(0.0, NontrivialState());
  EXPECT_EQ(integrator->statistics().steps, 0);
  EXPECT_EQ(integrator->statistics().advances, 0);
  // A repeated first sample costs what it cost the first time.
  ASSERT_TRUE(integrator->Advance(kSample, NontrivialInput(), &s).ok);
  EXPECT_LE(integrator->statistics().steps, after_20.steps);
}

TEST_P(EveryIntegratorTest, NonFiniteInputIsAFailedAdvance) {
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  integrator->Reset(0.0, NontrivialState());
  PlantState s;
  DofVector tau = NontrivialInput();
  tau[2] = std::nan("");
  const AdvanceResult result = integrator->Advance(kSample, tau, &s);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("non-finite input"), std::string::npos) << result.reason;
  EXPECT_EQ(result.time_s, 0.0);
  // A failed integrator stays failed until Reset().
  EXPECT_FALSE(integrator->Advance(2 * kSample, NontrivialInput(), &s).ok);
  integrator->Reset(0.0, NontrivialState());
  EXPECT_TRUE(integrator->Advance(kSample, NontrivialInput(), &s).ok);
}

TEST_P(EveryIntegratorTest, NonFiniteStateIsAFailedAdvance) {
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  PlantState bad = NontrivialState();
  bad.zeta[0] = std::numeric_limits<double>::infinity();
  integrator->Reset(0.0, bad);
  PlantState s;
  const AdvanceResult result = integrator->Advance(kSample, NontrivialInput(), &s);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("non-finite state"), std::string::npos) << result.reason;
}

TEST_P(EveryIntegratorTest, HugeInputIsAFailedAdvanceNotACrash) {
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  integrator->Reset(0.0, NontrivialState());
  PlantState s;
  const DofVector tau = DofVector::Constant(8, 1e305);
  AdvanceResult result;
  for (int k = 1; k <= 100 && result.ok; ++k) result = integrator->Advance(k * kSample, tau, &s);
  EXPECT_FALSE(result.ok);
  EXPECT_FALSE(result.reason.empty());
  EXPECT_GE(result.time_s, 0.0);
  EXPECT_LE(result.time_s, 1.0);
}

TEST_P(EveryIntegratorTest, UnstableLoopIsAFailedAdvanceWithAReason) {
  // Gains for a 30 rad/s loop sampled at 10 Hz (w T = 3, beyond the sampled loop's stability
  // limit of about 2): the error grows by a large factor every sample until the state blows up.
  const PdLaw pd(PaperModel(), testing::SlowHelixStart().xi, 30.0);
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  const auto run =
      RunSampled(*integrator, testing::SlowHelixStart(), 100.0, 0.1,
                 [&](double t, const PlantState& s) { return pd(testing::SlowHelix(t), s); });
  EXPECT_FALSE(run.last.ok);
  EXPECT_FALSE(run.last.reason.empty());
  EXPECT_GE(run.states.size(), 2u);  // the first sample went through: it diverged later
  EXPECT_LT(run.last.time_s, 100.0);
  RecordProperty("reason", run.last.reason);
  RecordProperty("samples", static_cast<int>(run.states.size()));
}

TEST_P(EveryIntegratorTest, EulerSingularityIsAFailedAdvance) {
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  PlantState s0 = PlantState::Zero(8);
  s0.xi[4] = 0.5 * std::numbers::pi;  // pitch exactly 90 deg
  integrator->Reset(0.0, s0);
  PlantState s;
  const AdvanceResult result = integrator->Advance(kSample, DofVector::Zero(8), &s);
  EXPECT_FALSE(result.ok);
  EXPECT_FALSE(result.reason.empty());
}

TEST_P(EveryIntegratorTest, MisuseThrows) {
  auto integrator = MakePlantIntegrator(GetParam().options, PaperModel(), nullptr);
  PlantState s;
  EXPECT_THROW(integrator->Advance(kSample, DofVector::Zero(8), &s), std::logic_error);
  integrator->Reset(1.0, NontrivialState());
  EXPECT_THROW(integrator->Advance(0.5, DofVector::Zero(8), &s), std::logic_error);
  // t1 = time(): nothing to do.
  const AdvanceResult result = integrator->Advance(1.0, DofVector::Zero(8), &s);
  EXPECT_TRUE(result.ok);
  EXPECT_EQ(s.Stacked(), NontrivialState().Stacked());
  // A state or input sized for another arm is the caller's error, not a failed trial.
  EXPECT_THROW(integrator->Advance(2.0, DofVector::Zero(10), &s), std::invalid_argument);
  EXPECT_THROW(integrator->Reset(0.0, PlantState::Zero(10)), std::invalid_argument);
  PlantState mixed = NontrivialState();
  mixed.zeta = DofVector::Zero(7);
  EXPECT_THROW(integrator->Reset(0.0, mixed), std::invalid_argument);
}

// --- CVODE against a fine RK4 under a sampled-data input.

struct AccuracyCase;
class CvodeAgreesWithRk4Test : public ::testing::TestWithParam<AccuracyCase> {
 protected:
  // 20 s of the slow helix under the test-local PD at 100 Hz, in a Gauss-Markov current. RK4 at
  // 0.1 ms has a global error ~1e-13 m here (it changes by less than that from 0.2 ms).
  static void SetUpTestSuite() {
    current_ =
        new OceanCurrent(SomeCurrent(), 20.0, RandomStream(9, 0, RandomPurpose::kOceanCurrent));
    pd_ = new PdLaw(PaperModel(), testing::SlowHelixStart().xi, 1.0);
    Rk4Integrator rk4(PaperModel(), current_, Rk4Options{1e-4});
    reference_ =
        new testing::SampledRun(RunSampled(rk4, testing::SlowHelixStart(), 20.0, kSample, Law));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete pd_;
    delete current_;
  }
  static DofVector Law(double t, const PlantState& s) { return (*pd_)(testing::SlowHelix(t), s); }

  static inline OceanCurrent* current_ = nullptr;
  static inline PdLaw* pd_ = nullptr;
  static inline testing::SampledRun* reference_ = nullptr;
};

// The default strategy (re-initialising at every sample) at rtol 1e-10 must meet 1e-7 m. With a
// stop time the input's jump sits inside CVODE's step history and its error estimate misjudges
// the steps that follow: even at rtol 1e-11 it misses the reference by up to ~3e-7 m here
// (docs/integrators.md has the sweep), so that strategy is only held to 1e-6 m.
struct AccuracyCase {
  const char* name;
  IntegratorOptions options;
  double bound_m;
};
void PrintTo(const AccuracyCase& c, std::ostream* os) { *os << c.name; }
const AccuracyCase kCvodeCases[] = {
    {"AdamsReinit", CvodeCase(CvodeMethod::kAdams, ZohStrategy::kReinitEachSample), 1e-7},
    {"BdfReinit", CvodeCase(CvodeMethod::kBdf, ZohStrategy::kReinitEachSample), 1e-7},
    {"AdamsStopTime", CvodeCase(CvodeMethod::kAdams, ZohStrategy::kStopTime, 1e-11, 1e-13), 1e-6},
    {"BdfStopTime", CvodeCase(CvodeMethod::kBdf, ZohStrategy::kStopTime, 1e-11, 1e-13), 1e-6},
};
INSTANTIATE_TEST_SUITE_P(Cvode, CvodeAgreesWithRk4Test, ::testing::ValuesIn(kCvodeCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_P(CvodeAgreesWithRk4Test, PositionAgreesAfter20Seconds) {
  ASSERT_TRUE(reference_->last.ok) << reference_->last.reason;
  ASSERT_EQ(reference_->states.size(), 2001u);
  auto cvode = MakePlantIntegrator(GetParam().options, PaperModel(), current_);
  const auto run = RunSampled(*cvode, testing::SlowHelixStart(), 20.0, kSample, Law);
  ASSERT_TRUE(run.last.ok) << run.last.reason;
  ASSERT_EQ(run.states.size(), reference_->states.size());
  // The loop did real work: the vehicle travelled along the helix.
  EXPECT_GT((run.states.back().xi.head<3>() - run.states.front().xi.head<3>()).norm(), 2.0);
  const double final_error =
      (run.states.back().xi.head<3>() - reference_->states.back().xi.head<3>()).norm();
  EXPECT_LT(final_error, GetParam().bound_m);
  EXPECT_LT(MaxPositionError(run.states, reference_->states), GetParam().bound_m);
  std::ostringstream error_text;
  error_text << final_error;
  RecordProperty("final_position_error_m", error_text.str());
}

// Re-initialised at every sample, CVODE starts each sample (after the first) from the first step
// it accepted after the previous re-initialisation (CVodeSetInitStep) instead of its own
// estimate (cvHin). The error must still follow the tolerance: over 20 s of the PD loop in a
// current, the largest position error against RK4 at 0.1 ms stays below kMetresPerRtol rtol
// (measured: Adams 5.3e-8, 6.1e-9, 1.5e-10 m and BDF 1.0e-6, 8.7e-9, 1.3e-9 m at rtol 1e-7, 1e-9,
// 1e-10; atol = 1e-2 rtol).
TEST(CvodeRestartTest, ErrorFollowsTheToleranceFromTheReusedFirstStep) {
  constexpr double kMetresPerRtol = 30.0;  // [m]
  const OceanCurrent current(SomeCurrent(), 20.0, RandomStream(9, 0, RandomPurpose::kOceanCurrent));
  const PdLaw pd(PaperModel(), testing::SlowHelixStart().xi, 1.0);
  const auto law = [&pd](double t, const PlantState& s) { return pd(testing::SlowHelix(t), s); };
  Rk4Integrator rk4(PaperModel(), &current, Rk4Options{1e-4});
  const auto reference = RunSampled(rk4, testing::SlowHelixStart(), 20.0, kSample, law);
  ASSERT_TRUE(reference.last.ok) << reference.last.reason;
  for (const CvodeMethod method : {CvodeMethod::kAdams, CvodeMethod::kBdf}) {
    for (const double rtol : {1e-7, 1e-9, 1e-10}) {
      SCOPED_TRACE(::testing::Message()
                   << (method == CvodeMethod::kAdams ? "adams" : "bdf") << " rtol " << rtol);
      CvodeIntegrator cvode(PaperModel(), &current,
                            Cvode(method, ZohStrategy::kReinitEachSample, rtol, 1e-2 * rtol));
      const auto run = RunSampled(cvode, testing::SlowHelixStart(), 20.0, kSample, law);
      ASSERT_TRUE(run.last.ok) << run.last.reason;
      const double error = MaxPositionError(run.states, reference.states);
      EXPECT_LT(error, kMetresPerRtol * rtol);
    }
  }
}

// --- Options.

TEST(IntegratorOptionsTest, JsonRoundTripsAndDefaults) {
  IntegratorOptions o;
  o.kind = IntegratorKind::kRk4;
  o.rk4.max_substep_s = 5e-4;
  o.cvode.method = CvodeMethod::kBdf;
  o.cvode.zoh_strategy = ZohStrategy::kStopTime;
  o.cvode.max_steps = 1234;
  const nlohmann::json j = o;
  EXPECT_EQ(j.at("kind"), "rk4");
  EXPECT_EQ(j.at("cvode").at("zoh_strategy"), "stop_time");
  EXPECT_EQ(j.get<IntegratorOptions>(), o);
  EXPECT_EQ(nlohmann::json::object().get<IntegratorOptions>(), IntegratorOptions{});
}

std::string OptionsError(const std::string& text) {
  try {
    ParseIntegratorOptions(nlohmann::json::parse(text), "study.json", "/integrator");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(IntegratorOptionsTest, RejectsBadInputNamingPathValueAndBound) {
  // {input, the whole message}
  const std::pair<const char*, const char*> kCases[] = {
      {R"({"cvode": {"relative_tolerance": 0}})",
       "study.json: /integrator/cvode/relative_tolerance: 0: expected a finite number in "
       "[1e-15, 0.1] [-]"},
      {R"({"cvode": {"absolute_tolerance": "tight"}})",
       "study.json: /integrator/cvode/absolute_tolerance: \"tight\": expected a finite "
       "number > 0 [m | rad | m/s | rad/s]"},
      {R"({"cvode": {"max_step_s": -0.5}})",
       "study.json: /integrator/cvode/max_step_s: -0.5: expected a finite number >= 0 [s]"},
      {R"({"kind": "euler"})",
       "study.json: /integrator/kind: \"euler\": expected one of: cvode, rk4"},
      {R"({"cvode": {"method": 1}})",
       "study.json: /integrator/cvode/method: 1: expected one of: adams, bdf"},
      {R"({"cvode": {"jacobian": "exact"}})",
       "study.json: /integrator/cvode/jacobian: \"exact\": expected one of: structured, "
       "internal_difference_quotient"},
      {R"({"cvode": {"max_steps": 1.5}})",
       "study.json: /integrator/cvode/max_steps: 1.5: expected an integer >= 1"},
      {R"({"cvode": {"max_steps": 0}})",
       "study.json: /integrator/cvode/max_steps: 0: expected an integer >= 1"},
      {R"({"rk4": {"max_substep_s": -1}})",
       "study.json: /integrator/rk4/max_substep_s: -1: expected a finite number > 0 [s]"},
      {R"({"rk4": 5e-3})", "study.json: /integrator/rk4: 0.005: expected an object"},
      {R"({"cvode": {"rtol": 1e-6}})",
       "study.json: /integrator/cvode/rtol: 1e-06: expected one of the keys: method, "
       "iteration, relative_tolerance, absolute_tolerance, max_steps, max_step_s, "
       "zoh_strategy, jacobian"},
      {R"({"step": 1})",
       "study.json: /integrator/step: 1: expected one of the keys: kind, cvode, rk4"},
      {R"({"rk4": {"substep": 1}})",
       "study.json: /integrator/rk4/substep: 1: expected one of the keys: max_substep_s"},
  };
  for (const auto& [input, message] : kCases) EXPECT_EQ(OptionsError(input), message) << input;
  EXPECT_THROW(CvodeIntegrator(PaperModel(), nullptr,
                               Cvode(CvodeMethod::kBdf, ZohStrategy::kStopTime, 1e-8, -1.0)),
               InputError);
}

std::string ValidationError(const IntegratorOptions& options) {
  try {
    ValidateIntegratorOptions(options, "integrator options", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(IntegratorOptionsTest, ValuesBuiltInCodeMeetTheFileBounds) {
  IntegratorOptions o;
  EXPECT_EQ(ValidationError(o), "no error");
  o.cvode.max_steps = 0;
  EXPECT_EQ(ValidationError(o),
            "integrator options: /cvode/max_steps: 0: expected an integer >= 1");
  o = IntegratorOptions{};
  o.cvode.relative_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidationError(o),
            "integrator options: /cvode/relative_tolerance: nan: expected a finite number in "
            "[1e-15, 0.1] [-]");
  o = IntegratorOptions{};
  o.rk4.max_substep_s = 0.0;
  EXPECT_EQ(ValidationError(o),
            "integrator options: /rk4/max_substep_s: 0: expected a finite number > 0 [s]");
}

// The echo in result tables: every key, enumerations by name, max_steps as an integer. The
// tolerances are the work-precision choice of docs/integrators.md section 4 (1e-10 / 1e-12 since
// the restart step; 1e-9 / 1e-11 before).
TEST(IntegratorOptionsTest, DefaultsWriteTheSameJsonAsEver) {
  EXPECT_EQ(nlohmann::json(IntegratorOptions{}).dump(),
            R"({"cvode":{"absolute_tolerance":1e-12,"iteration":"default",)"
            R"("jacobian":"structured","max_step_s":0.0,"max_steps":20000,"method":"adams",)"
            R"("relative_tolerance":1e-10,"zoh_strategy":"reinit_each_sample"},"kind":"cvode",)"
            R"("rk4":{"max_substep_s":0.005}})");
}

}  // namespace
}  // namespace integrators_test
}  // namespace uvms
