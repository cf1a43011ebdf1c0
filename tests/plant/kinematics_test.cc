// Vehicle kinematics (Fossen 2011, eqs. 2.18, 2.28-2.29) against independent constructions:
// rotations composed from Eigen's angle-axis, the Euler-rate matrix against the definition
// R^T dR/dt = S(omega), J_dot zeta against a finite difference.

#include "plant/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace kinematics_test {
namespace {

using testing::CentralDerivative;

constexpr int kSamples = 500;
// The vehicle's kinematics do not depend on the arm: the paper's two joints, except where the
// joints' identity block is checked for every arm length.
constexpr int kJoints = 2;
// Products and sums of a handful of O(1) numbers: a few eps each.
constexpr double kRounding = 1e-14;

Matrix3 Skew(const Vector3& w) {
  Matrix3 S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

TEST(KinematicsTest, RotationIsZyxCompositionAndOrthonormal) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(31, kSamples, kJoints)) {
    const double phi = xi(3), theta = xi(4), psi = xi(5);
    const Matrix3 R = RotationZyx(phi, theta, psi);
    const Matrix3 expected =
        (Eigen::AngleAxisd(psi, Vector3::UnitZ()) * Eigen::AngleAxisd(theta, Vector3::UnitY()) *
         Eigen::AngleAxisd(phi, Vector3::UnitX()))
            .toRotationMatrix();
    EXPECT_LE((R - expected).cwiseAbs().maxCoeff(), kRounding);
    EXPECT_LE((R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff(), kRounding);
    EXPECT_NEAR(R.determinant(), 1.0, kRounding);
  }
}

// The Euler-angle rates T(phi, theta) omega must make R(eta(t)) turn at the body rate omega:
// R^T dR/dt = S(omega). An independent definition of T, checked by a fourth-order difference
// (accurate to ~3e-13; tolerance 1e-10 for |omega| <= 1.7 rad/s and 1/cos(theta) <= 2.8).
TEST(KinematicsTest, EulerRateMatrixTurnsTheFrameAtTheBodyRate) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(32, kSamples, kJoints)) {
    const Vector3 omega = zeta.segment<3>(3);
    const Vector3 angles = xi.segment<3>(3);
    const Vector3 rates = EulerRateMatrix(angles(0), angles(1)) * omega;
    const Matrix3 R_dot = CentralDerivative(
        [&](double t) {
          const Vector3 a = angles + t * rates;
          return RotationZyx(a(0), a(1), a(2));
        },
        testing::StepAlong(rates));
    const Matrix3 R = RotationZyx(angles(0), angles(1), angles(2));
    EXPECT_LE((R.transpose() * R_dot - Skew(omega)).cwiseAbs().maxCoeff(), 1e-10)
        << "xi = " << xi.transpose();

    const Matrix3 T = EulerRateMatrix(angles(0), angles(1));
    const Matrix3 T_inverse = InverseEulerRateMatrix(angles(0), angles(1));
    EXPECT_LE((T * T_inverse - Matrix3::Identity()).cwiseAbs().maxCoeff(),
              kRounding * T.cwiseAbs().maxCoeff());
  }
}

class JacobianTest : public ::testing::TestWithParam<int> {};

TEST_P(JacobianTest, IsBlockDiagonalAndMatchesXiDot) {
  const int num_joints = GetParam();
  for (const auto& [xi, zeta, zeta_dot, current] :
       testing::RandomSamples(33, kSamples, num_joints)) {
    const DofMatrix J = KinematicJacobian(xi);
    ASSERT_EQ(J.rows(), kVehicleDof + num_joints);
    ASSERT_EQ(J.cols(), kVehicleDof + num_joints);
    DofMatrix expected = DofMatrix::Zero(kVehicleDof + num_joints, kVehicleDof + num_joints);
    expected.block<3, 3>(0, 0) = RotationZyx(xi(3), xi(4), xi(5));
    expected.block<3, 3>(3, 3) = EulerRateMatrix(xi(3), xi(4));
    expected.bottomRightCorner(num_joints, num_joints).setIdentity();
    EXPECT_LE((J - expected).cwiseAbs().maxCoeff(), kRounding);
    const DofVector xi_dot = XiDot(xi, zeta);
    EXPECT_LE(testing::ScaledError(xi_dot, J * zeta), kRounding * J.cwiseAbs().maxCoeff());
    // zeta = J^-1 xi_dot: the round trip loses cond(T) eps, cond(T) <= 10 here.
    EXPECT_LE(testing::ScaledError(ZetaFromXiDot(xi, xi_dot), zeta), 1e-13)
        << "xi = " << xi.transpose();
  }
}

// The paper's arm (2), the shortest (1), longer ones (4, 7) and the capacity (kMaxJoints).
INSTANTIATE_TEST_SUITE_P(Arms, JacobianTest, ::testing::Values(2, 1, 4, 7, kMaxJoints),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "Joints" + std::to_string(info.param);
                         });

