#include "plant/uvms_model.h"

#include <stdexcept>
#include <string>

#include "plant/algorithm/cholesky.h"
#include "plant/algorithm/crba.h"
#include "plant/algorithm/energy.h"
#include "plant/algorithm/rnea.h"
#include "plant/algorithm/tree_kinematics.h"
#include "plant/kinematics.h"

namespace uvms {
namespace {

// The tree's kinematics at xi, the vehicle's attitude taken from it.
internal::TreeKinematics KinematicsAt(const internal::Tree& tree, const DofVector& xi,
                                      const CurrentSample& current) {
  return internal::ComputeTreeKinematics(tree, xi, RotationZyx(xi[3], xi[4], xi[5]), current);
}

}  // namespace

UvmsModel::UvmsModel(const ModelParameters& parameters)
    : parameters_(ApplyRigidSwitch(parameters)), tree_(internal::MakeTree(parameters_)) {}

DofMatrix UvmsModel::MassMatrix(const DofVector& xi) const {
  const CurrentSample still;
  return internal::CompositeRigidBody(tree_, KinematicsAt(tree_, xi, still));
}

DofVector UvmsModel::InverseDynamics(const DofVector& xi, const DofVector& zeta,
                                     const DofVector& zeta_dot,
                                     const CurrentSample& current) const {
  return internal::RecursiveNewtonEuler(tree_, KinematicsAt(tree_, xi, current), zeta, zeta_dot,
                                        current, true, nullptr);
}

DofVector UvmsModel::InverseDynamics(const VehicleAttitude& attitude, const DofVector& xi,
                                     const DofVector& zeta, const DofVector& zeta_dot,
                                     const CurrentSample& current) const {
  return internal::RecursiveNewtonEuler(
      tree_, internal::ComputeTreeKinematics(tree_, xi, attitude.R_EV, current), zeta, zeta_dot,
      current, true, nullptr);
}

DofVector UvmsModel::Bias(const DofVector& xi, const DofVector& zeta,
                          const CurrentSample& current) const {
  return internal::RecursiveNewtonEuler(tree_, KinematicsAt(tree_, xi, current), zeta,
                                        DofVector::Zero(num_dof()), current, true, nullptr);
}

DynamicsTerms UvmsModel::BiasTerms(const DofVector& xi, const DofVector& zeta,
                                   const CurrentSample& current) const {
  DynamicsTerms terms;
  const internal::TreeKinematics kinematics = KinematicsAt(tree_, xi, current);
  const DofVector zero = DofVector::Zero(num_dof());
  internal::RecursiveNewtonEuler(tree_, kinematics, zeta, zero, current, true, &terms);
  internal::RecursiveNewtonEuler(tree_, kinematics, zeta, zero, current, false, &terms);
  return terms;
}

DofVector UvmsModel::Restoring(const DofVector& xi) const {
  DynamicsTerms terms;
  const CurrentSample still;
  const DofVector zero = DofVector::Zero(num_dof());
  internal::RecursiveNewtonEuler(tree_, KinematicsAt(tree_, xi, still), zero, zero, still, false,
                                 &terms);
  return terms.restoring;
}

DofVector UvmsModel::ForwardDynamics(const DofVector& xi, const DofVector& zeta,
                                     const DofVector& tau, const CurrentSample& current) const {
  // One set of joint transforms serves both the mass matrix and the bias.
  const internal::TreeKinematics kinematics = KinematicsAt(tree_, xi, current);
  const DofVector bias = internal::RecursiveNewtonEuler(
      tree_, kinematics, zeta, DofVector::Zero(num_dof()), current, true, nullptr);
  return internal::SolveSymmetricPositiveDefinite(internal::CompositeRigidBody(tree_, kinematics),
                                                  tau - bias);
}

double UvmsModel::KineticEnergy(const DofVector& xi, const DofVector& zeta,
                                const CurrentSample& current) const {
  return internal::KineticEnergy(tree_, xi, zeta, current);
}

double UvmsModel::PotentialEnergy(const DofVector& xi) const {
  return internal::PotentialEnergy(tree_, xi);
}

void UvmsModel::BodyPose(const DofVector& xi, int body, Matrix3* R_EB, Vector3* p_EB_E) const {
  if (body < 0 || body >= num_bodies()) {
    throw std::out_of_range("body index " + std::to_string(body) + " not in [0, " +
                            std::to_string(num_joints()) + "]");
  }
  internal::ComputeBodyPose(tree_, xi, body, R_EB, p_EB_E);
}

void UvmsModel::EndEffectorPose(const DofVector& xi, Matrix3* R_EB, Vector3* p_EE_E) const {
  Vector3 origin;
  BodyPose(xi, num_joints(), R_EB, &origin);
  *p_EE_E = origin + *R_EB * parameters_.end_effector_m;
}

}  // namespace uvms
