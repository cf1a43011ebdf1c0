// The Froude-Krylov force (issue 13, part 2), implemented as buoyancy with the effective gravity
// g e_z - a_f: a passive neutral UVMS in an accelerating current moves with the fluid; for a
// neutral vehicle with r_B = r_G the equations reduce to Fossen's relative-velocity form; the
// force is rho V a_f sampled at the centre of buoyancy.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "plant/kinematics.h"
#include "plant/model_parameters.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace froude_krylov_test {
namespace {

Matrix3 Skew(const Vector3& a) {
  Matrix3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

// Fossen's Coriolis matrix of a symmetric 6x6 inertia M (Fossen 2021, eq. 3.46 for M_RB and
// eq. 6.43 for M_A; MSS m2c.m): C(nu) = [0, -S(M11 nu1 + M12 nu2); -S(M11 nu1 + M12 nu2),
// -S(M21 nu1 + M22 nu2)].
Matrix6 M2c(const Matrix6& M, const Vector6& nu) {
  const Vector3 nu1 = nu.head<3>(), nu2 = nu.tail<3>();
  const Vector3 h1 = M.topLeftCorner<3, 3>() * nu1 + M.topRightCorner<3, 3>() * nu2;
  const Vector3 h2 = M.bottomLeftCorner<3, 3>() * nu1 + M.bottomRightCorner<3, 3>() * nu2;
  Matrix6 C = Matrix6::Zero();
  C.topRightCorner<3, 3>() = -Skew(h1);
  C.bottomLeftCorner<3, 3>() = -Skew(h1);
  C.bottomRightCorner<3, 3>() = -Skew(h2);
  return C;
}

// The paper's UVMS with every body neutrally buoyant and its CoB at its CoM, so that weight and
// buoyancy cancel body by body, and the Froude-Krylov force of each body, rho V a_c = m a_c at
// its CoM, is exactly what moves it with the fluid. The strips are on too: relative to the
// fluid they see nothing.
ModelParameters NeutralUvms(bool froude_krylov) {
  ModelParameters p = testing::WithNeutralLinks(testing::PaperParameters());
  p.vehicle.buoyancy_fraction = 1.0;
  p.vehicle.center_of_buoyancy_m.setZero();
  p.arm_hydrodynamics = true;
  p.froude_krylov = froude_krylov;
  return p;
}

// v_c(t) = [0.2 sin(0.3 t), 0.1 t, 0] [m/s] and its derivative, in E.
CurrentSample AcceleratingCurrent(double t) {
  CurrentSample c;
  c.velocity_E = Vector3(0.2 * std::sin(0.3 * t), 0.1 * t, 0.0);
  c.acceleration_E = Vector3(0.06 * std::cos(0.3 * t), 0.1, 0.0);
  c.time_s = t;
  return c;
}

// RK4 of the passive plant with the current evaluated at each stage's time.
PlantState Rk4Step(const UvmsModel& model, const PlantState& s, double t, double h) {
  const DofVector tau = DofVector::Zero(model.num_dof());
  auto f = [&](double time, const DofVector& xi, const DofVector& zeta, DofVector* xi_dot,
               DofVector* zeta_dot) {
    *xi_dot = XiDot(xi, zeta);
    *zeta_dot = model.ForwardDynamics(xi, zeta, tau, AcceleratingCurrent(time));
  };
  DofVector k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
  f(t, s.xi, s.zeta, &k1x, &k1v);
  f(t + 0.5 * h, s.xi + 0.5 * h * k1x, s.zeta + 0.5 * h * k1v, &k2x, &k2v);
  f(t + 0.5 * h, s.xi + 0.5 * h * k2x, s.zeta + 0.5 * h * k2v, &k3x, &k3v);
  f(t + h, s.xi + h * k3x, s.zeta + h * k3v, &k4x, &k4v);
  PlantState next;
  next.xi = s.xi + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
  next.zeta = s.zeta + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  return next;
}

constexpr double kDuration = 20.0;  // [s], as in the issue
constexpr double kStep = 0.01;      // [s]

// The largest speed of the UVMS relative to the fluid over 20 s, moving with it at t = 0: the
// vehicle's velocity in E minus v_c, its angular velocity and the joint rates [m/s, rad/s].
double MaxRelativeVelocity(bool froude_krylov) {
  const UvmsModel model(NeutralUvms(froude_krylov));
  PlantState s = PlantState::Zero(model.num_dof());
  s.xi << 1.0, -2.0, 3.0, 0.3, -0.2, 1.1, 0.4, -0.6;  // any pose
  double worst = 0.0;
  const int steps = static_cast<int>(std::lround(kDuration / kStep));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kStep;
    const Matrix3 R_EV = RotationZyx(s.xi[3], s.xi[4], s.xi[5]);
    const Vector3 relative = R_EV * s.zeta.head<3>() - AcceleratingCurrent(t).velocity_E;
    worst = std::max({worst, relative.cwiseAbs().maxCoeff(), s.zeta.tail(5).cwiseAbs().maxCoeff()});
    if (k < steps) s = Rk4Step(model, s, t, kStep);
  }
  return worst;
}

TEST(FroudeKrylovTest, PassiveNeutralUvmsMovesWithAnAcceleratingCurrent) {
  const double with = MaxRelativeVelocity(true);
  EXPECT_LT(with, 1e-9);
  RecordProperty("max_relative_velocity_with", testing::Scientific(with));
}

// Without the term, only the added mass follows the fluid's acceleration (A11 / (m + A11) of it
// in surge), and the UVMS falls behind: the test above would fail.
TEST(FroudeKrylovTest, WithoutTheTermTheUvmsFallsBehind) {
  const double without = MaxRelativeVelocity(false);
  EXPECT_GT(without, 1e-3);
  RecordProperty("max_relative_velocity_without", testing::Scientific(without));
}

// A vehicle with an arm of negligible inertia (1e-30 kg): the vehicle rows are the vehicle's
// own equations to far below 1e-12.
ModelParameters VehicleOnly() {
  ModelParameters p = testing::PaperParameters();
  p.links.resize(1);
  p.joints.resize(1);
  p.links[0].mass_kg = 1e-30;
  p.links[0].inertia_kgm2 = 1e-30 * Matrix3::Identity();
  p.links[0].strip.reset();
  p.thrusters.clear();
  p.joint_actuators.clear();
  p.froude_krylov = true;
  return p;
}

// Neutral (B = W), r_B = r_G = 0, uniform current: inverse dynamics with Froude-Krylov equals
//   (M_RB + M_A) nu_r_dot + C_RB(nu_r) nu_r + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta),
// nu_r = nu - [R^T v_c; 0], nu_r_dot = nu_dot - [R^T a_c - omega x R^T v_c; 0], g = 0 here
// (Fossen 2021, sec. 10.3), evaluated here from the parameters.
TEST(FroudeKrylovTest, NeutralVehicleReducesToFossensRelativeVelocityForm) {
  ModelParameters p = VehicleOnly();
  p.vehicle.buoyancy_fraction = 1.0;
  p.vehicle.center_of_buoyancy_m.setZero();
  p.linear_drag << 1.0, 2.0, 3.0, 0.4, 0.5, 0.6;  // so that D_l enters too
  const UvmsModel model(p);
  Matrix6 M_RB = Matrix6::Zero();
  M_RB.topLeftCorner<3, 3>() = p.vehicle.mass_kg * Matrix3::Identity();
  M_RB.bottomRightCorner<3, 3>() = p.vehicle.inertia_kgm2;
  const Matrix6& M_A = p.added_mass;
  double worst = 0.0;
  for (const testing::Sample& x : testing::RandomSamples(51, 200, 1)) {
    DofVector zeta = x.zeta, zeta_dot = x.zeta_dot;
    zeta[6] = 0.0;
    zeta_dot[6] = 0.0;
    const Matrix3 R = RotationZyx(x.xi[3], x.xi[4], x.xi[5]);
    const Vector3 omega = zeta.segment<3>(3);
    const Vector3 v_c = R.transpose() * x.current.velocity_E;
    Vector6 nu_r = zeta.head<6>(), nu_r_dot = zeta_dot.head<6>();
    nu_r.head<3>() -= v_c;
    nu_r_dot.head<3>() -= R.transpose() * x.current.acceleration_E - omega.cross(v_c);
    const Vector6 damping =
        (p.linear_drag + p.quadratic_drag.cwiseProduct(nu_r.cwiseAbs())).cwiseProduct(nu_r);
    const Vector6 fossen =
        (M_RB + M_A) * nu_r_dot + M2c(M_RB, nu_r) * nu_r + M2c(M_A, nu_r) * nu_r + damping;
    const DofVector tau = model.InverseDynamics(x.xi, zeta, zeta_dot, x.current);
    const double error = testing::ScaledError(Vector6(tau.head<6>()), fossen);
    worst = std::max(worst, error);
    EXPECT_LE(error, 1e-12);
  }
  RecordProperty("max_scaled_error", testing::Scientific(worst));
}

// A test flow whose acceleration grows linearly in space, a_f(p) = A p (no velocity): the
// Froude-Krylov force must be sampled at the centre of buoyancy.
class LinearAccelerationField final : public FlowField {
 public:
  explicit LinearAccelerationField(const Matrix3& A) : A_(A) {}
  void AddAt(double, const Vector3& p_E, Vector3*, Vector3* acceleration_E) const override {
    *acceleration_E += A_ * p_E;
  }

