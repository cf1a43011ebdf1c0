// No heap allocation in any dynamics call (STYLE.md; Pinocchio unittest/crba.cpp): a counting
// global operator new and Eigen's run-time no-malloc check both watch each call, for the paper's
// model and arms of 4, 7 and kMaxJoints links (the capacity of every fixed-capacity type).

#include <gtest/gtest.h>

#include <cmath>

#include "plant/actuation.h"
#include "plant/kinematics.h"
#include "plant/uvms_model.h"
#include "plant/xi_form.h"
#include "tests/plant/plant_testing.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace no_allocation_test {
namespace {

using uvms::testing::NoAllocationScope;

class NoAllocationTest : public testing::NamedModelTest {
 protected:
  NoAllocationTest() {
    const testing::Sample s = testing::RandomSamples(61, 1, num_joints())[0];
    xi_ = s.xi;
    zeta_ = s.zeta;
    zeta_dot_ = s.zeta_dot;
    current_ = s.current;
    tau_ = DofVector::Constant(num_dof(), 50.0);
  }

  // Runs `call` under the scope and requires zero allocations; its result is read afterwards so
  // that the call cannot be optimised away.
  template <typename Call>
  void ExpectNoAllocation(const char* what, const Call& call) {
    std::size_t allocations = 0;
    double checksum = 0.0;
    {
      NoAllocationScope scope;
      checksum = call();
      allocations = scope.Allocations();
    }
    EXPECT_EQ(allocations, 0u) << what;
    EXPECT_TRUE(std::isfinite(checksum)) << what;
  }

