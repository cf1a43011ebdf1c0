// Hydrostatic stability of the neutrally buoyant vehicle, its centre of buoyancy 0.05 m above its
// centre of gravity: upright at rest is an equilibrium, a small roll returns, and the roll
// oscillates at the frequency of the linearised system M x_ddot + K x = 0.
//
// The paper's links are 20 % heavy in water (an assumption of the model file), so the paper's
// UVMS at rest is in equilibrium only with the arm's static torques and a pitch trim; these
// tests make the links neutral (buoyancy = weight at the CoM), which leaves the vehicle's
// restoring moment as the only one.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "plant/kinematics.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace stability_test {
namespace {

constexpr double kStep = 1e-3;  // [s]; RK4 phase error (omega h)^4 ~ 1e-12 per radian at 1 rad/s

ModelParameters NeutralModel(const char* file) {
  return testing::WithNeutralLinks(LoadModelParameters(
      (std::filesystem::path(DefaultModelPath()).parent_path() / file).string()));
}

TEST(StabilityTest, UprightAtRestIsAnEquilibrium) {
  const UvmsModel model(NeutralModel("paper_uvms.json"));
  std::mt19937_64 rng(71);
  for (int k = 0; k < 100; ++k) {
    // Anywhere, any heading, any arm pose: only roll and pitch carry a restoring moment.
    DofVector xi = testing::RandomXi(rng, model.num_joints());
    xi(3) = 0.0;
    xi(4) = 0.0;
    const DofVector zero = DofVector::Zero(model.num_dof());
    const DofVector zeta_dot = model.ForwardDynamics(xi, zero, zero);
    // Weight and buoyancy cancel to rounding: 1e-12 [m/s^2, rad/s^2].
    EXPECT_LE(zeta_dot.cwiseAbs().maxCoeff(), 1e-12) << "sample " << k;
  }
}

TEST(StabilityTest, RollAndPitchAreRighted) {
  const UvmsModel model(NeutralModel("paper_uvms.json"));
  for (const double angle : {0.05, -0.05, 0.5, -0.5}) {
    for (const int axis : {3, 4}) {
      const DofVector zero = DofVector::Zero(model.num_dof());
      DofVector xi = zero;
      xi(axis) = angle;
      const DofVector zeta_dot = model.ForwardDynamics(xi, zero, zero);
      // The angular acceleration turns the vehicle back towards upright.
      EXPECT_LT(zeta_dot(axis) * angle, 0.0) << "axis " << axis << ", angle " << angle;
    }
  }
}

// Upward zero crossings of x(t), by linear interpolation within the step [s].
std::vector<double> UpwardCrossings(const std::vector<double>& x, double h) {
  std::vector<double> times;
  for (std::size_t k = 1; k < x.size(); ++k) {
    if (x[k - 1] < 0.0 && x[k] >= 0.0) {
      times.push_back((k - 1) * h + h * -x[k - 1] / (x[k] - x[k - 1]));
    }
  }
  return times;
}

TEST(StabilityTest, RollOscillatesAtTheLinearisedFrequency) {
  ModelParameters p = NeutralModel("paper_uvms.json");
  p.quadratic_drag.setZero();
  const UvmsModel model(p);

  // Linearised about upright rest, where J = I: M x_ddot + K x = 0 with K = dg/dxi (the
  // Hessian of the potential, symmetric). Its two non-zero modes are roll and pitch.
  const int n = model.num_dof();
  const DofVector rest = DofVector::Zero(n);
  DofMatrix K(n, n);
  for (int j = 0; j < n; ++j) {
    K.col(j) = testing::CentralDerivative(
        [&](double s) { return model.Restoring(rest + s * DofVector::Unit(n, j)); });
  }
  const double W = p.vehicle.mass_kg * p.gravity_mps2;
  const double BG = -p.vehicle.center_of_buoyancy_m.z();  // [m]
  // Metacentric stiffness B BG in roll and pitch (Fossen 2011, sec. 4.2): 41.79 N m/rad.
  EXPECT_NEAR(K(3, 3), W * BG, 1e-9 * W);
  EXPECT_NEAR(K(4, 4), W * BG, 1e-9 * W);
  const Eigen::GeneralizedSelfAdjointEigenSolver<DofMatrix> modes(0.5 * (K + K.transpose()),
                                                                  model.MassMatrix(rest));
  int roll_mode = 0;
  for (int i = 1; i < n; ++i) {
    if (std::abs(modes.eigenvectors()(3, i)) > std::abs(modes.eigenvectors()(3, roll_mode))) {
      roll_mode = i;
    }
  }
  const double omega_linear = std::sqrt(modes.eigenvalues()(roll_mode));

  // The textbook single-DOF estimate ignores the arm, which adds roll inertia and couples roll
  // with sway and yaw: 1.062 rad/s against 1.058 rad/s, within 1 %.
  const double omega_fossen =
      std::sqrt(W * BG / (p.vehicle.inertia_kgm2(0, 0) + p.added_mass(3, 3)));
  EXPECT_NEAR(omega_linear, omega_fossen, 1e-2 * omega_fossen);

  // Simulation from a 1 mrad roll at rest, 40 s (about 7 periods).
  PlantState s = PlantState::Zero(n);
  s.xi(3) = 1e-3;
  std::vector<double> roll{s.xi(3)};
  for (int k = 0; k < 40000; ++k) {
    s = testing::Rk4Step(model, s, rest, kStep);
    roll.push_back(s.xi(3));
    // Energy bounds the swing: it never exceeds the initial roll.
    ASSERT_LE(std::abs(s.xi(3)), 1e-3 * (1.0 + 1e-6)) << "t = " << (k + 1) * kStep;
  }
  const std::vector<double> crossings = UpwardCrossings(roll, kStep);
  ASSERT_GE(crossings.size(), 5u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  // Tolerance 1e-5 relative: the amplitude shifts the frequency by O(phi0^2) = 1e-6, linear
  // interpolation of the crossings errs by ~(omega h)^2 / 8 of a step, RK4 by ~(omega h)^4.
  EXPECT_NEAR(2.0 * testing::kPi / period, omega_linear, 1e-5 * omega_linear);
}

// A 0.1 rad roll returns: every swing is smaller than the one before, with the paper's tiny drag
// and with the realistic one (which halves it within a minute).
TEST(StabilityTest, SmallRollReturnsUnderDrag) {
  for (const char* file : {"paper_uvms.json", "realistic_uvms.json"}) {
    SCOPED_TRACE(file);
    const UvmsModel model(NeutralModel(file));
    PlantState s = PlantState::Zero(model.num_dof());
    const double roll0 = 0.1;  // [rad]
    s.xi(3) = roll0;
    // Peak |roll| per 6 s window, about one period (5.94 s).
    std::vector<double> peaks;
    double peak = 0.0;
    for (int k = 1; k <= 60000; ++k) {
      s = testing::Rk4Step(model, s, DofVector::Zero(model.num_dof()), kStep);
      peak = std::max(peak, std::abs(s.xi(3)));
      if (k % 6000 == 0) {
        peaks.push_back(peak);
        peak = 0.0;
      }
    }
    EXPECT_LE(peaks.front(), roll0);
    for (std::size_t i = 1; i < peaks.size(); ++i) {
      EXPECT_LT(peaks[i], peaks[i - 1]) << "window " << i;
    }
    if (std::string(file) == "realistic_uvms.json") {
      EXPECT_LT(peaks.back(), 0.5 * roll0);
    }
  }
}

}  // namespace
}  // namespace stability_test
}  // namespace uvms
