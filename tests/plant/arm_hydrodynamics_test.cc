// The links' strip model (issue 13, part 1) against closed forms: the drag torque and added
// inertia of a link rotating about its joint, the reviewer's estimates for the paper's link 2,
// energy (conserved with added mass only, dissipated by the strips' drag), inverse/forward
// consistency and the mass matrix with strips, and the switch off leaving every result bit for
// bit as it was.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <random>
#include <utility>

#include "plant/kinematics.h"
#include "plant/model_parameters.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace arm_hydrodynamics_test {
namespace {

constexpr double kPi = std::numbers::pi;

// The paper's model with the strips switched on.
ModelParameters StripParametersOn() {
  ModelParameters p = testing::PaperParameters();
  p.arm_hydrodynamics = true;
  return p;
}

const StripParameters& Link2Strip(const ModelParameters& p) { return *p.links[1].strip; }

double AddedMassPerLength(const ModelParameters& p, const StripParameters& s) {
  return s.added_mass_coefficient * p.water_density_kgpm3 * kPi * s.diameter_m * s.diameter_m / 4.0;
}

// Link 2 rotating at omega about joint 2, the vehicle and joint 1 at rest, in still water: the
// strip from r0 to r0 + L along link 2's z, which is perpendicular to joint 2's axis (y), moves
// across itself at omega r. Drag torque = int 1/2 rho C_d D (omega r)^2 r dr and added inertia =
// m_a int r^2 dr, both exact with 2 Gauss points or more (cubic and quadratic integrands).
TEST(ArmHydrodynamicsTest, RotatingLinkMatchesTheAnalyticStripIntegrals) {
  for (const auto& [r0, points] :
       {std::pair{0.0, 4}, std::pair{0.05, 4}, std::pair{0.05, 2}, std::pair{0.05, 16}}) {
    SCOPED_TRACE(::testing::Message() << "r0 = " << r0 << " m, " << points << " Gauss points");
    ModelParameters p = StripParametersOn();
    p.links[1].strip->start_m = Vector3(0.0, 0.0, r0);
    p.links[1].strip->gauss_points = points;
    const UvmsModel with(p);
    p.arm_hydrodynamics = false;
    const UvmsModel without(p);
    const StripParameters& s = Link2Strip(p);
    const double rho = p.water_density_kgpm3, D = s.diameter_m, L = s.length_m;
    const double r1 = r0 + L;

    std::mt19937_64 rng(13);
    for (int k = 0; k < 5; ++k) {
      DofVector xi = testing::RandomXi(rng, 2);
      DofVector zeta = DofVector::Zero(8);
      const double omega = k % 2 == 0 ? 1.3 : -0.7;  // [rad/s]
      zeta[7] = omega;
      const double expected_torque = 0.5 * rho * s.drag_coefficient * D * omega * std::abs(omega) *
                                     (std::pow(r1, 4) - std::pow(r0, 4)) / 4.0;
      const DynamicsTerms terms = with.BiasTerms(xi, zeta);
      EXPECT_LE(std::abs(terms.drag[7] - expected_torque), 1e-12 * std::abs(expected_torque))
          << terms.drag[7] << " vs " << expected_torque;
      // The joint row of the bias carries it too, beside the rigid and added-mass terms, which
      // vanish for a rotation about a fixed axis through the frame origin, and the restoring
      // part, which the switch does not change.
      const DofVector bias = with.Bias(xi, zeta);
      const DofVector rigid_bias = without.Bias(xi, zeta);
      EXPECT_LE(std::abs(bias[7] - rigid_bias[7] - expected_torque),
                1e-12 * std::max(std::abs(expected_torque), std::abs(rigid_bias[7])));

      const double expected_inertia =
          AddedMassPerLength(p, s) * (std::pow(r1, 3) - std::pow(r0, 3)) / 3.0;
      const double added = with.MassMatrix(xi)(7, 7) - without.MassMatrix(xi)(7, 7);
      EXPECT_LE(std::abs(added - expected_inertia), 1e-12 * expected_inertia)
          << added << " vs " << expected_inertia;
    }
  }
}

// The estimates for link 2 (about 4 N of cross-flow drag at 0.5 m/s, 0.7 N m at joint 2,
// about 2.5 kg of added mass raising M77 by about 32 %), computed by the plant and by hand from
// the file's D, L, C_d, C_a. Only link 2's strip is kept, so that the differences to the model
// without strips are link 2's alone. At xi = 0 link 2 lies along x of V; a current of 0.5 m/s
// along z of E crosses it and pushes it about joint 2's axis (y of link 2 = y of V).
TEST(ArmHydrodynamicsTest, ReviewersEstimatesForLink2) {
  ModelParameters p = StripParametersOn();
  p.links[0].strip.reset();
  const UvmsModel with(p);
  p.arm_hydrodynamics = false;
  const UvmsModel without(p);
  const StripParameters& s = Link2Strip(p);
  const double rho = p.water_density_kgpm3, D = s.diameter_m, L = s.length_m, U = 0.5;

  const DofVector xi = DofVector::Zero(8), zeta = DofVector::Zero(8);
  CurrentSample current;
  current.velocity_E = Vector3(0.0, 0.0, U);
  const DofVector drag =
      with.BiasTerms(xi, zeta, current).drag - without.BiasTerms(xi, zeta, current).drag;
  const double force_by_hand = 0.5 * rho * s.drag_coefficient * D * U * U * L;
  const double torque_by_hand = force_by_hand * L / 2.0;  // uniform load on [0, L]
  const double force = drag.head<3>().norm();
  // The link resists the flow: the force that balances it points upstream (-z), the moment
  // about joint 2 follows from r x f with r along +x of V.
  EXPECT_LE(std::abs(drag[2] + force_by_hand), 1e-12 * force_by_hand) << drag.transpose();
  EXPECT_LE(std::abs(std::abs(drag[7]) - torque_by_hand), 1e-12 * torque_by_hand);

  const DofMatrix M_with = with.MassMatrix(xi), M_without = without.MassMatrix(xi);
  const double added_by_hand = AddedMassPerLength(p, s) * L;
  const double added_heave = M_with(2, 2) - M_without(2, 2);
  EXPECT_LE(std::abs(added_heave - added_by_hand), 1e-12 * M_with(2, 2));
  // Along the link (surge at xi = 0) there is none.
  EXPECT_EQ(M_with(0, 0), M_without(0, 0));
  const double m77_rise = (M_with(7, 7) - M_without(7, 7)) / M_without(7, 7);
  const double m77_by_hand = AddedMassPerLength(p, s) * L * L * L / 3.0 / M_without(7, 7);
  EXPECT_LE(std::abs(m77_rise - m77_by_hand), 1e-12);

  std::cout << "link 2 (D = " << D << " m, L = " << L << " m, C_d = " << s.drag_coefficient
            << ", C_a = " << s.added_mass_coefficient << ", rho = " << rho << " kg/m^3):\n"
            << "  cross-flow drag at 0.5 m/s: " << force << " N (hand " << force_by_hand << ")\n"
            << "  torque at joint 2: " << std::abs(drag[7]) << " N m (hand " << torque_by_hand
            << ")\n"
            << "  added mass: " << added_heave << " kg (hand " << added_by_hand << ")\n"
            << "  M77: " << M_without(7, 7) << " -> " << M_with(7, 7) << " kg m^2, +"
            << 100.0 * m77_rise << " % (hand " << 100.0 * m77_by_hand << " %)\n"
            << "  link 2 in water: weight - buoyancy = "
            << (1.0 - p.links[1].buoyancy_fraction) * p.links[1].mass_kg * p.gravity_mps2 << " N\n";
  RecordProperty("link2_drag_N", testing::Scientific(force));
  RecordProperty("link2_joint2_torque_Nm", testing::Scientific(std::abs(drag[7])));
  RecordProperty("link2_added_mass_kg", testing::Scientific(added_heave));
  RecordProperty("m77_rise_percent", testing::Scientific(100.0 * m77_rise));
}

// A passive initial state: the paper's resting pose with random velocities of a working UVMS.
PlantState RandomState(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  PlantState s = PlantState::Zero(8);
  s.xi = testing::RandomXi(rng, 2);
  s.xi[4] = 0.3 * s.xi[4];  // pitch within 0.36 rad: far from the Euler singularity
  s.zeta = testing::RandomZeta(rng, 2);
  return s;
}

constexpr double kDuration = 10.0;  // [s]
constexpr double kStep = 5e-4;      // [s], RK4

// With the added mass of the strips and no drag anywhere, energy is conserved (to RK4's error).
TEST(ArmHydrodynamicsTest, EnergyConservedWithStripAddedMassAndNoDrag) {
  ModelParameters p = testing::WithoutDrag(StripParametersOn());
  for (BodyParameters& link : p.links) {
    link.strip->drag_coefficient = 0.0;
    link.strip->axial_drag_coefficient = 0.0;
  }
  const UvmsModel model(p);
  for (const std::uint64_t seed : {31u, 32u, 33u}) {
    PlantState s = RandomState(seed);
    const double e0 = testing::TotalEnergy(model, s);
    const double scale = std::max(std::abs(e0), model.KineticEnergy(s.xi, s.zeta));
    double max_drift = 0.0;
    for (int k = 0; k < static_cast<int>(kDuration / kStep); ++k) {
      s = testing::Rk4Step(model, s, DofVector::Zero(8), kStep);
      max_drift = std::max(max_drift, std::abs(testing::TotalEnergy(model, s) - e0));
    }
    // As dynamics_test's conservation bound: 1e-8 of the energy over the run.
    EXPECT_LE(max_drift / scale, 1e-8) << "seed " << seed;
    RecordProperty("max_relative_drift_" + std::to_string(seed),
                   testing::Scientific(max_drift / scale));
  }
}

// With the strips' drag (and the vehicle's), energy never rises and falls by the drag's work.
TEST(ArmHydrodynamicsTest, EnergyDissipatedByStripDrag) {
  const UvmsModel model(StripParametersOn());
  for (const std::uint64_t seed : {31u, 32u, 33u}) {
    PlantState s = RandomState(seed);
    const double e0 = testing::TotalEnergy(model, s);
    const double scale = std::max(std::abs(e0), model.KineticEnergy(s.xi, s.zeta));
    double e_previous = e0, dissipated = 0.0, max_increase = 0.0;
    for (int k = 0; k < static_cast<int>(kDuration / kStep); ++k) {
      s = testing::Rk4Step(model, s, DofVector::Zero(8), kStep, {}, &dissipated);
      const double e = testing::TotalEnergy(model, s);
      max_increase = std::max(max_increase, e - e_previous);
      e_previous = e;
    }
    // Per step: rounding of E and RK4's local error, as in dynamics_test.
    EXPECT_LE(max_increase, 1e-12 * scale) << "seed " << seed;
    EXPECT_LE(std::abs(e_previous + dissipated - e0), 1e-8 * scale) << "seed " << seed;
    EXPECT_GT(dissipated, 1e-3 * scale) << "seed " << seed;
  }
}

// The strips' drag alone (the vehicle's switched off) dissipates at every random state.
TEST(ArmHydrodynamicsTest, StripDragPowerIsNonNegativeAndNonZero) {
  ModelParameters p = StripParametersOn();
  p.quadratic_drag.setZero();
  p.linear_drag.setZero();
  const UvmsModel model(p);
  std::mt19937_64 rng(34);
  for (int k = 0; k < 200; ++k) {
    const DofVector xi = testing::RandomXi(rng, 2), zeta = testing::RandomZeta(rng, 2);
    const double power = zeta.dot(model.BiasTerms(xi, zeta).drag);  // [W]
    EXPECT_GT(power, 0.0);
  }
}

// Inverse and forward dynamics agree with strips and Froude-Krylov on, in a current; M is
// symmetric positive definite and each column is inverse dynamics at a unit acceleration minus
// the bias; the bias splits into its parts.
class StripConsistencyTest : public ::testing::TestWithParam<testing::NamedModel> {};

ModelParameters WithStrips(ModelParameters p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (BodyParameters& link : p.links) {
    if (link.strip.has_value()) continue;
    StripParameters s;
    s.diameter_m = testing::RandomUniform(rng, 0.03, 0.12);
    s.length_m = testing::RandomUniform(rng, 0.05, 0.4);
    s.start_m = testing::RandomVector(rng, Vector3::Constant(0.1));
    s.axis = testing::RandomUnitVector(rng);
    s.drag_coefficient = 1.2;
    s.axial_drag_coefficient = 0.008;
    s.added_mass_coefficient = 1.0;
    s.gauss_points = 1 + static_cast<int>(rng() % kMaxGaussPoints);
    link.strip = s;
  }
  p.arm_hydrodynamics = true;
  p.froude_krylov = true;
  return p;
}

// The random chains with hydrodynamics (the rigid ones would turn the switches off).
std::vector<testing::NamedModel> HydrodynamicChains() {
  std::vector<testing::NamedModel> models;
  for (const testing::NamedModel& m : testing::ChainModels({1, 2, 4, kMaxJoints})) {
    if (!m.parameters.rigid) models.push_back(m);
  }
  return models;
}

TEST_P(StripConsistencyTest, InverseForwardMassMatrixAndTerms) {
  const UvmsModel model(WithStrips(GetParam().parameters, 41));
  const int n = model.num_joints();
  for (const testing::Sample& x : testing::RandomSamples(42, 50, n)) {
    const DofVector tau = model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, x.current);
    const DofVector zeta_dot = model.ForwardDynamics(x.xi, x.zeta, tau, x.current);
    EXPECT_LE(testing::ScaledError(zeta_dot, x.zeta_dot), 1e-10);

    const DofMatrix M = model.MassMatrix(x.xi);
    EXPECT_EQ(M, M.transpose());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
    const DofVector bias = model.Bias(x.xi, x.zeta, x.current);
    for (int k = 0; k < model.num_dof(); ++k) {
      const DofVector unit = DofVector::Unit(model.num_dof(), k);
      const DofVector column = model.InverseDynamics(x.xi, x.zeta, unit, x.current) - bias;
      EXPECT_LE(testing::ScaledError(column, DofVector(M.col(k))), 1e-11) << "column " << k;
    }
    const DynamicsTerms terms = model.BiasTerms(x.xi, x.zeta, x.current);
    EXPECT_LE(
        testing::ScaledError(DofVector(terms.inertial_bias + terms.drag + terms.restoring), bias),
        1e-12);
    // The restoring part is the still-water g(xi), unchanged by the switches.
    EXPECT_EQ(terms.restoring, model.Restoring(x.xi));
  }
}

