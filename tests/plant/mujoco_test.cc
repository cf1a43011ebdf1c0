// The rigid part of the plant against an established engine: MuJoCo 2.2, loading the project's
// own URDF export (so the export is tested too) with a free joint on the vehicle. The mapping
// between our zeta coordinates and MuJoCo's qvel is in benchmarks/mujoco_peer.h.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

#include "benchmarks/mujoco_peer.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace {

using peer::MujocoPeer;

constexpr int kSamples = 200;
// The bound for M and bias. Both engines run the same O(10) operations per entry in
// double precision, so agreement is ~1e-14 unless a term is wrong or missing.
constexpr double kRelative = 1e-9;

class MujocoTest : public ::testing::Test {
 protected:
  MujocoTest()
      : parameters_(testing::RigidParameters()), model_(parameters_), mujoco_(parameters_) {}
  ModelParameters parameters_;
  UvmsModel model_;
  MujocoPeer mujoco_;
};

TEST_F(MujocoTest, KeepsOurMassesAndInertias) {
  const BodyParameters* bodies[kNumBodies] = {&parameters_.vehicle, &parameters_.links[0],
                                              &parameters_.links[1]};
  for (int b = 0; b < kNumBodies; ++b) {
    double mass = 0.0;
    Vector3 com;
    Matrix3 inertia;
    mujoco_.BodyInertia(b + 1, &mass, &com, &inertia);
    // The export writes the shortest round-trip decimal, so mass and CoM come back exactly.
    EXPECT_EQ(mass, bodies[b]->mass_kg) << "body " << b;
    EXPECT_LE((com - bodies[b]->center_of_mass_m).cwiseAbs().maxCoeff(), 1e-15) << "body " << b;
    // MuJoCo stores each tensor in principal form, found by Jacobi iterations (mju_eig3) that
    // stop short of machine precision: the vehicle's tensor, the only one with two coupled
    // products of inertia, comes back 8.4e-10 kg m^2 off on I_yz (2.4e-11 of I_zz), the links'
    // to 4e-16. Tolerance 1e-10 of the largest moment: MuJoCo's own limit with a margin, still
    // 1e-7 of the smallest product of inertia in the model (0.0063 kg m^2).
    EXPECT_LE((inertia - bodies[b]->inertia_kgm2).cwiseAbs().maxCoeff(),
              1e-10 * bodies[b]->inertia_kgm2.cwiseAbs().maxCoeff())
        << "body " << b << "\n"
        << inertia << "\nexpected\n"
        << bodies[b]->inertia_kgm2;
  }
  EXPECT_EQ(mujoco_.model().opt.gravity[2], parameters_.gravity_mps2);
}

// Joint origins, fixed rotations and axes as MuJoCo read them: its body frames equal ours.
TEST_F(MujocoTest, PlacesTheBodiesWhereWeDo) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(81, kSamples)) {
    Matrix8 M;
    Vector8 bias;
    mujoco_.MassMatrixAndBias(xi, Vector8::Zero(), &M, &bias);
    const mjData& d = mujoco_.data();
    for (int b = 0; b < kNumBodies; ++b) {
      Matrix3 R;
      Vector3 p;
      model_.BodyPose(xi, b, &R, &p);
      const Vector3 p_mj = Eigen::Map<const Vector3>(d.xpos + 3 * (b + 1));
      const Matrix3 R_mj =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * (b + 1));
      // Products of a few rotations and 5 m positions: 1e-14 relative to 5 m.
      EXPECT_LE((p_mj - p).cwiseAbs().maxCoeff(), 5e-14) << "body " << b;
      EXPECT_LE((R_mj - R).cwiseAbs().maxCoeff(), 1e-14) << "body " << b;
    }
  }
}

TEST_F(MujocoTest, MassMatrixAndBiasAgree) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(82, kSamples)) {
    Matrix8 M_mj;
    Vector8 bias_mj;
    mujoco_.MassMatrixAndBias(xi, zeta, &M_mj, &bias_mj);
    const Matrix8 M = model_.MassMatrix(xi);
    const Vector8 bias = model_.Bias(xi, zeta);
    EXPECT_LE(testing::RelativeError(M_mj, M), kRelative) << "xi = " << xi.transpose() << "\nours\n"
                                                          << M << "\nMuJoCo\n"
                                                          << M_mj;
    EXPECT_LE(testing::RelativeError(bias_mj, bias), kRelative)
        << "xi = " << xi.transpose() << "\nours   " << bias.transpose() << "\nMuJoCo "
        << bias_mj.transpose();
  }
}

TEST_F(MujocoTest, InverseAndForwardDynamicsAgree) {
  for (const auto& [xi, zeta, zeta_dot, current] : testing::RandomSamples(83, kSamples)) {
    const Vector8 tau = model_.InverseDynamics(xi, zeta, zeta_dot);
    EXPECT_LE(testing::RelativeError(mujoco_.InverseDynamics(xi, zeta, zeta_dot), tau), kRelative)
        << "xi = " << xi.transpose();
    // Forward dynamics by its backward error: MuJoCo's acceleration must reproduce tau through
    // our inverse dynamics. (The forward error itself carries cond(M) ~ 1e5 times MuJoCo's
    // 2e-11 relative rounding of the vehicle inertia, measured 5e-10.)
    const Vector8 zeta_dot_mj = mujoco_.ForwardDynamics(xi, zeta, tau);
    EXPECT_LE(testing::RelativeError(model_.InverseDynamics(xi, zeta, zeta_dot_mj), tau), kRelative)
        << "xi = " << xi.transpose();
  }
}

TEST(MujocoPeerTest, AddsAFloatingBaseToTheRootLink) {
  const std::string urdf =
      "<robot name=\"r\"><link name=\"b\"/><link name=\"a\"/>"
      "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
  const std::string out = MujocoPeer::AddFloatingBase(urdf);
  EXPECT_NE(out.find("<link name=\"world\"/>"), std::string::npos) << out;
  EXPECT_NE(out.find("type=\"floating\"><parent link=\"world\"/><child link=\"a\"/>"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("balanceinertia=\"false\""), std::string::npos) << out;
  EXPECT_THROW(MujocoPeer::AddFloatingBase("<mujoco/>"), std::runtime_error);
  EXPECT_THROW(MujocoPeer::AddFloatingBase("<robot><link name=\"a\"/><link name=\"b\"/></robot>"),
               std::runtime_error);
}

}  // namespace
}  // namespace uvms
