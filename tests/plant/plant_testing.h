#pragma once
// Shared helpers of the plant tests: seeded random states, model variants, a reference RK4.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "plant/kinematics.h"
#include "plant/model_parameters.h"
#include "plant/types.h"
#include "plant/uvms_model.h"

namespace uvms::testing {

inline constexpr double kPi = std::numbers::pi;

/// Uniform in [-bound_i, bound_i] per entry.
template <int N>
Eigen::Matrix<double, N, 1> RandomVector(std::mt19937_64& rng,
                                         const Eigen::Matrix<double, N, 1>& bound) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix<double, N, 1> x;
  for (int i = 0; i < N; ++i) x(i) = bound(i) * unit(rng);
  return x;
}

/// A pose anywhere within 5 m, any roll and yaw, pitch within +-1.2 rad (69 deg, well clear of
/// the Euler singularity), any joint angle [m, rad].
inline Vector8 RandomXi(std::mt19937_64& rng) {
  return RandomVector<8>(rng, (Vector8() << 5, 5, 5, kPi, 1.2, kPi, kPi, kPi).finished());
}

/// Velocities of a working UVMS: up to 1 m/s, 1 rad/s on the vehicle and 2 rad/s on the joints.
inline Vector8 RandomZeta(std::mt19937_64& rng) {
  return RandomVector<8>(rng, (Vector8() << 1, 1, 1, 1, 1, 1, 2, 2).finished());
}

/// Accelerations of the same order [m/s^2, rad/s^2].
inline Vector8 RandomZetaDot(std::mt19937_64& rng) {
  return RandomVector<8>(rng, (Vector8() << 1, 1, 1, 2, 2, 2, 5, 5).finished());
}

/// A current of up to 0.5 m/s changing by up to 0.2 m/s^2, in E.
inline CurrentSample RandomCurrent(std::mt19937_64& rng) {
  CurrentSample current;
  current.velocity_E = RandomVector<3>(rng, Vector3::Constant(0.5));
  current.acceleration_E = RandomVector<3>(rng, Vector3::Constant(0.2));
  return current;
}

/// One random input of the dynamics.
struct Sample {
  Vector8 xi;
  Vector8 zeta;
  Vector8 zeta_dot;
  CurrentSample current;
};

/// n samples from one seed, each drawn as xi, zeta, zeta_dot, current.
inline std::vector<Sample> RandomSamples(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::vector<Sample> samples(n);
  for (Sample& s : samples) {
    s.xi = RandomXi(rng);
    s.zeta = RandomZeta(rng);
    s.zeta_dot = RandomZetaDot(rng);
    s.current = RandomCurrent(rng);
  }
  return samples;
}

inline ModelParameters PaperParameters() { return LoadModelParameters(DefaultModelPath()); }

/// The paper's model with its `rigid` switch on, applied: the pure rigid multibody.
inline ModelParameters RigidParameters() {
  ModelParameters p = PaperParameters();
  p.rigid = true;
  return ApplyRigidSwitch(p);
}

/// For suites that run over the paper's model (false) and its rigid switch (true).
inline ModelParameters PaperOrRigidParameters(bool rigid) {
  return rigid ? RigidParameters() : PaperParameters();
}
inline std::string PaperOrRigidName(const ::testing::TestParamInfo<bool>& info) {
  return info.param ? "Rigid" : "Hydrodynamic";
}

/// Fixture of a suite run over both (instantiate with ::testing::Bool(), PaperOrRigidName).
class PaperOrRigidTest : public ::testing::TestWithParam<bool> {
 protected:
  PaperOrRigidTest() : model_(PaperOrRigidParameters(GetParam())) {}
  UvmsModel model_;
};

/// The paper model with the drag switched off (added mass, buoyancy and weight kept).
inline ModelParameters DraglessParameters() {
  ModelParameters p = PaperParameters();
  p.quadratic_drag.setZero();
  return p;
}

