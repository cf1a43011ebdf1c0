// The contract every registered controller keeps, the example plugin's included: one suite,
// instantiated over TestRegistry().Names().

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "controllers/registry.h"
#include "plant/input_error.h"
#include "plant/json_reader.h"
#include "plant/kinematics.h"
#include "plant/xi_form.h"
#include "tests/controllers/controller_testing.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace {

using testing::PaperModel;
using testing::RandomReference;
using testing::RandomState;
using testing::TestRegistry;

class ControllerContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Controller> MakeController(const nlohmann::json& params = nullptr) const {
    return TestRegistry().Create(GetParam(), params, PaperModel());
  }
  const ControllerEntry& entry() const { return TestRegistry().Find(GetParam()); }
};

TEST_P(ControllerContractTest, FiniteOutputOnRandomStates) {
  std::mt19937 rng(20240601);
  auto controller = MakeController();
  for (int n = 0; n < 200; ++n) {
    const PlantState x = RandomState(rng);
    const Reference r = RandomReference(rng);
    const Vector8 tau = controller->Step(0.01 * n, x, r);
    ASSERT_TRUE(tau.allFinite()) << "step " << n << ": tau = " << tau.transpose();
  }
}

double* volatile g_sink = nullptr;  // keeps the allocation below from being elided

// Guards the guard: the counter does see an allocation in this binary.
TEST(ControllerAllocationGuardTest, SeesAnAllocation) {
  testing::NoAllocationScope scope;
  auto p = std::make_unique<double>(1.0);
  g_sink = p.get();
  EXPECT_GT(scope.Allocations(), 0u);
}

// A seeded sequence of measured states and references, one per control instant.
struct Inputs {
  std::vector<PlantState> states;
  std::vector<Reference> references;
};

Inputs MakeInputs(unsigned seed, int count) {
  std::mt19937 rng(seed);
  Inputs inputs;
  for (int n = 0; n < count; ++n) {
    inputs.states.push_back(RandomState(rng));
    inputs.references.push_back(RandomReference(rng));
  }
  return inputs;
}

TEST_P(ControllerContractTest, StepAllocatesNothing) {
  const Inputs inputs = MakeInputs(7, 50);
  auto controller = MakeController();
  Vector8 sum = Vector8::Zero();
  {
    testing::NoAllocationScope scope;
    controller->Reset();
    for (int n = 0; n < 50; ++n) {
      sum += controller->Step(0.01 * n, inputs.states[n], inputs.references[n]);
    }
    EXPECT_EQ(scope.Allocations(), 0u);
  }
  EXPECT_TRUE(sum.allFinite());
}

TEST_P(ControllerContractTest, ResetMakesARunRepeatable) {
  const Inputs inputs = MakeInputs(11, 40);
  auto run = [&](Controller& controller) {
    std::vector<Vector8> out;
    for (int n = 0; n < 40; ++n) {
      out.push_back(controller.Step(0.01 * n, inputs.states[n], inputs.references[n]));
    }
    return out;
  };
  auto controller = MakeController();
  const std::vector<Vector8> first = run(*controller);
  controller->Reset();
  const std::vector<Vector8> second = run(*controller);
  auto fresh = MakeController();
  const std::vector<Vector8> third = run(*fresh);
  for (int n = 0; n < 40; ++n) {
    // Bit for bit: the same arithmetic on the same inputs.
    EXPECT_EQ(first[n], second[n]) << "after Reset(), step " << n;
    EXPECT_EQ(first[n], third[n]) << "fresh controller, step " << n;
  }
}

// What each controller must output when the state is exactly on the reference.
Vector8 ExpectedFeedForward(const std::string& name, const UvmsModel& nominal, const PlantState& x,
                            const Reference& r) {
  if (name.starts_with("smc_") || name == "ctc") {
    // M_xi xi_d_ddot + C_xi xi_dot + D_xi xi_dot + G_xi (paper eq. 4) mapped by J^T: computed
    // through the xi form, a different path from the controllers' inverse dynamics.
    const XiFormDynamics xi_form = ComputeXiForm(nominal, x.xi, x.zeta);
    const Vector8 tau_xi =
        xi_form.mass * r.xi_d_ddot + xi_form.coriolis_and_drag + xi_form.restoring;
    return KinematicJacobian(x.xi).transpose() * tau_xi;
  }
  if (name == "pid" || name == "pd_gravity") return nominal.Restoring(x.xi);
  ADD_FAILURE() << "no expected feed-forward written for controller '" << name << "'";
  return Vector8::Zero();
}

