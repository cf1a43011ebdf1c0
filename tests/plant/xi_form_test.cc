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
namespace {

constexpr int kSamples = 200;

// The paper's model and its rigid switch: every property must hold for both.
class XiFormTest : public testing::PaperOrRigidTest {};

TEST_P(XiFormTest, AgreesWithInverseDynamicsInZeta) {
  for (const auto& [xi, zeta, xi_ddot, current] : testing::RandomSamples(41, kSamples)) {
    const XiFormDynamics form = ComputeXiForm(model_, xi, zeta, current);
    const Matrix8 J = KinematicJacobian(xi);
    const Vector8 zeta_dot = ZetaFromXiDot(xi, xi_ddot - KinematicJacobianDotTimesZeta(xi, zeta));
    const Vector8 tau = model_.InverseDynamics(xi, zeta, zeta_dot, current);
    const Vector8 tau_from_xi =
        J.transpose() * (form.mass * xi_ddot + form.coriolis_and_drag + form.restoring);
    // Tolerance 1e-12 of max(|tau|, |J^T M_xi xi_ddot|): J^-1 and J^-T each cost
    // cond(T) eps <= 10 eps here, on sums of terms of the size of the scale.
    const double scale = std::max({1.0, tau.cwiseAbs().maxCoeff(),
                                   (J.transpose() * form.mass * xi_ddot).cwiseAbs().maxCoeff()});
    EXPECT_LE((tau_from_xi - tau).cwiseAbs().maxCoeff(), 1e-12 * scale)
        << "xi = " << xi.transpose();

    // The parts one by one: M_xi = J^-T M J^-1 and G_xi = J^-T g.
    const Matrix8 J_inverse = J.inverse();
    const Matrix8 expected_mass = J_inverse.transpose() * model_.MassMatrix(xi) * J_inverse;
    EXPECT_LE((form.mass - expected_mass).cwiseAbs().maxCoeff(),
              1e-12 * expected_mass.cwiseAbs().maxCoeff());
    EXPECT_LE((form.mass - form.mass.transpose()).cwiseAbs().maxCoeff(),
              1e-12 * expected_mass.cwiseAbs().maxCoeff());
    const Vector8 expected_restoring = J_inverse.transpose() * model_.Restoring(xi);
    EXPECT_LE(testing::ScaledError(form.restoring, expected_restoring), 1e-12);
  }
}

TEST_P(XiFormTest, RefusedAtTheEulerSingularity) {
  Vector8 xi = Vector8::Zero();
  xi(4) = testing::kPi / 2;
  EXPECT_THROW(ComputeXiForm(model_, xi, Vector8::Zero()), std::domain_error);
}

INSTANTIATE_TEST_SUITE_P(PaperAndRigid, XiFormTest, ::testing::Bool(), testing::PaperOrRigidName);

}  // namespace
}  // namespace uvms