// xi_ddot = J zeta_dot + J_dot zeta: J_dot zeta is d/dt J(xi(t)) zeta at fixed zeta along
// xi_dot = J zeta. Fourth-order difference with the step scaled to the motion, accurate to
// ~3e-13 of |J_dot zeta| (checked: the error falls as h^4); tolerance 1e-10 leaves room for the
// growth of the fifth derivative, as 1/cos(theta)^5, near theta = 1.2 rad.
TEST(KinematicsTest, JacobianDotTimesZetaMatchesFiniteDifference) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(34, kSamples, kJoints)) {
    const DofVector xi_dot = XiDot(xi, zeta);
    const DofVector expected = CentralDerivative(
        [&, &xi = xi, &zeta = zeta](double t) { return XiDot(xi + t * xi_dot, zeta); },
        testing::StepAlong(xi_dot));
    EXPECT_LE(testing::ScaledError(KinematicJacobianDotTimesZeta(xi, zeta), expected), 1e-10)
        << "xi = " << xi.transpose();
  }
}

TEST(KinematicsTest, EulerSingularityDetectedAtNinetyDegreesOfPitch) {
  DofVector xi(kVehicleDof + kJoints);
  xi << 1.0, -2.0, 3.0, 0.3, 0.0, -0.7, 0.2, 0.4;
  for (const double theta : {testing::kPi / 2, -testing::kPi / 2, testing::kPi / 2 + 1e-7}) {
    xi(4) = theta;
    EXPECT_TRUE(IsNearEulerSingularity(xi)) << "theta = " << theta;
  }
  // 1 mrad away, cos(theta) = 1e-3 is far above the 1e-6 threshold.
  for (const double theta : {0.0, 1.2, -1.2, testing::kPi / 2 - 1e-3, testing::kPi / 2 + 1e-3}) {
    xi(4) = theta;
    EXPECT_FALSE(IsNearEulerSingularity(xi)) << "theta = " << theta;
  }
}

// Bit for bit, not to a tolerance: the plant's joints use UnitAxisRotation for the unit axes and
// the published tables were computed with AxisRotation, so they must agree in every bit, the
// signs of zeros included (a -0 where AxisRotation has +0 could differ after a division). The
// angles cover every sign class of sin and 1 - cos: zeros of either sign, multiples of pi/2 and
// pi, tiny and huge arguments and random ones; a non-finite angle gives AxisRotation's NaNs.
// And the identity times it is it, as UvmsModel::JointRotation assumes for a joint without a
// fixed rotation.
TEST(KinematicsTest, UnitAxisRotationIsBitIdentical) {
  std::vector<double> angles = {0.0,
                                -0.0,
                                testing::kPi,
                                -testing::kPi,
                                testing::kPi / 2,
                                -testing::kPi / 2,
                                2 * testing::kPi,
                                1e-300,
                                -1e-300,
                                1e-8,
                                -1e-8,
                                1e300,
                                -1e300,
                                std::numeric_limits<double>::denorm_min()};
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) angles.push_back(10.0 * unit(rng));
  const auto same_bits = [](const Matrix3& a, const Matrix3& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * 9) == 0;
  };
  for (int k = 0; k < 3; ++k) {
    for (const double angle : angles) {
      const Matrix3 R = UnitAxisRotation(k, angle);
      ASSERT_TRUE(same_bits(R, AxisRotation(Vector3::Unit(k), angle)))
          << "axis " << k << ", angle " << angle << "\n"
          << R;
      ASSERT_TRUE(same_bits(Matrix3(Matrix3::Identity() * R), R))
          << "axis " << k << ", angle " << angle;
    }
    for (const double angle :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      EXPECT_TRUE(UnitAxisRotation(k, angle).array().isNaN().all()) << "axis " << k;
    }
  }
}

// The overloads taking an attitude taken once return the same bits as those taking xi.
TEST(KinematicsTest, AttitudeOverloadsAreBitIdentical) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(36, kSamples, kJoints)) {
    const VehicleAttitude attitude(xi);
    const Matrix3 R = RotationZyx(xi(3), xi(4), xi(5));
    EXPECT_EQ(std::memcmp(attitude.R_EV.data(), R.data(), sizeof(double) * 9), 0);
    const auto same_bits = [](const DofVector& a, const DofVector& b) {
      return a.size() == b.size() &&
             std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
    };
    EXPECT_TRUE(same_bits(XiDot(attitude, zeta), XiDot(xi, zeta)));
    EXPECT_TRUE(same_bits(ZetaFromXiDot(attitude, zeta_dot), ZetaFromXiDot(xi, zeta_dot)));
    EXPECT_TRUE(same_bits(KinematicJacobianDotTimesZeta(attitude, zeta),
                          KinematicJacobianDotTimesZeta(xi, zeta)));
  }
  // And the inverse dynamics from it, on the paper's model (unit-axis joints) and on random
  // chains (general axes and fixed rotations), with and without current.
  std::vector<UvmsModel> models = {UvmsModel(testing::PaperParameters())};
  for (const int joints : {1, 4, kMaxJoints}) {
    models.emplace_back(testing::ChainParameters(joints, testing::kChainSeed));
  }
  for (const UvmsModel& model : models) {
    const int n = model.num_joints();
    for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(37, 100, n)) {
      const VehicleAttitude attitude(xi);
      for (const CurrentSample& c : {CurrentSample{}, current}) {
        const DofVector a = model.InverseDynamics(attitude, xi, zeta, zeta_dot, c);
        const DofVector b = model.InverseDynamics(xi, zeta, zeta_dot, c);
        EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0) << n << " joints";
      }
    }
  }
}

}  // namespace
}  // namespace kinematics_test
}  // namespace uvms
