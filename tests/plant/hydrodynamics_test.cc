// The hydrodynamic and hydrostatic terms against textbook formulas computed here, independently
// of the plant's recursion: Fossen's gvect (restoring forces, 2011 eq. 4.6) and m2c (added-mass
// Coriolis, 2011 eq. 6.43 / MSS m2c.m), the restoring forces of the whole tree from the weights
// and buoyancies at their points, the relative-velocity form of the current, and linear plus
// quadratic drag (Fossen 2021, eq. 6.61).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "plant/kinematics.h"
#include "plant/model_parameters.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace hydrodynamics_test {
namespace {

using testing::RandomSamples;

constexpr int kSamples = 200;

Matrix3 Skew(const Vector3& a) {
  Matrix3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

// Fossen's m2c(M, nu): the Coriolis matrix of a 6x6 inertia, written in the MSS toolbox's form.
Matrix6 M2c(const Matrix6& M_in, const Vector6& nu) {
  const Matrix6 M = 0.5 * (M_in + M_in.transpose());
  const Vector3 nu1 = nu.head<3>();
  const Vector3 nu2 = nu.tail<3>();
  const Vector3 dt_dnu1 = M.topLeftCorner<3, 3>() * nu1 + M.topRightCorner<3, 3>() * nu2;
  const Vector3 dt_dnu2 = M.bottomLeftCorner<3, 3>() * nu1 + M.bottomRightCorner<3, 3>() * nu2;
  Matrix6 C = Matrix6::Zero();
  C.topRightCorner<3, 3>() = -Skew(dt_dnu1);
  C.bottomLeftCorner<3, 3>() = -Skew(dt_dnu1);
  C.bottomRightCorner<3, 3>() = -Skew(dt_dnu2);
  return C;
}

// Fossen's gvect(W, B, theta, phi, r_bg, r_bb): restoring forces of a single body in V.
Vector6 Gvect(double W, double B, double theta, double phi, const Vector3& r_g,
              const Vector3& r_b) {
  const double sth = std::sin(theta), cth = std::cos(theta);
  const double sphi = std::sin(phi), cphi = std::cos(phi);
  Vector6 g;
  g << (W - B) * sth, -(W - B) * cth * sphi, -(W - B) * cth * cphi,
      -(r_g.y() * W - r_b.y() * B) * cth * cphi + (r_g.z() * W - r_b.z() * B) * cth * sphi,
      (r_g.z() * W - r_b.z() * B) * sth + (r_g.x() * W - r_b.x() * B) * cth * cphi,
      -(r_g.x() * W - r_b.x() * B) * cth * sphi - (r_g.y() * W - r_b.y() * B) * sth;
  return g;
}

// Poses of the n + 1 bodies from the parameters alone (URDF joint convention, as documented in
// JointParameters), to test BodyPose and to place the weights and buoyancies.
void ChainPoses(const ModelParameters& p, const DofVector& xi, Matrix3 R[kMaxBodies],
                Vector3 position[kMaxBodies]) {
  R[0] = RotationZyx(xi(3), xi(4), xi(5));
  position[0] = xi.head<3>();
  for (int i = 0; i < p.num_joints(); ++i) {
    const JointParameters& joint = p.joints[i];
    const Matrix3 fixed = RotationZyx(joint.rpy_rad(0), joint.rpy_rad(1), joint.rpy_rad(2));
    R[i + 1] = R[i] * fixed * Eigen::AngleAxisd(xi(6 + i), joint.axis).toRotationMatrix();
    position[i + 1] = position[i] + R[i] * joint.origin_m;
  }
}

const BodyParameters& Body(const ModelParameters& p, int b) {
  return b == 0 ? p.vehicle : p.links[b - 1];
}

// The potential of weight and buoyancy, sum_b (B_b z_B,b - W_b z_G,b) in E (z down) [J]. The
// tree is posed with the vehicle at the origin and the translation added as the exactly linear
// (B - W) z, which keeps the finite difference below clear of rounding in |p| ~ 5 m.
double ReferencePotential(const ModelParameters& p, const DofVector& xi) {
  DofVector at_origin = xi;
  at_origin.head<3>().setZero();
  Matrix3 R[kMaxBodies];
  Vector3 position[kMaxBodies];
  ChainPoses(p, at_origin, R, position);
  double potential = 0.0;
  for (int b = 0; b <= p.num_joints(); ++b) {
    const BodyParameters& body = Body(p, b);
    const double W = body.mass_kg * p.gravity_mps2;
    const double B = body.buoyancy_fraction * W;
    potential += B * (position[b] + R[b] * body.center_of_buoyancy_m).z() -
                 W * (position[b] + R[b] * body.center_of_mass_m).z() + (B - W) * xi(2);
  }
  return potential;
}

// g_j = d/ds U(xi + s J(xi) e_j): the generalised restoring force is the gradient of the
// potential along each velocity direction (fourth-order difference, accurate to ~3e-13 of W).
DofVector ReferenceRestoring(const ModelParameters& p, const DofVector& xi) {
  DofVector g(p.num_dof());
  for (int j = 0; j < p.num_dof(); ++j) {
    const DofVector direction = XiDot(xi, DofVector::Unit(p.num_dof(), j));
    g(j) = testing::CentralDerivative(
        [&](double s) { return ReferencePotential(p, xi + s * direction); });
  }
  return g;
}

double TotalWeight(const ModelParameters& p) {
  double W = p.vehicle.mass_kg;
  for (const BodyParameters& link : p.links) W += link.mass_kg;
  return W * p.gravity_mps2;
}

// The paper's model and its rigid switch, and the seeded random arms of 1 to kMaxJoints links.
class RestoringTest : public ::testing::TestWithParam<testing::NamedModel> {
 protected:
  RestoringTest() : parameters_(GetParam().parameters) {}
  ModelParameters parameters_;
};

TEST_P(RestoringTest, BodyPosesFollowTheJointChain) {
  const UvmsModel model(parameters_);
  for (const auto& [xi, zeta, zeta_dot, current] :
       RandomSamples(51, kSamples, parameters_.num_joints())) {
    Matrix3 R[kMaxBodies];
    Vector3 position[kMaxBodies];
    ChainPoses(parameters_, xi, R, position);
    for (int b = 0; b < model.num_bodies(); ++b) {
      Matrix3 R_EB;
      Vector3 p_EB_E;
      model.BodyPose(xi, b, &R_EB, &p_EB_E);
      // A few products of rotations and 5 m positions: 1e-14 relative to 5 m.
      EXPECT_LE((R_EB - R[b]).cwiseAbs().maxCoeff(), 1e-14) << "body " << b;
      EXPECT_LE((p_EB_E - position[b]).cwiseAbs().maxCoeff(), 5e-14) << "body " << b;
    }
  }
}

// The whole tree's g(xi) from the weights and buoyancies at their points, and from the plant's
// own potential energy. Tolerance 1e-10 of the total weight [N, N m per m]: the difference
// carries ~3e-13 of W, the buoyancies cancel weights of ~840 N.
TEST_P(RestoringTest, MatchesWeightsAndBuoyanciesOfEveryBody) {
  const UvmsModel model(parameters_);
  const double tolerance = 1e-10 * TotalWeight(parameters_);
  for (const auto& [xi, zeta, zeta_dot, current] :
       RandomSamples(52, kSamples, parameters_.num_joints())) {
    const DofVector g = model.Restoring(xi);
    EXPECT_LE((g - ReferenceRestoring(parameters_, xi)).cwiseAbs().maxCoeff(), tolerance)
        << "xi = " << xi.transpose() << "\n g = " << g.transpose()
        << "\n expected = " << ReferenceRestoring(parameters_, xi).transpose();
    DofVector from_potential(model.num_dof());
    for (int j = 0; j < model.num_dof(); ++j) {
      const DofVector direction = XiDot(xi, DofVector::Unit(model.num_dof(), j));
      from_potential(j) = testing::CentralDerivative(
          [&, &xi = xi](double s) { return model.PotentialEnergy(xi + s * direction); });
    }
    // PotentialEnergy includes the translation in full: the difference loses eps |W z| / h
    // ~ 1e-9 N to rounding at z ~ 5 m, hence 1e-10 W per metre of |z| in addition.
    EXPECT_LE((g - from_potential).cwiseAbs().maxCoeff(), tolerance * (1.0 + std::abs(xi(2))))
        << "xi = " << xi.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(PaperAndRigid, RestoringTest, ::testing::ValuesIn(testing::PaperModels()),
                         testing::NamedModelName);
INSTANTIATE_TEST_SUITE_P(Chains, RestoringTest, ::testing::ValuesIn(testing::ChainModels()),
                         testing::NamedModelName);

// The vehicle alone, off neutral and with its CoB off the vertical through the CoG so that every
// term of Fossen's gvect is active; the links made neutral with CoB = CoM contribute nothing.
// Tolerance 1e-13 of W: a few products of O(1) trigonometric values and W.
TEST(FossenRestoringTest, VehicleAloneMatchesGvect) {
  ModelParameters p = testing::WithNeutralLinks(testing::PaperParameters());
  p.vehicle.buoyancy_fraction = 1.07;
  p.vehicle.center_of_buoyancy_m = Vector3(0.02, -0.013, -0.05);
  const UvmsModel model(p);
  const double W = p.vehicle.mass_kg * p.gravity_mps2;
  const double B = p.vehicle.buoyancy_fraction * W;
  for (const auto& [xi, zeta, zeta_dot, current] : RandomSamples(53, kSamples, p.num_joints())) {
    DofVector expected = DofVector::Zero(p.num_dof());
    expected.head<6>() = Gvect(W, B, xi(4), xi(3), Vector3::Zero(), p.vehicle.center_of_buoyancy_m);
    EXPECT_LE((model.Restoring(xi) - expected).cwiseAbs().maxCoeff(), 1e-13 * W)
        << "xi = " << xi.transpose() << "\n g = " << model.Restoring(xi).transpose()
        << "\n gvect = " << expected.transpose();
  }
}

// Parameters with and without added mass, otherwise equal: their difference isolates the
// added-mass terms.
struct AddedMassPair {
  UvmsModel with;
  UvmsModel without;
  Matrix6 added_mass;
};

AddedMassPair MakePair(const Matrix6& added_mass) {
  ModelParameters p = testing::PaperParameters();
  p.added_mass = added_mass;
  ModelParameters q = p;
  q.added_mass.setZero();
  return {UvmsModel(p), UvmsModel(q), added_mass};
}

// The paper's diagonal M_A (its Munk moment comes from the differences of the diagonal), and a
// full symmetric positive definite one that also exercises the coupling blocks M12, M21.
std::vector<Matrix6> AddedMassCases() {
  const Matrix6 paper = testing::PaperParameters().added_mass;
  std::mt19937_64 rng(54);
  Matrix6 G;
  for (int i = 0; i < 6; ++i) G.col(i) = testing::RandomVector(rng, Vector6::Constant(3.0));
  return {paper, Matrix6(paper + G * G.transpose())};
}

// Kirchhoff's added-mass Coriolis, vehicle on the root: at zero acceleration and no current the
// two models' inertial biases differ by [C_A(nu) nu; 0] whatever the arm does. Tolerance 1e-12
// of the larger bias: the difference of two O(|bias|) numbers.
TEST(AddedMassTest, CoriolisMatchesFossenM2c) {
  for (const Matrix6& added_mass : AddedMassCases()) {
    const AddedMassPair pair = MakePair(added_mass);
    for (const auto& [xi, zeta, zeta_dot, current] :
         RandomSamples(55, kSamples, pair.with.num_joints())) {
      const DofVector with = pair.with.BiasTerms(xi, zeta).inertial_bias;
      const DofVector without = pair.without.BiasTerms(xi, zeta).inertial_bias;
      const Vector6 nu = zeta.head<6>();
      DofVector expected = DofVector::Zero(pair.with.num_dof());
      expected.head<6>() = M2c(added_mass, nu) * nu;
      const double scale =
          std::max({1.0, with.cwiseAbs().maxCoeff(), without.cwiseAbs().maxCoeff()});
      EXPECT_LE((with - without - expected).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << "xi = " << xi.transpose() << "\n difference = " << (with - without).transpose()
          << "\n m2c = " << expected.transpose();
    }
  }
}

TEST(AddedMassTest, EntersTheMassMatrixOnTheVehicleBlock) {
  for (const Matrix6& added_mass : AddedMassCases()) {
    const AddedMassPair pair = MakePair(added_mass);
    for (const auto& [xi, zeta, zeta_dot, current] :
         RandomSamples(56, kSamples, pair.with.num_joints())) {
      DofMatrix expected = pair.without.MassMatrix(xi);
      expected.topLeftCorner<6, 6>() += added_mass;
      // 1e-14 of |M|: one addition per entry.
      EXPECT_LE((pair.with.MassMatrix(xi) - expected).cwiseAbs().maxCoeff(),
                1e-14 * expected.cwiseAbs().maxCoeff());
    }
  }
}

// The current as the vehicle sees it: nu_c = [R^T v_c; 0], its body-frame derivative
// nu_c_dot = [R^T a_c - omega x R^T v_c; 0] (the rotation term of the body-frame rate) and the
// relative velocity nu_r = nu - nu_c.
struct RelativeFlow {
  Vector6 nu_c = Vector6::Zero();
  Vector6 nu_c_dot = Vector6::Zero();
  Vector6 nu_r = Vector6::Zero();
};

RelativeFlow Flow(const DofVector& xi, const DofVector& zeta, const CurrentSample& current) {
  const Matrix3 R = RotationZyx(xi(3), xi(4), xi(5));
  RelativeFlow flow;
  flow.nu_c.head<3>() = R.transpose() * current.velocity_E;
  flow.nu_c_dot.head<3>() =
      R.transpose() * current.acceleration_E - zeta.segment<3>(3).cross(flow.nu_c.head<3>());
  flow.nu_r = zeta.head<6>() - flow.nu_c;
  return flow;
}

// With a uniform current the added-mass terms see the relative velocity:
//   M_A (nu_dot - nu_c_dot) + C_A(nu_r) nu_r,  nu_r = nu - nu_c,
// while the rigid bodies do not feel the current at all. Tolerance as for m2c above.
TEST(CurrentTest, AddedMassSeesRelativeVelocityAndAcceleration) {
  for (const Matrix6& added_mass : AddedMassCases()) {
    const AddedMassPair pair = MakePair(added_mass);
    for (const auto& [xi, zeta, zeta_dot, current] :
         RandomSamples(57, kSamples, pair.with.num_joints())) {
      const RelativeFlow flow = Flow(xi, zeta, current);

      const DofVector with = pair.with.BiasTerms(xi, zeta, current).inertial_bias;
      const DofVector rigid = pair.without.BiasTerms(xi, zeta).inertial_bias;
      DofVector expected = DofVector::Zero(pair.with.num_dof());
      expected.head<6>() = -added_mass * flow.nu_c_dot + M2c(added_mass, flow.nu_r) * flow.nu_r;
      const double scale = std::max({1.0, with.cwiseAbs().maxCoeff(), rigid.cwiseAbs().maxCoeff()});
      EXPECT_LE((with - rigid - expected).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << "xi = " << xi.transpose();
      EXPECT_LE(
          (pair.without.BiasTerms(xi, zeta, current).inertial_bias - rigid).cwiseAbs().maxCoeff(),
          1e-14 * scale)
          << "a body without added mass feels the current";
    }
  }
}

// The drag depends on nu_r alone: the bias at nu with current v_c has the drag of nu_r without
// current, and that is diag(d_i |nu_r,i|) nu_r. Tolerance 1e-14 of |drag|: the same products,
// nu_r formed once inside the plant and once here.
TEST(CurrentTest, DragSeesRelativeVelocity) {
  for (const char* file : {"paper_uvms.json", "realistic_uvms.json"}) {
    SCOPED_TRACE(file);
    const ModelParameters p = LoadModelParameters(
        (std::filesystem::path(DefaultModelPath()).parent_path() / file).string());
    const UvmsModel model(p);
    for (const auto& [xi, zeta, zeta_dot, current] :
         RandomSamples(58, kSamples, model.num_joints())) {
      const RelativeFlow flow = Flow(xi, zeta, current);
      DofVector zeta_r = zeta;
      zeta_r.head<6>() = flow.nu_r;
      DofVector expected = DofVector::Zero(model.num_dof());
      expected.head<6>() =
          p.quadratic_drag.cwiseProduct(zeta_r.head<6>().cwiseAbs()).cwiseProduct(zeta_r.head<6>());
      const DofVector drag = model.BiasTerms(xi, zeta, current).drag;
      const double scale = std::max(1e-3, expected.cwiseAbs().maxCoeff());
      EXPECT_LE((drag - expected).cwiseAbs().maxCoeff(), 1e-14 * scale)
          << "xi = " << xi.transpose();
      EXPECT_LE((drag - model.BiasTerms(xi, zeta_r).drag).cwiseAbs().maxCoeff(), 1e-14 * scale)
          << "xi = " << xi.transpose();
      // Dissipative: the drag's power on the relative motion is never negative.
      EXPECT_GE(zeta_r.dot(drag), 0.0);
    }
  }
}

ModelParameters HeavyParameters() {
  return LoadModelParameters(
      (std::filesystem::path(DefaultModelPath()).parent_path() / "bluerov2_heavy.json").string());
}

// Linear plus quadratic damping, D(nu_r) = D_l + D_n(nu_r) with D_l = diag(X_u, Y_v, Z_w, K_p,
// M_q, N_r) and D_n = diag(X_u|u| |u_r|, ..., N_r|r| |r_r|) (Fossen 2021, eq. 6.61, the form von
// Benzon et al. 2022 use), formed here as the matrix and applied to nu_r, on the BlueROV2
// Heavy's coefficients (Table A1), with current. Tolerance 1e-14 of |drag| as for the quadratic
// drag above: the same products, summed in another order.
TEST(LinearDragTest, MatchesFossensLinearPlusQuadraticDamping) {
  const ModelParameters p = HeavyParameters();
  ASSERT_NE(p.linear_drag, Vector6::Zero());
  const UvmsModel model(p);
  for (const auto& [xi, zeta, zeta_dot, current] :
       RandomSamples(60, kSamples, model.num_joints())) {
    const RelativeFlow flow = Flow(xi, zeta, current);
    const Matrix6 D = Matrix6(p.linear_drag.asDiagonal()) +
                      Matrix6(p.quadratic_drag.cwiseProduct(flow.nu_r.cwiseAbs()).asDiagonal());
    DofVector expected = DofVector::Zero(model.num_dof());
    expected.head<6>() = D * flow.nu_r;
    const DofVector drag = model.BiasTerms(xi, zeta, current).drag;
    const double scale = std::max(1e-3, expected.cwiseAbs().maxCoeff());
    EXPECT_LE((drag - expected).cwiseAbs().maxCoeff(), 1e-14 * scale) << "xi = " << xi.transpose();
    // Dissipative: nu_r^T D nu_r >= 0, D_l and D_n both non-negative diagonals.
    DofVector zeta_r = zeta;
    zeta_r.head<6>() = flow.nu_r;
    EXPECT_GE(zeta_r.dot(drag), 0.0);
  }
}

// Linear drag alone is exactly D_l nu_r; it enters the bias and so the forward dynamics (here:
// the bias of the model with it minus the bias without it is D_l nu_r, to rounding of the bias).
TEST(LinearDragTest, EntersTheBiasAsDlNuR) {
  ModelParameters linear_only = HeavyParameters();
  linear_only.quadratic_drag.setZero();
  ModelParameters dragless = linear_only;
  dragless.linear_drag.setZero();
  const UvmsModel with(linear_only), without(dragless);
  for (const auto& [xi, zeta, zeta_dot, current] : RandomSamples(61, kSamples, with.num_joints())) {
    const RelativeFlow flow = Flow(xi, zeta, current);
    const Vector6 expected = linear_only.linear_drag.cwiseProduct(flow.nu_r);
    EXPECT_EQ(with.BiasTerms(xi, zeta, current).drag.head<6>(), expected);
    EXPECT_EQ(without.BiasTerms(xi, zeta, current).drag, DofVector::Zero(without.num_dof()));
    const DofVector difference = with.Bias(xi, zeta, current) - without.Bias(xi, zeta, current);
    const double scale = std::max(1.0, with.Bias(xi, zeta, current).cwiseAbs().maxCoeff());
    EXPECT_LE((difference.head<6>() - expected).cwiseAbs().maxCoeff(), 1e-14 * scale);
    EXPECT_LE(difference.tail(with.num_joints()).cwiseAbs().maxCoeff(), 1e-14 * scale);
  }
}

// KE = 1/2 zeta^T M_RB zeta + 1/2 nu_r^T M_A nu_r, the fluid's energy moving with nu_r.
TEST(CurrentTest, KineticEnergyCountsTheFluidInRelativeMotion) {
  for (const Matrix6& added_mass : AddedMassCases()) {
    const AddedMassPair pair = MakePair(added_mass);
    for (const auto& [xi, zeta, zeta_dot, current] :
         RandomSamples(59, kSamples, pair.with.num_joints())) {
      const RelativeFlow flow = Flow(xi, zeta, current);
      const double expected = 0.5 * zeta.dot(pair.without.MassMatrix(xi) * zeta) +
                              0.5 * flow.nu_r.dot(added_mass * flow.nu_r);
      // 1e-14 relative: sums of positive terms.
      EXPECT_NEAR(pair.with.KineticEnergy(xi, zeta, current), expected, 1e-14 * expected);
    }
  }
}

}  // namespace
}  // namespace hydrodynamics_test
}  // namespace uvms
