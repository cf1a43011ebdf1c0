// The matched-disturbance bound d = J Mhat^-1 (tau_true - tau_nominal) and the noise level of s
// (studies/bounds.h): hand-worked cases, Fossen's current terms, a finite-difference check of the
// sigma_s linearisation, the study-level wiring and determinism.
#include "studies/scaleout/disturbance_trials.h"
#include "studies/simulation/bounds.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "plant/kinematics.h"
#include "plant/random.h"
#include "studies/simulation/trial.h"

namespace uvms {
namespace bounds_test {
namespace {

const ModelParameters& Paper() {
  static const ModelParameters p = LoadModelParameters(DefaultModelPath());
  return p;
}

constexpr int kPaperDofs = 8;  ///< 6 + 2: the paper's vehicle and 2-joint arm

/// A per-DOF vector of the paper's model: entries x y z phi theta psi q1 q2.
DofVector Dofs(double x, double y, double z, double phi, double theta, double psi, double q1,
               double q2) {
  DofVector v(kPaperDofs);
  v << x, y, z, phi, theta, psi, q1, q2;
  return v;
}

/// At rest at zero attitude with the paper's joint angles (10, 20) deg.
Reference RestingReference() {
  Reference point = Reference::Zero(kPaperDofs);
  point.xi_d << 0, 0, 0, 0, 0, 0, 10 * std::numbers::pi / 180, 20 * std::numbers::pi / 180;
  return point;
}

/// |a - b| <= tolerance |b| in the Euclidean norm.
::testing::AssertionResult RelativelyNear(const DofVector& a, const DofVector& b,
                                          double tolerance) {
  const double error = (a - b).norm();
  if (error <= tolerance * b.norm()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "|a - b| = " << error << " > " << tolerance << " |b| = " << tolerance * b.norm()
         << "\na = " << a.transpose() << "\nb = " << b.transpose();
}

// Worked by hand: a pure surge acceleration a at zero attitude. Only the vehicle's mass differs
// (mhat = 0.85 m), so every other term of the inverse dynamics is the same in both models and
// cancels, drag and added mass included, and the vehicle stays neutrally buoyant in both
// (buoyancy = weight): tau_true - tau_nominal = (m - mhat) a e_x. With J = I,
// d = Mhat^-1 e_x (m - mhat) a, in particular d_x = (m - mhat) a [Mhat^-1]_xx.
TEST(BoundsTest, VehicleMassMismatchOnASurgeAccelerationByHand) {
  ModelParameters nominal_parameters = Paper();
  nominal_parameters.vehicle.mass_kg *= 0.85;
  const UvmsModel plant(Paper()), nominal(nominal_parameters);
  const double dm = Paper().vehicle.mass_kg - nominal_parameters.vehicle.mass_kg;
  const double a = 0.3;  // [m/s^2]
  for (const double u : {0.0, 0.5}) {
    Reference point = RestingReference();
    point.xi_d_dot[0] = u;  // surge drag is then the same in both models
    point.xi_d_ddot[0] = a;
    const DofVector d = MatchedDisturbance(plant, nominal, point, {});
    const DofMatrix Mhat_inverse = nominal.MassMatrix(point.xi_d).inverse();
    const DofVector expected = Mhat_inverse.col(0) * dm * a;
    EXPECT_TRUE(RelativelyNear(d, expected, 1e-12)) << "u = " << u;
    EXPECT_NEAR(d[0], dm * a * Mhat_inverse(0, 0), 1e-12 * std::abs(d[0])) << "u = " << u;
    // The surge error is of the order of the mass error over the surge inertia (vehicle, added
    // mass and arm): d_x ~ dm a / M_xx, within the arm's coupling.
    EXPECT_GT(d[0], 0.9 * dm * a / nominal.MassMatrix(point.xi_d)(0, 0));
  }
}

// With the rigid switch (no added mass, drag or buoyancy) the weight differs too. Restoring
// forces sit on the left of M zeta_dot + ... + g(xi) = tau with g_z = -(W - B) cos(theta) cos(phi)
// (Fossen 2011, sec. 4.1): holding a heavier vehicle takes more upward (-z) thrust, so at zero
// attitude tau_true - tau_nominal = (m - mhat) [a, 0, -g, 0, ...].
TEST(BoundsTest, RigidVehicleMassMismatchAddsTheWeight) {
  ModelParameters true_parameters = Paper();
  true_parameters.rigid = true;
  true_parameters = ApplyRigidSwitch(true_parameters);
  ModelParameters nominal_parameters = true_parameters;
  nominal_parameters.vehicle.mass_kg *= 1.1;
  const UvmsModel plant(true_parameters), nominal(nominal_parameters);
  const double dm = true_parameters.vehicle.mass_kg - nominal_parameters.vehicle.mass_kg;
  const double a = -0.2, g = true_parameters.gravity_mps2;
  Reference point = RestingReference();
  point.xi_d_dot[0] = 0.4;
  point.xi_d_ddot[0] = a;
  DofVector dtau = DofVector::Zero(kPaperDofs);
  dtau[0] = dm * a;
  dtau[2] = -dm * g;
  const DofVector expected = nominal.MassMatrix(point.xi_d).inverse() * dtau;
  EXPECT_TRUE(RelativelyNear(MatchedDisturbance(plant, nominal, point, {}), expected, 1e-12));
}

// At a yawed attitude the body-frame error is rotated back into E: with psi = 30 deg the
// surge-direction force (m - mhat) R^T a_E gives d = J Mhat^-1 that.
TEST(BoundsTest, YawMapsTheBodyFrameErrorIntoTheEarthFrame) {
  ModelParameters nominal_parameters = Paper();
  nominal_parameters.vehicle.mass_kg *= 1.2;
  const UvmsModel plant(Paper()), nominal(nominal_parameters);
  const double dm = Paper().vehicle.mass_kg - nominal_parameters.vehicle.mass_kg;
  Reference point = RestingReference();
  point.xi_d[5] = std::numbers::pi / 6;
  point.xi_d_ddot[0] = 0.25;
  const Matrix3 R = RotationZyx(0, 0, point.xi_d[5]);
  DofVector dtau = DofVector::Zero(kPaperDofs);
  dtau.head<3>() = dm * R.transpose() * point.xi_d_ddot.head<3>();
  const DofVector expected =
      KinematicJacobian(point.xi_d) * nominal.MassMatrix(point.xi_d).inverse() * dtau;
  EXPECT_TRUE(RelativelyNear(MatchedDisturbance(plant, nominal, point, {}), expected, 1e-12));
}

// The current with no mismatch, at rest at zero attitude, in a steady current
// v_c = V [cos beta, sin beta, 0]: nu_r = -[v_c; 0]. The terms the controller misses are
// (Fossen 2011, Handbook of Marine Craft Hydrodynamics and Motion Control: C_A of sec. 6.3 for a
// diagonal M_A = diag(X, Y, Z, K, M, N), quadratic drag of sec. 6.4, both in the relative
// velocity as in sec. 10.3)
//   D(nu_r) nu_r - D(0) 0 = [d_1 |u_r| u_r, d_2 |v_r| v_r, 0, 0, 0, 0]
//   C_A(nu_r) nu_r        = [0, 0, 0, 0, 0, (Y - X) u_r v_r]   (the Munk moment)
// plus, when the current accelerates by a_c, M_A nu_r_dot = -[M_A_linear a_c; 0].
TEST(BoundsTest, SteadyCurrentAtRestIsFossensDragAndMunkMoment) {
  const UvmsModel plant(Paper());
  const double V = 0.4, beta = 0.5;  // [m/s, rad]
  CurrentSample current;
  current.velocity_E << V * std::cos(beta), V * std::sin(beta), 0.0;
  const double ur = -current.velocity_E[0], vr = -current.velocity_E[1];
  const Vector6& drag = Paper().quadratic_drag;
  const Matrix6& MA = Paper().added_mass;
  DofVector dtau = DofVector::Zero(kPaperDofs);
  dtau[0] = drag[0] * std::abs(ur) * ur;
  dtau[1] = drag[1] * std::abs(vr) * vr;
  dtau[5] = (MA(1, 1) - MA(0, 0)) * ur * vr;
  const Reference point = RestingReference();
  const DofMatrix M_inverse = plant.MassMatrix(point.xi_d).inverse();
  EXPECT_TRUE(
      RelativelyNear(MatchedDisturbance(plant, plant, point, current), M_inverse * dtau, 1e-12));

  current.acceleration_E << 0.02, -0.01, 0.005;
  dtau.head<3>() -= MA.topLeftCorner<3, 3>() * current.acceleration_E;
  EXPECT_TRUE(
      RelativelyNear(MatchedDisturbance(plant, plant, point, current), M_inverse * dtau, 1e-12));
}

// sigma_s at zero attitude with the reference at rest: J = I, so
// sigma_s,i = sqrt(c_i^2 sigma_xi,i^2 + sigma_zeta,i^2).
TEST(BoundsTest, SurfaceNoiseAtRestAtZeroAttitudeByHand) {
  const DofVector c = Dofs(0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4);
  const DofVector sx = Dofs(0.01, 0.02, 0.03, 0.001, 0.002, 0.003, 0.004, 0.005);
  const DofVector sz = Dofs(0.005, 0.006, 0.007, 0.0035, 0.001, 0.002, 0.003, 0.0);
  const DofVector sigma = SurfaceNoiseStd(RestingReference(), c, sx, sz);
  ASSERT_EQ(sigma.size(), kPaperDofs);
  for (int i = 0; i < kPaperDofs; ++i) {
    const double expected = std::sqrt(c[i] * c[i] * sx[i] * sx[i] + sz[i] * sz[i]);
    EXPECT_NEAR(sigma[i], expected, 1e-15 * expected) << i;
  }
}

// A moving reference at zero attitude: R = I + S(phi, theta, psi) to first order, so attitude
// noise turns the measured velocity v by (n_phi, n_theta, n_psi) x v and adds, on x,
// sigma_theta^2 v_z^2 + sigma_psi^2 v_y^2 (and cyclically on y and z).
TEST(BoundsTest, SurfaceNoiseOfAMovingReferenceAddsTheRotatedVelocity) {
  Reference point = RestingReference();
  point.xi_d_dot << 0.3, -0.2, 0.5, 0, 0, 0, 0, 0;
  const DofVector c = DofVector::Constant(kPaperDofs, 1.5);
  const DofVector sx = Dofs(0.01, 0.01, 0.01, 0.002, 0.003, 0.004, 0.0035, 0.0035);
  const DofVector sz = DofVector::Constant(kPaperDofs, 0.005);
  const DofVector sigma = SurfaceNoiseStd(point, c, sx, sz);
  const Vector3 v = point.xi_d_dot.head<3>();
  const Vector3 sa = sx.segment<3>(3);
  const Vector3 rotated(sa[1] * sa[1] * v[2] * v[2] + sa[2] * sa[2] * v[1] * v[1],
                        sa[2] * sa[2] * v[0] * v[0] + sa[0] * sa[0] * v[2] * v[2],
                        sa[0] * sa[0] * v[1] * v[1] + sa[1] * sa[1] * v[0] * v[0]);
  ASSERT_EQ(sigma.size(), kPaperDofs);
  for (int i = 0; i < kPaperDofs; ++i) {
    const double extra = i < 3 ? rotated[i] : 0.0;
    const double expected = std::sqrt(c[i] * c[i] * sx[i] * sx[i] + sz[i] * sz[i] + extra);
    EXPECT_NEAR(sigma[i], expected, 1e-15 * expected) << i;
  }
}

// The linearisation at a general attitude and velocity against central differences of the s the
// controller computes, s = c (xi_d - xi_m) + xi_d_dot - J(xi_m) zeta_m (step 1e-6 max(1, |x|);
// truncation ~1e-12 and rounding ~1e-10 relative, hence the stated 1e-8).
TEST(BoundsTest, SurfaceNoiseMatchesFiniteDifferencesOfS) {
  Reference point = Reference::Zero(kPaperDofs);
  point.xi_d << 1, -2, 3, 0.2, -0.3, 1.0, 0.4, -0.5;
  point.xi_d_dot << 0.3, -0.2, 0.5, 0.05, -0.04, 0.1, 0.2, -0.1;
  const DofVector zeta_d = BodyReferenceOf(point).zeta;
  const DofVector c = Dofs(1, 2, 0.5, 1, 3, 1, 2, 1);
  const DofVector sx = Dofs(0.01, 0.02, 0.01, 0.003, 0.004, 0.005, 0.0035, 0.002);
  const DofVector sz = Dofs(0.005, 0.004, 0.006, 0.002, 0.003, 0.001, 0.0035, 0.001);
  const auto s = [&](const DofVector& xi_m, const DofVector& zeta_m) -> DofVector {
    return c.cwiseProduct(point.xi_d - xi_m) + point.xi_d_dot - XiDot(xi_m, zeta_m);
  };
  DofVector variance = DofVector::Zero(kPaperDofs);
  for (int k = 0; k < kPaperDofs; ++k) {
    const double hx = 1e-6 * std::max(1.0, std::abs(point.xi_d[k]));
    DofVector up = point.xi_d, down = point.xi_d;
    up[k] += hx;
    down[k] -= hx;
    variance += ((s(up, zeta_d) - s(down, zeta_d)) / (2 * hx)).cwiseAbs2() * sx[k] * sx[k];
    const double hz = 1e-6 * std::max(1.0, std::abs(zeta_d[k]));
    DofVector zu = zeta_d, zd = zeta_d;
    zu[k] += hz;
    zd[k] -= hz;
    variance += ((s(point.xi_d, zu) - s(point.xi_d, zd)) / (2 * hz)).cwiseAbs2() * sz[k] * sz[k];
  }
  const DofVector sigma = SurfaceNoiseStd(point, c, sx, sz);
  ASSERT_EQ(sigma.size(), kPaperDofs);
  for (int i = 0; i < kPaperDofs; ++i) {
    EXPECT_NEAR(sigma[i], std::sqrt(variance[i]), 1e-8 * sigma[i]) << i;
  }
}

nlohmann::json SmallStudy() {
  nlohmann::json doc = ReadJsonFile(
      std::string(UVMS_SOURCE_DIR) + "/studies/compare_current_noise.json", "a study file");
  doc["model"] = DefaultModelPath();
  doc["duration_s"] = 3.0;
  doc["metrics"]["transient_s"] = 1.0;
  doc["metrics"]["tracking_duration_s"] = 0.0;  // the study's 50 s window: to the trial's end
  doc["trials"] = 4;
  doc["controllers"] = {{{"name", "smc_eal"}, {"params", {{"c", 2.0}}}},
                        {{"name", "smc_bl"}, {"label", "bl"}},
                        "pid"};
  return doc;
}

Study Parse(const nlohmann::json& doc, const ControllerRegistry& registry) {
  return ParseStudy(doc, std::string(UVMS_SOURCE_DIR) + "/studies/test.json", registry);
}

TEST(BoundsTest, NoMismatchAndNoCurrentLeaveNoDisturbance) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  nlohmann::json doc = SmallStudy();
  doc["current"]["enabled"] = false;
  doc["realism"]["model_mismatch"]["enabled"] = false;
  doc["realism"]["measurement_noise"]["enabled"] = false;
  const Study study = Parse(doc, registry);
  const DisturbanceBounds bounds = ComputeDisturbanceBounds(study, registry, 3);
  EXPECT_EQ(bounds.trials, 3);
  EXPECT_EQ(bounds.samples_per_trial, study.num_samples());
  EXPECT_EQ(bounds.d_abs_max, DofVector::Zero(kPaperDofs));
  ASSERT_EQ(bounds.d_abs_max_per_trial.size(), 3u);
  for (const DofVector& m : bounds.d_abs_max_per_trial) EXPECT_EQ(m, DofVector::Zero(kPaperDofs));
  // Noise off: sigma_s is zero for every sliding-mode controller and for c = 1; pid has no c.
  ASSERT_EQ(bounds.sigma_s.size(), 3u);
  EXPECT_EQ(bounds.sigma_s[0].label, "smc_eal");
  EXPECT_EQ(bounds.sigma_s[0].c, DofVector::Constant(kPaperDofs, 2.0));
  EXPECT_EQ(bounds.sigma_s[1].label, "bl");
  EXPECT_EQ(bounds.sigma_s[2].label, "c=1");
  for (const SurfaceNoise& noise : bounds.sigma_s)
    EXPECT_EQ(noise.max, DofVector::Zero(kPaperDofs));
}

// Each trial uses the current TrialRunner::Run draws and the nominal model
// TrialRunner::NominalParameters gives; the pooled statistics are over all of them.
TEST(BoundsTest, TrialsUseTheRunnersCurrentAndNominalModel) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const Study study = Parse(SmallStudy(), registry);
  ASSERT_TRUE(study.current.enabled && study.realism.mismatch_enabled &&
              study.realism.noise_enabled);
  const DisturbanceBounds bounds = ComputeDisturbanceBounds(study, registry, 4);
  const TrialRunner runner(study, registry);
  DofVector overall = DofVector::Zero(kPaperDofs);
  for (std::int64_t trial = 0; trial < 4; ++trial) {
    const UvmsModel nominal(runner.NominalParameters(trial));
    const OceanCurrent current(
        study.current, study.duration_s,
        RandomStream(study.seed, static_cast<std::uint64_t>(trial), RandomPurpose::kOceanCurrent));
    DofVector trial_max = DofVector::Zero(kPaperDofs);
    for (const DofVector& d : DisturbanceAlongReference(study, runner.plant(), nominal, &current)) {
      trial_max = trial_max.cwiseMax(d.cwiseAbs());
    }
    EXPECT_EQ(bounds.d_abs_max_per_trial[trial], trial_max) << trial;
    overall = overall.cwiseMax(trial_max);
  }
  EXPECT_EQ(bounds.d_abs_max, overall);
  for (int i = 0; i < kPaperDofs; ++i) {
    EXPECT_GT(bounds.d_abs_p50[i], 0.0) << i;
    EXPECT_LE(bounds.d_abs_p50[i], bounds.d_abs_p99[i]) << i;
    EXPECT_LE(bounds.d_abs_p99[i], bounds.d_abs_max[i]) << i;
  }
  // sigma_s of the helix at c = 1: the median over the samples is the formula at any sample
  // within the spread the moving velocity adds, and never below the resting value.
  const SurfaceNoise& unit = bounds.sigma_s.back();
  for (int i = 0; i < kPaperDofs; ++i) {
    const double resting =
        std::hypot(study.realism.xi_noise_std[i], study.realism.zeta_noise_std[i]);
    EXPECT_GE(unit.p50[i], resting * (1 - 1e-15)) << i;
    EXPECT_LE(unit.p50[i], unit.max[i]) << i;
  }
}

TEST(BoundsTest, DeterministicOnAnyNumberOfThreads) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const Study study = Parse(SmallStudy(), registry);
  const nlohmann::json one = ToJson(ComputeDisturbanceBounds(study, registry, 4, 1));
  EXPECT_EQ(one, ToJson(ComputeDisturbanceBounds(study, registry, 4, 1)));
  EXPECT_EQ(one, ToJson(ComputeDisturbanceBounds(study, registry, 4, 2)));
  EXPECT_EQ(one.at("schema"), "uvmsbench.bounds/1");
  EXPECT_EQ(one.at("d_abs_max_per_trial").size(), 4u);
  EXPECT_EQ(one.at("sigma_s").at("c=1").at("c"), nlohmann::json(std::vector<double>(8, 1.0)));
  EXPECT_EQ(one.at("dofs"), nlohmann::json({"x", "y", "z", "phi", "theta", "psi", "q1", "q2"}));
  EXPECT_EQ(one.at("units"), nlohmann::json({"m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2",
                                             "rad/s^2", "rad/s^2", "rad/s^2"}));
}

TEST(BoundsTest, TableRowsNameTheDofAndItsUnits) {
  DisturbanceBounds bounds;
  bounds.dofs = DofVocabulary::Of(Paper());
  bounds.d_abs_p50 = bounds.d_abs_p99 = bounds.d_abs_max = DofVector::Zero(kPaperDofs);
  bounds.sigma_s.push_back(SurfaceNoise{.label = "c=1",
                                        .c = DofVector::Ones(kPaperDofs),
                                        .p50 = DofVector::Zero(kPaperDofs),
                                        .max = DofVector::Zero(kPaperDofs)});
  std::istringstream table(FormatDisturbanceBounds(bounds));
  std::vector<std::string> lines;
  for (std::string line; std::getline(table, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u + kPaperDofs);
  // dof (6), unit of d (8), three quantiles (11 each), the unit of s (7) and sigma_s.
  EXPECT_EQ(lines[2], "x      m/s^2     0.0000e+00  0.0000e+00  0.0000e+00   m/s      0.0000e+00");
  EXPECT_EQ(lines[6], "theta  rad/s^2   0.0000e+00  0.0000e+00  0.0000e+00   rad/s    0.0000e+00");
  EXPECT_EQ(lines[9], "q2     rad/s^2   0.0000e+00  0.0000e+00  0.0000e+00   rad/s    0.0000e+00");
}

TEST(BoundsTest, RefusesNonPositiveTrials) {
  const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  const Study study = Parse(SmallStudy(), registry);
  EXPECT_THROW(ComputeDisturbanceBounds(study, registry, 0), std::invalid_argument);
  EXPECT_THROW(ComputeDisturbanceBounds(study, registry, 2, 0), std::invalid_argument);
  // The command's refusal of --trials 0, -3, 2x and "" is a bad-input case each
  // (tests/bad_inputs/cases/bounds_trials_*.case): this test stays below the CLI.
}

}  // namespace
}  // namespace bounds_test
}  // namespace uvms
