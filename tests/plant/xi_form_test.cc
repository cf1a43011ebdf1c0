// The seed paper's eq. 4 in xi coordinates must describe the same motion as the zeta form:
//   J^T (M_xi xi_ddot + (C_xi + D_xi) xi_dot + G_xi) = InverseDynamics(xi, zeta, zeta_dot),
//   zeta_dot = J^-1 (xi_ddot - J_dot zeta)            (Fossen 2011, eq. 7.200).

#include "plant/xi_form.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>
#include <stdexcept>

#include "plant/kinematics.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace xi_form_test {
namespace {

constexpr int kSamples = 200;

// The paper's model and its rigid switch, and the seeded random arms of 1 to kMaxJoints links:
// every property must hold for all.
class XiFormTest : public testing::NamedModelTest {};

TEST_P(XiFormTest, AgreesWithInverseDynamicsInZeta) {
  for (const auto& [xi, zeta, xi_ddot, current] :
       testing::RandomSamples(41, kSamples, model_.num_joints())) {
    const XiFormDynamics form = ComputeXiForm(model_, xi, zeta, current);
    const DofMatrix J = KinematicJacobian(xi);
    const DofVector zeta_dot = ZetaFromXiDot(xi, xi_ddot - KinematicJacobianDotTimesZeta(xi, zeta));
    const DofVector tau = model_.InverseDynamics(xi, zeta, zeta_dot, current);
    const DofVector tau_from_xi =
        J.transpose() * (form.mass * xi_ddot + form.coriolis_and_drag + form.restoring);
    // Tolerance 1e-12 of max(|tau|, |J^T M_xi xi_ddot|): J^-1 and J^-T each cost
    // cond(T) eps <= 10 eps here, on sums of terms of the size of the scale.
    const double scale = std::max({1.0, tau.cwiseAbs().maxCoeff(),
                                   (J.transpose() * form.mass * xi_ddot).cwiseAbs().maxCoeff()});
    EXPECT_LE((tau_from_xi - tau).cwiseAbs().maxCoeff(), 1e-12 * scale)
        << "xi = " << xi.transpose();

    // The parts one by one: M_xi = J^-T M J^-1 and G_xi = J^-T g.
    const DofMatrix J_inverse = J.inverse();
    const DofMatrix expected_mass = J_inverse.transpose() * model_.MassMatrix(xi) * J_inverse;
    EXPECT_LE((form.mass - expected_mass).cwiseAbs().maxCoeff(),
              1e-12 * expected_mass.cwiseAbs().maxCoeff());
    EXPECT_LE((form.mass - form.mass.transpose()).cwiseAbs().maxCoeff(),
              1e-12 * expected_mass.cwiseAbs().maxCoeff());
    const DofVector expected_restoring = J_inverse.transpose() * model_.Restoring(xi);
    EXPECT_LE(testing::ScaledError(form.restoring, expected_restoring), 1e-12);
  }
}

TEST_P(XiFormTest, RefusedAtTheEulerSingularity) {
  DofVector xi = DofVector::Zero(model_.num_dof());
  xi(4) = testing::kPi / 2;
  EXPECT_THROW(ComputeXiForm(model_, xi, DofVector::Zero(model_.num_dof())), std::domain_error);
}

INSTANTIATE_TEST_SUITE_P(PaperAndRigid, XiFormTest, ::testing::ValuesIn(testing::PaperModels()),
                         testing::NamedModelName);
INSTANTIATE_TEST_SUITE_P(Chains, XiFormTest, ::testing::ValuesIn(testing::ChainModels()),
                         testing::NamedModelName);

}  // namespace
}  // namespace xi_form_test
}  // namespace uvms