// With zero added-mass coefficients, the general 6x6 composites give the mass matrix of the
// (m, c, I_c) composites.
TEST_P(StripConsistencyTest, SpatialCompositesMatchTheRigidOnes) {
  ModelParameters p = WithStrips(GetParam().parameters, 43);
  for (BodyParameters& link : p.links) link.strip->added_mass_coefficient = 0.0;
  const UvmsModel spatial(p);
  p.arm_hydrodynamics = false;
  const UvmsModel rigid(p);
  std::mt19937_64 rng(44);
  for (int k = 0; k < 50; ++k) {
    const DofVector xi = testing::RandomXi(rng, spatial.num_joints());
    EXPECT_LE(testing::ScaledError(spatial.MassMatrix(xi), rigid.MassMatrix(xi)), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, StripConsistencyTest, ::testing::ValuesIn(HydrodynamicChains()),
                         testing::NamedModelName);

// The switches off, a file with strips computes bit for bit what the same file without them
// does.
TEST(ArmHydrodynamicsTest, SwitchesOffLeaveEveryResultBitForBit) {
  const ModelParameters with_strips = testing::PaperParameters();
  ASSERT_TRUE(with_strips.links[1].strip.has_value());
  ModelParameters stripped = with_strips;
  for (BodyParameters& link : stripped.links) link.strip.reset();
  const UvmsModel a(with_strips), b(stripped);
  for (const testing::Sample& x : testing::RandomSamples(45, 50, 2)) {
    EXPECT_EQ(a.MassMatrix(x.xi), b.MassMatrix(x.xi));
    EXPECT_EQ(a.Bias(x.xi, x.zeta, x.current), b.Bias(x.xi, x.zeta, x.current));
    const DofVector tau = DofVector::Constant(8, 1.5);
    EXPECT_EQ(a.ForwardDynamics(x.xi, x.zeta, tau, x.current),
              b.ForwardDynamics(x.xi, x.zeta, tau, x.current));
    EXPECT_EQ(a.BiasTerms(x.xi, x.zeta, x.current).drag, b.BiasTerms(x.xi, x.zeta, x.current).drag);
    EXPECT_EQ(a.KineticEnergy(x.xi, x.zeta, x.current), b.KineticEnergy(x.xi, x.zeta, x.current));
  }
}

// A flow field for the allocation check: a velocity and an acceleration linear in position.
class LinearField final : public FlowField {
 public:
  void AddAt(double t, const Vector3& p_E, Vector3* velocity_E,
             Vector3* acceleration_E) const override {
    *velocity_E += 0.01 * p_E;
    *acceleration_E += 0.02 * (1.0 + t) * p_E;
  }
};

// The per-step calls allocate nothing with strips, Froude-Krylov and a flow field, on the
// paper's model and the longest random arm.
TEST(ArmHydrodynamicsTest, DynamicsCallsWithStripsAndFroudeKrylovAllocateNothing) {
  const LinearField field;
  for (ModelParameters p :
       {StripParametersOn(),
        WithStrips(testing::ChainParameters(kMaxJoints, testing::kChainSeed), 46)}) {
    p.froude_krylov = true;
    const UvmsModel model(p);
    testing::Sample x = testing::RandomSamples(47, 1, model.num_joints())[0];
    x.current.field = &field;
    x.current.time_s = 0.5;
    const DofVector tau = DofVector::Constant(model.num_dof(), 5.0);
    double checksum = 0.0;
    std::size_t allocations = 0;
    {
      testing::NoAllocationScope scope;
      checksum += model.ForwardDynamics(x.xi, x.zeta, tau, x.current).sum();
      checksum += model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, x.current).sum();
      checksum += model.MassMatrix(x.xi).sum();
      const DynamicsTerms t = model.BiasTerms(x.xi, x.zeta, x.current);
      checksum += (t.inertial_bias + t.drag + t.restoring).sum();
      checksum += model.KineticEnergy(x.xi, x.zeta, x.current);
      allocations = scope.Allocations();
    }
    EXPECT_EQ(allocations, 0u);
    EXPECT_TRUE(std::isfinite(checksum));
  }
}

// Every shipped model builds with both switches on and gives a positive-definite M and a
// consistent forward dynamics.
TEST(ArmHydrodynamicsTest, ShippedModelsWithStripsAreConsistent) {
  for (const char* file : {"paper_uvms.json", "bluerov2_alpha5.json"}) {
    SCOPED_TRACE(file);
    ModelParameters p = LoadModelParameters(
        (std::filesystem::path(DefaultModelPath()).parent_path() / file).string());
    p.arm_hydrodynamics = true;
    p.froude_krylov = true;
    const UvmsModel model(p);
    for (const testing::Sample& x : testing::RandomSamples(48, 20, model.num_joints())) {
      const DofVector tau = model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, x.current);
      EXPECT_LE(
          testing::ScaledError(model.ForwardDynamics(x.xi, x.zeta, tau, x.current), x.zeta_dot),
          1e-10);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(model.MassMatrix(x.xi))
                    .eigenvalues()
                    .minCoeff(),
                0.0);
    }
  }
}