TEST_P(ControllerContractTest, ZeroErrorGivesThePureFeedForward) {
  std::mt19937 rng(3);
  const std::shared_ptr<const UvmsModel> nominal = PaperModel();
  auto controller = MakeController();
  for (int n = 0; n < 20; ++n) {
    const PlantState x = RandomState(rng);
    Reference r = RandomReference(rng);
    r.xi_d = x.xi;
    r.xi_d_dot = XiDot(x.xi, x.zeta);
    const Vector8 expected = ExpectedFeedForward(GetParam(), *nominal, x, r);
    const Vector8 tau = controller->Step(0.01 * n, x, r);
    EXPECT_LE((tau - expected).norm(), 1e-9 * (1.0 + expected.norm()))
        << "step " << n << "\n tau      = " << tau.transpose()
        << "\n expected = " << expected.transpose();
    if (controller->has_sliding_surface()) {
      EXPECT_LE(controller->sliding_variable().norm(), 1e-12);
    }
  }
}

TEST_P(ControllerContractTest, RefusesTheEulerSingularity) {
  auto controller = MakeController();
  PlantState x;
  x.xi[4] = std::numbers::pi / 2;
  EXPECT_THROW(controller->Step(0.0, x, Reference{}), std::domain_error);
}

TEST_P(ControllerContractTest, RefusesNonFiniteInputsAndTimeGoingBack) {
  auto controller = MakeController();
  PlantState x;
  Reference r;
  x.zeta[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(controller->Step(0.0, x, r), std::invalid_argument);
  x.zeta[2] = 0.0;
  r.xi_d_ddot[7] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(controller->Step(0.0, x, r), std::invalid_argument);
  r.xi_d_ddot[7] = 0.0;
  EXPECT_THROW(controller->Step(std::numeric_limits<double>::quiet_NaN(), x, r),
               std::invalid_argument);
  controller->Step(1.0, x, r);
  EXPECT_THROW(controller->Step(0.5, x, r), std::invalid_argument);
  controller->Reset();
  EXPECT_NO_THROW(controller->Step(0.5, x, r));
}

// Expects Create() to throw an InputError with exactly `message`.
void ExpectRefused(const std::string& name, const nlohmann::json& params,
                   const std::string& message) {
  try {
    TestRegistry().Create(name, params, PaperModel());
    ADD_FAILURE() << name << " accepted " << params.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message) << "params " << params.dump();
  }
}

TEST_P(ControllerContractTest, RefusesBadParameters) {
  const std::string& name = GetParam();
  const std::string source = "controller '" + name + "'";
  std::vector<std::string_view> keys;
  for (const ParameterDescription& d : entry().parameters) keys.push_back(d.name);
  ExpectRefused(name, {{"no_such_key", 1.0}},
                source + ": /no_such_key: 1: expected one of the keys: " + JoinNames(keys));
  ExpectRefused(name, nlohmann::json::array({1.0}), source + ": /: [1.0]: expected an object");
  for (const ParameterDescription& d : entry().parameters) {
    const std::string key = "/" + d.name;
    // "SOURCE: /KEY: VALUE: expected BOUND", the bound in the description's unit.
    const auto refusal = [&](const std::string& path, const std::string& value,
                             const std::string& expected) {
      return source + ": " + path + ": " + value + ": expected " + expected;
    };
    const std::string bound = "a finite number in [" + FormatNumber(d.lower) + ", " +
                              FormatNumber(d.upper) + "] [" + d.unit + "]";
    const double below = d.lower - std::max(1.0, std::abs(d.lower));
    const double above = d.upper + std::max(1.0, std::abs(d.upper));
    ExpectRefused(name, {{d.name, below}}, refusal(key, FormatNumber(below), bound));
    ExpectRefused(name, {{d.name, above}}, refusal(key, FormatNumber(above), bound));
    ExpectRefused(name, {{d.name, std::numeric_limits<double>::quiet_NaN()}},
                  refusal(key, "nan", bound));
    // Neither a number nor an array: a per-DOF parameter names both forms it takes.
    const std::string shape =
        d.per_dof ? "one number or an array of 8 numbers ordered like xi (x y z phi theta psi "
                    "q1 q2), each " +
                        bound
                  : bound;
    ExpectRefused(name, {{d.name, "fast"}}, refusal(key, "\"fast\"", shape));
    ExpectRefused(name, {{d.name, true}}, refusal(key, "true", shape));
    if (d.per_dof) {
      const nlohmann::json seven = std::vector<double>(7, d.default_value[0]);
      ExpectRefused(name, {{d.name, seven}}, refusal(key, ShowJson(seven), shape));
      std::vector<double> eight(d.default_value.data(), d.default_value.data() + kNumDof);
      eight[5] = above;
      ExpectRefused(name, {{d.name, eight}}, refusal(key + "/5", FormatNumber(above), bound));
    } else {
      const nlohmann::json eight = std::vector<double>(8, d.default_value[0]);
      ExpectRefused(name, {{d.name, eight}}, refusal(key, ShowJson(eight), bound));
    }
  }
}