 private:
  Matrix3 A_;
};

// A heavy vehicle (B = 0.9 W) with its CoB off the CoG: switching Froude-Krylov on adds
// -[rho V R^T a_f(p_B); r_B x rho V R^T a_f(p_B)] to the vehicle rows, rho V = B / g.
TEST(FroudeKrylovTest, ForceIsTheDisplacedMassTimesTheFluidAccelerationAtTheCoB) {
  ModelParameters p = VehicleOnly();
  p.vehicle.buoyancy_fraction = 0.9;
  p.vehicle.center_of_buoyancy_m = Vector3(0.02, -0.01, -0.05);
  const UvmsModel with(p);
  p.froude_krylov = false;
  const UvmsModel without(p);
  const double rho_V = 0.9 * p.vehicle.mass_kg;
  std::mt19937_64 rng(52);
  const LinearAccelerationField field(testing::RandomVector(rng, Matrix3::Constant(0.1)));
  for (const testing::Sample& x : testing::RandomSamples(53, 100, 1)) {
    CurrentSample current = x.current;
    current.field = &field;
    const Matrix3 R = RotationZyx(x.xi[3], x.xi[4], x.xi[5]);
    const Vector3 p_B = x.xi.head<3>() + R * p.vehicle.center_of_buoyancy_m;
    Vector3 v_f, a_f;
    current.At(p_B, &v_f, &a_f);
    const Vector3 force = rho_V * (R.transpose() * a_f);
    Vector6 expected;
    expected << -force, -p.vehicle.center_of_buoyancy_m.cross(force);
    const DofVector difference = with.InverseDynamics(x.xi, x.zeta, x.zeta_dot, current) -
                                 without.InverseDynamics(x.xi, x.zeta, x.zeta_dot, current);
    EXPECT_LE(testing::ScaledError(Vector6(difference.head<6>()), expected), 1e-12);
    // In the inertial part: the restoring part stays the still-water g(xi).
    EXPECT_EQ(with.BiasTerms(x.xi, x.zeta, current).restoring,
              without.BiasTerms(x.xi, x.zeta, current).restoring);
  }
}

}  // namespace
}  // namespace froude_krylov_test
}  // namespace uvms