  DofVector xi_, zeta_, zeta_dot_, tau_;
  CurrentSample current_;
};

TEST_P(NoAllocationTest, DynamicsCallsAllocateNothing) {
  ExpectNoAllocation("MassMatrix", [&] { return model_.MassMatrix(xi_).sum(); });
  ExpectNoAllocation("InverseDynamics",
                     [&] { return model_.InverseDynamics(xi_, zeta_, zeta_dot_, current_).sum(); });
  ExpectNoAllocation("Bias", [&] { return model_.Bias(xi_, zeta_, current_).sum(); });
  ExpectNoAllocation("BiasTerms", [&] {
    const DynamicsTerms t = model_.BiasTerms(xi_, zeta_, current_);
    return (t.inertial_bias + t.drag + t.restoring).sum();
  });
  ExpectNoAllocation("Restoring", [&] { return model_.Restoring(xi_).sum(); });
  ExpectNoAllocation("ForwardDynamics",
                     [&] { return model_.ForwardDynamics(xi_, zeta_, tau_, current_).sum(); });
  ExpectNoAllocation("KineticEnergy", [&] { return model_.KineticEnergy(xi_, zeta_, current_); });
  ExpectNoAllocation("PotentialEnergy", [&] { return model_.PotentialEnergy(xi_); });
  ExpectNoAllocation("BodyPose", [&] {
    double sum = 0.0;
    for (int b = 0; b < model_.num_bodies(); ++b) {
      Matrix3 R;
      Vector3 p;
      model_.BodyPose(xi_, b, &R, &p);
      sum += R.sum() + p.sum();
    }
    return sum;
  });
  ExpectNoAllocation("ComputeXiForm", [&] {
    const XiFormDynamics f = ComputeXiForm(model_, xi_, zeta_, current_);
    return f.mass.sum() + f.coriolis_and_drag.sum() + f.restoring.sum();
  });
  ExpectNoAllocation("EndEffectorPose", [&] {
    Matrix3 R;
    Vector3 p;
    model_.EndEffectorPose(xi_, &R, &p);
    return R.sum() + p.sum();
  });
  ExpectNoAllocation("KinematicJacobian", [&] { return KinematicJacobian(xi_).sum(); });
  ExpectNoAllocation("XiDot", [&] { return XiDot(xi_, zeta_).sum(); });
  ExpectNoAllocation("ZetaFromXiDot", [&] { return ZetaFromXiDot(xi_, zeta_).sum(); });
  ExpectNoAllocation("KinematicJacobianDotTimesZeta",
                     [&] { return KinematicJacobianDotTimesZeta(xi_, zeta_).sum(); });
  // The overloads a controller step uses, from one attitude.
  ExpectNoAllocation("VehicleAttitude overloads", [&] {
    const VehicleAttitude attitude(xi_);
    return XiDot(attitude, zeta_).sum() + ZetaFromXiDot(attitude, zeta_).sum() +
           KinematicJacobianDotTimesZeta(attitude, zeta_).sum() +
           model_.InverseDynamics(attitude, xi_, zeta_, zeta_dot_, current_).sum();
  });
}

// The actuators' per-sample and right-hand-side calls (plant/actuation.h) on the model's arm with
// an 8-thruster vectored layout (third-order, first-order and no dynamics) and joint actuators
// (a first-order lag on the first joint), under both allocation methods and on a feasible and an
// infeasible demand (so that the bounded solver's active set moves).
TEST_P(NoAllocationTest, ActuatorCallsAllocateNothing) {
  ModelParameters model = GetParam().parameters;
  const double s = std::sqrt(0.5);
  const Vector3 horizontal[4] = {{s, -s, 0}, {s, s, 0}, {-s, -s, 0}, {-s, s, 0}};
  model.thrusters.clear();
  for (int i = 0; i < 8; ++i) {
    ThrusterParameters t;
    const double x = (i % 4 < 2) ? 0.15 : -0.15, y = (i % 2 == 0) ? 0.11 : -0.11;
    t.position_m = Vector3(x, y, i < 4 ? 0.085 : 0.0);
    t.direction = i < 4 ? horizontal[i] : Vector3(0, 0, (i == 4 || i == 7) ? 1.0 : -1.0);
    t.min_thrust_N = -40.0;
    t.max_thrust_N = 50.0;
    if (i % 3 == 0) {
      t.dynamics.kind = ActuatorDynamics::Kind::kTransferFunction;
      t.dynamics.numerator = {6.0};
      t.dynamics.denominator = {1.0, 6.0, 11.0, 6.0};
    } else if (i % 3 == 1) {
      t.dynamics.kind = ActuatorDynamics::Kind::kFirstOrder;
      t.dynamics.time_constant_s = 0.05;
    }
    model.thrusters.push_back(t);
  }
  model.joint_actuators.assign(num_joints(), JointActuatorParameters{});
  for (JointActuatorParameters& j : model.joint_actuators) j.max_torque_Nm = 20.0;
  model.joint_actuators[0].dynamics.kind = ActuatorDynamics::Kind::kFirstOrder;
  model.joint_actuators[0].dynamics.time_constant_s = 0.02;
  for (const AllocationMethod method :
       {AllocationMethod::kPseudoInverse, AllocationMethod::kBoundedLeastSquares}) {
    AllocationOptions options;
    options.method = method;
    options.dof_weights << 1, 1, 10, 10, 10, 1;
    const Actuators actuators(model, options);
    for (const double demand : {10.0, 500.0}) {
      const DofVector tau_cmd = DofVector::Constant(num_dof(), demand);
      ActuatorVector command;
      ExpectNoAllocation("Actuators::Command", [&] {
        command = actuators.Command(tau_cmd);
        return command.sum();
      });
      ExpectNoAllocation("Actuators::Allocate",
                         [&] { return actuators.Allocate(tau_cmd.head<6>()).sum(); });
      const ActuatorStateVector w = ActuatorStateVector::Constant(actuators.num_states(), 0.5);
      ExpectNoAllocation("Actuators::StateDerivative",
                         [&] { return actuators.StateDerivative(w, command).sum(); });
      ActuatorVector output;
      ExpectNoAllocation("Actuators::Output", [&] {
        output = actuators.Output(w, command);
        return output.sum();
      });
      ExpectNoAllocation("Actuators::GeneralizedForce",
                         [&] { return actuators.GeneralizedForce(output).sum(); });
    }
  }
}

// The guard itself works: an allocation inside the scope is counted. The pointer escapes
// through a volatile so that the compiler may not elide the new/delete pair.
double* volatile g_sink = nullptr;

TEST(NoAllocationScopeTest, CountsAnAllocation) {
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    g_sink = new double(1.0);
    allocations = scope.Allocations();
  }
  delete g_sink;
  EXPECT_EQ(allocations, 1u);
}

INSTANTIATE_TEST_SUITE_P(PaperAndRigid, NoAllocationTest,
                         ::testing::ValuesIn(testing::PaperModels()), testing::NamedModelName);
INSTANTIATE_TEST_SUITE_P(Chains, NoAllocationTest,
                         ::testing::ValuesIn(testing::ChainModels({4, 7, kMaxJoints})),
                         testing::NamedModelName);

}  // namespace
}  // namespace no_allocation_test
}  // namespace uvms