TEST_P(ControllerContractTest, ResolvedParametersEchoEveryKeyAndRebuildTheSameController) {
  const nlohmann::json resolved = TestRegistry().ResolveParameters(GetParam(), nullptr);
  ASSERT_EQ(resolved.size(), entry().parameters.size());
  for (const ParameterDescription& d : entry().parameters) {
    ASSERT_TRUE(resolved.contains(d.name)) << d.name;
    EXPECT_EQ(resolved[d.name].is_array(), d.per_dof) << d.name;
  }
  // The echo is itself valid input and gives the same controller.
  EXPECT_EQ(TestRegistry().ResolveParameters(GetParam(), resolved), resolved);
  std::mt19937 rng(5);
  const PlantState x = RandomState(rng);
  const Reference r = RandomReference(rng);
  EXPECT_EQ(MakeController()->Step(0.0, x, r), MakeController(resolved)->Step(0.0, x, r));
}

TEST_P(ControllerContractTest, ScalarStandsForAllEightDofs) {
  for (const ParameterDescription& d : entry().parameters) {
    if (!d.per_dof) continue;
    const double value = d.default_value[0];
    const nlohmann::json resolved = TestRegistry().ResolveParameters(GetParam(), {{d.name, value}});
    EXPECT_EQ(resolved[d.name], std::vector<double>(8, value)) << d.name;
  }
}

TEST_P(ControllerContractTest, SlidingVariableIsCePlusEDotInXiCoordinates) {
  auto controller = MakeController();
  std::mt19937 rng(13);
  const PlantState x = RandomState(rng);
  const Reference r = RandomReference(rng);
  controller->Step(0.0, x, r);
  if (!GetParam().starts_with("smc_")) {
    EXPECT_FALSE(controller->has_sliding_surface());
    EXPECT_FALSE(controller->boundary_layer().has_value());
    return;
  }
  ASSERT_TRUE(controller->has_sliding_surface());
  const nlohmann::json resolved = TestRegistry().ResolveParameters(GetParam(), nullptr);
  Vector8 c;
  for (int i = 0; i < kNumDof; ++i) c[i] = resolved["c"][i].get<double>();
  EXPECT_LE((controller->sliding_variable() - testing::SlidingVariable(c, x, r)).norm(), 1e-12);
  EXPECT_EQ(controller->boundary_layer().has_value(), GetParam() == "smc_bl");
  if (GetParam() == "smc_bl") {
    for (int i = 0; i < kNumDof; ++i) {
      EXPECT_EQ((*controller->boundary_layer())[i], resolved["phi"][i].get<double>());
    }
  }
  controller->Reset();
  EXPECT_EQ(controller->sliding_variable(), Vector8::Zero());
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredController, ControllerContractTest,
                         ::testing::ValuesIn(testing::RegisteredNames()), testing::NameOfParam);

}  // namespace
}  // namespace uvms
