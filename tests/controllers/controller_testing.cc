#include "tests/controllers/controller_testing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "controllers/plugin.h"
#include "plant/kinematics.h"
#include "plant/model_parameters.h"

namespace uvms::testing {
namespace {

double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vector8 RandomXi(std::mt19937& rng) {
  constexpr double kPi = std::numbers::pi;
  Vector8 xi;
  for (int i = 0; i < 3; ++i) xi[i] = Uniform(rng, -5.0, 5.0);
  xi[3] = Uniform(rng, -kPi, kPi);
  xi[4] = Uniform(rng, -1.2, 1.2);
  xi[5] = Uniform(rng, -kPi, kPi);
  xi[6] = Uniform(rng, -kPi, kPi);
  xi[7] = Uniform(rng, -kPi, kPi);
  return xi;
}

Vector8 RandomVector(std::mt19937& rng, double bound) {
  Vector8 v;
  for (int i = 0; i < kNumDof; ++i) v[i] = Uniform(rng, -bound, bound);
  return v;
}

struct Derivative {
  Vector8 xi_dot;
  Vector8 zeta_dot;
};

Derivative Rhs(const UvmsModel& plant, const Vector8& xi, const Vector8& zeta, const Vector8& tau) {
  return {XiDot(xi, zeta), plant.ForwardDynamics(xi, zeta, tau)};
}

void Rk4Step(const UvmsModel& plant, const Vector8& tau, double h, PlantState* x) {
  const Derivative k1 = Rhs(plant, x->xi, x->zeta, tau);
  const Derivative k2 =
      Rhs(plant, x->xi + 0.5 * h * k1.xi_dot, x->zeta + 0.5 * h * k1.zeta_dot, tau);
  const Derivative k3 =
      Rhs(plant, x->xi + 0.5 * h * k2.xi_dot, x->zeta + 0.5 * h * k2.zeta_dot, tau);
  const Derivative k4 = Rhs(plant, x->xi + h * k3.xi_dot, x->zeta + h * k3.zeta_dot, tau);
  x->xi += h / 6.0 * (k1.xi_dot + 2.0 * k2.xi_dot + 2.0 * k3.xi_dot + k4.xi_dot);
  x->zeta += h / 6.0 * (k1.zeta_dot + 2.0 * k2.zeta_dot + 2.0 * k3.zeta_dot + k4.zeta_dot);
}

}  // namespace

std::shared_ptr<const UvmsModel> PaperModel() {
  static const std::shared_ptr<const UvmsModel> model =
      std::make_shared<const UvmsModel>(LoadModelParameters(DefaultModelPath()));
  return model;
}

const ControllerRegistry& TestRegistry() {
  static const ControllerRegistry registry = [] {
    ControllerRegistry r = ControllerRegistry::BuiltIn();
    LoadControllerPlugin(UVMS_EXAMPLE_PLUGIN_PATH, &r);
    return r;
  }();
  return registry;
}

std::vector<std::string> RegisteredNames() { return TestRegistry().Names(); }

std::string NameOfParam(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

PlantState RandomState(std::mt19937& rng) {
  PlantState x;
  x.xi = RandomXi(rng);
  x.zeta = RandomVector(rng, 1.0);
  return x;
}

Reference RandomReference(std::mt19937& rng) {
  Reference r;
  r.xi_d = RandomXi(rng);
  r.xi_d_dot = RandomVector(rng, 1.0);
  r.xi_d_ddot = RandomVector(rng, 1.0);
  return r;
}

Reference PaperHelix(double t) {
  constexpr double kRadius = 4.0;                     // [m]
  constexpr double kOmega = 0.04 * std::numbers::pi;  // [rad/s]
  constexpr double kDescent = 0.5;                    // [m/s]
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double c = std::cos(kOmega * t), s = std::sin(kOmega * t);
  Reference r;
  r.xi_d << kRadius * c, kRadius * s, kDescent * t, 0, 0, 0, 10 * kDeg, 20 * kDeg;
  r.xi_d_dot << -kRadius * kOmega * s, kRadius * kOmega * c, kDescent, 0, 0, 0, 0, 0;
  r.xi_d_ddot << -kRadius * kOmega * kOmega * c, -kRadius * kOmega * kOmega * s, 0, 0, 0, 0, 0, 0;
  return r;
}

PlantState PaperInitialState() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  PlantState x;
  x.xi << 2, 2, 0, 10 * kDeg, 20 * kDeg, 0, 0, 0;
  return x;
}

Vector8 SlidingVariable(const Vector8& c, const PlantState& state, const Reference& reference) {
  return c.cwiseProduct(reference.xi_d - state.xi) + reference.xi_d_dot -
         XiDot(state.xi, state.zeta);
}

Vector8 XiDdot(const UvmsModel& plant, const PlantState& state, const Vector8& tau) {
  return XiDot(state.xi, plant.ForwardDynamics(state.xi, state.zeta, tau)) +
         KinematicJacobianDotTimesZeta(state.xi, state.zeta);
}

ClosedLoopTrace SimulateClosedLoop(Controller& controller, const UvmsModel& plant,
                                   const ReferenceFunction& reference, const PlantState& x0,
                                   const ClosedLoopOptions& options) {
  ClosedLoopTrace trace;
  controller.Reset();
  PlantState x = x0;
  const double T = options.sample_period_s;
  const double h = T / options.substeps;
  const int samples = static_cast<int>(std::lround(options.duration_s / T));
  if (options.record_substeps) {
    trace.t_fine.push_back(0.0);
    trace.state_fine.push_back(x);
  }
  for (int n = 0; n < samples; ++n) {
    const double t = n * T;
    const Vector8 tau = controller.Step(t, x, reference(t));
    trace.t.push_back(t);
    trace.state.push_back(x);
    trace.tau.push_back(tau);
    trace.s.push_back(controller.sliding_variable());
    for (int j = 0; j < options.substeps; ++j) {
      Rk4Step(plant, tau, h, &x);
      if (options.record_substeps) {
        trace.t_fine.push_back(t + (j + 1) * h);
        trace.state_fine.push_back(x);
      }
    }
  }
  return trace;
}

double TotalVariationPerSecond(const ClosedLoopTrace& trace, double t0, double t1) {
  double total = 0.0;
  for (std::size_t n = 0; n + 1 < trace.t.size(); ++n) {
    if (trace.t[n] >= t0 && trace.t[n + 1] <= t1) {
      total += (trace.tau[n + 1] - trace.tau[n]).cwiseAbs().sum();
    }
  }
  return total / (t1 - t0);
}

double ReachingTime(const ClosedLoopTrace& trace) {
  const Vector8& s0 = trace.s.front();
  double latest = 0.0;
  for (int i = 0; i < kNumDof; ++i) {
    std::size_t n = 0;
    while (n < trace.t.size() && trace.s[n][i] * s0[i] > 0.0) ++n;
    if (n == trace.t.size()) return std::numeric_limits<double>::infinity();
    latest = std::max(latest, trace.t[n]);
  }
  return latest;
}

}  // namespace uvms::testing