/// Makes every link neutrally buoyant with its CoB at its CoM, so that weight and buoyancy of the
/// links cancel and only the vehicle restores.
inline ModelParameters WithNeutralLinks(ModelParameters p) {
  for (BodyParameters& link : p.links) {
    link.buoyancy_fraction = 1.0;
    link.center_of_buoyancy_m = link.center_of_mass_m;
  }
  return p;
}

/// max_i |a_i - b_i| / max(1, max_i |b_i|): relative to the reference once it exceeds 1 in its
/// units, absolute below that (so that a near-zero reference does not blow the ratio up).
template <typename A, typename B>
double ScaledError(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// max_i |a_i - b_i| / max_i |b_i|.
template <typename A, typename B>
double RelativeError(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

/// Step of CentralDerivative: h = eps^(1/5) = 7.4e-4 balances the truncation error
/// O(h^4 f^(5) / 30) against rounding O(eps |f| / h), each then ~eps^(4/5) = 3e-13 of the scale
/// of f (Crocoddyl's NumDiff uses the second-order stencil with h = eps^(1/3) instead).
inline const double kDerivativeStep = std::pow(std::numeric_limits<double>::epsilon(), 0.2);

/// The step for differentiating along a motion at `rate`: the state then moves by at most
/// eps^(1/5) per step, so the truncation error stays ~eps^(4/5) however fast the motion
/// (Crocoddyl scales its step with the state in the same spirit).
template <typename Derived>
double StepAlong(const Eigen::MatrixBase<Derived>& rate) {
  return kDerivativeStep / std::max(1.0, rate.cwiseAbs().maxCoeff());
}

/// df/ds at s = 0 by the fourth-order central difference
///   (8 [f(h) - f(-h)] - [f(2h) - f(-2h)]) / (12 h).
/// f returns a double or a fixed-size Eigen object.
template <typename F>
auto CentralDerivative(const F& f, double h = kDerivativeStep) {
  using Result = decltype(f(0.0));
  const Result result = (8.0 * (f(h) - f(-h)) - (f(2.0 * h) - f(-2.0 * h))) / (12.0 * h);
  return result;
}

/// Total mechanical energy [J].
inline double TotalEnergy(const UvmsModel& model, const PlantState& s) {
  return model.KineticEnergy(s.xi, s.zeta) + model.PotentialEnergy(s.xi);
}

/// One classical RK4 step of xi_dot = J(xi) zeta, zeta_dot = ForwardDynamics(xi, zeta, tau),
/// with tau and the current held over the step (the reference integrator of these tests; the
/// project's own integrators are tested elsewhere). With `dissipated`, the drag's work W,
/// W_dot = zeta^T D(zeta) zeta [J], is advanced with the same stages.
inline PlantState Rk4Step(const UvmsModel& model, const PlantState& s, const Vector8& tau, double h,
                          const CurrentSample& current = {}, double* dissipated = nullptr) {
  auto f = [&](const Vector8& xi, const Vector8& zeta, Vector8* xi_dot, Vector8* zeta_dot) {
    *xi_dot = XiDot(xi, zeta);
    *zeta_dot = model.ForwardDynamics(xi, zeta, tau, current);
    return dissipated == nullptr ? 0.0 : zeta.dot(model.BiasTerms(xi, zeta, current).drag);
  };
  Vector8 k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
  const double p1 = f(s.xi, s.zeta, &k1x, &k1v);
  const double p2 = f(s.xi + 0.5 * h * k1x, s.zeta + 0.5 * h * k1v, &k2x, &k2v);
  const double p3 = f(s.xi + 0.5 * h * k2x, s.zeta + 0.5 * h * k2v, &k3x, &k3v);
  const double p4 = f(s.xi + h * k3x, s.zeta + h * k3v, &k4x, &k4v);
  PlantState next;
  next.xi = s.xi + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
  next.zeta = s.zeta + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  if (dissipated != nullptr) *dissipated += h / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
  return next;
}

}  // namespace uvms::testing