// A flow field that is the same everywhere: the vehicle, the strips and Froude-Krylov must see
// it exactly as the same uniform current (the field is sampled at V, at each strip's centre and
// at each CoB, and added to the uniform part).
class ConstantField final : public FlowField {
 public:
  ConstantField(const Vector3& v, const Vector3& a) : v_(v), a_(a) {}
  void AddAt(double, const Vector3&, Vector3* velocity_E, Vector3* acceleration_E) const override {
    *velocity_E += v_;
    *acceleration_E += a_;
  }

 private:
  Vector3 v_, a_;
};

TEST(ArmHydrodynamicsTest, AConstantFieldActsAsTheSameUniformCurrent) {
  ModelParameters p = StripParametersOn();
  p.froude_krylov = true;
  const UvmsModel model(p);
  for (const testing::Sample& x : testing::RandomSamples(49, 50, 2)) {
    const Vector3 extra_v(0.1, -0.2, 0.05), extra_a(-0.03, 0.02, 0.01);
    const ConstantField field(extra_v, extra_a);
    CurrentSample with_field = x.current;
    with_field.field = &field;
    CurrentSample uniform = x.current;
    uniform.velocity_E += extra_v;
    uniform.acceleration_E += extra_a;
    EXPECT_EQ(model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, with_field),
              model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, uniform));
    EXPECT_EQ(model.KineticEnergy(x.xi, x.zeta, with_field),
              model.KineticEnergy(x.xi, x.zeta, uniform));
    EXPECT_NE(model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, with_field),
              model.InverseDynamics(x.xi, x.zeta, x.zeta_dot, x.current));
  }
}

// The rigid switch turns both hydrodynamic switches off.
TEST(ArmHydrodynamicsTest, RigidSwitchTurnsStripsAndFroudeKrylovOff) {
  ModelParameters p = StripParametersOn();
  p.froude_krylov = true;
  p.rigid = true;
  const ModelParameters applied = ApplyRigidSwitch(p);
  EXPECT_FALSE(applied.arm_hydrodynamics);
  EXPECT_FALSE(applied.froude_krylov);
}

}  // namespace
}  // namespace arm_hydrodynamics_test
}  // namespace uvms
