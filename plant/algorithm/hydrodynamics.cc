#include "plant/algorithm/hydrodynamics.h"

#include <cmath>

namespace uvms::internal {
namespace {

// The fluid at `point_m` of body b (its frame): a uniform flow from the vehicle's sample, a
// space-varying one sampled there.
void FluidAt(const TreeKinematics& kinematics, const CurrentSample& current,
             const FluidSamples& fluid, int b, const Vector3& point_m, Vector3* v_E, Vector3* a_E) {
  if (b > 0 && !current.varies_in_space()) {
    *v_E = fluid.v_E[0];
    *a_E = fluid.a_E[0];
  } else {
    current.At(kinematics.p_EB_E[b] + kinematics.R_EB[b] * point_m, v_E, a_E);
  }
}

}  // namespace

void SampleFluid(const Tree& tree, const TreeKinematics& kinematics, const CurrentSample& current,
                 FluidSamples* fluid) {
  FluidAt(kinematics, current, *fluid, 0, Vector3::Zero(), &fluid->v_E[0], &fluid->a_E[0]);
  for (int b = 1; b <= tree.num_joints; ++b) {
    if (tree.has_strip[b - 1] || (tree.froude_krylov && tree.bodies[b].displaced_mass_kg != 0.0)) {
      FluidAt(kinematics, current, *fluid, b, tree.flow_point_m[b], &fluid->v_E[b], &fluid->a_E[b]);
    }
  }
}

Vector6 AddVehicleHydrodynamics(const Tree& tree, const Matrix3& R_EV, const DofVector& zeta,
                                const DofVector& zeta_dot, const FluidSamples& fluid, bool add_drag,
                                Spatial* f_0) {
  const Vector3& v_c_E = fluid.v_E[0];
  const Vector3& a_c_E = fluid.a_E[0];
  const Vector3 v_c_V = R_EV.transpose() * v_c_E;
  const Vector3 omega = zeta.segment<3>(3);
  Vector6 nu_r = zeta.head<6>();
  nu_r.head<3>() -= v_c_V;
  Vector6 nu_c_dot = Vector6::Zero();
  nu_c_dot.head<3>() = R_EV.transpose() * a_c_E - omega.cross(v_c_V);
  const Matrix6& M_A = tree.added_mass;
  const Vector6 added = M_A * (zeta_dot.head<6>() - nu_c_dot);
  const Spatial munk = CrossForce(ToSpatial(nu_r), ToSpatial(M_A * nu_r));
  // The linear part is skipped when D_l = 0, so that a model without it computes exactly what it
  // did before.
  Vector6 drag = tree.quadratic_drag.cwiseProduct(nu_r.cwiseAbs()).cwiseProduct(nu_r);
  if (tree.has_linear_drag) drag += tree.linear_drag.cwiseProduct(nu_r);
  f_0->lin += added.head<3>() + munk.lin;
  f_0->ang += added.tail<3>() + munk.ang;
  if (add_drag) {
    f_0->lin += drag.head<3>();
    f_0->ang += drag.tail<3>();
  }
  return drag;
}

void AddStripForces(const Tree& tree, const TreeKinematics& kinematics, const Spatial* v,
                    const Spatial* a, const FluidSamples& fluid, bool add_drag, Spatial* f,
                    Spatial* strip_drag) {
  for (int i = 0; i < tree.num_joints; ++i) {
    if (!tree.has_strip[i]) continue;
    const Strip& strip = tree.strips[i];
    const int b = i + 1;
    const Matrix3& R = kinematics.R_EB[b];
    const Vector3 v_f = R.transpose() * fluid.v_E[b];
    const Spatial v_r{v[b].lin - v_f, v[b].ang};
    Vector6 a_r;
    a_r << a[b].lin - (R.transpose() * fluid.a_E[b] - v[b].ang.cross(v_f)), a[b].ang;
    const Spatial added = ToSpatial(strip.added_mass * a_r);
    const Spatial munk = CrossForce(v_r, ToSpatial(strip.added_mass * ToVector(v_r)));
    f[b].lin += added.lin + munk.lin;
    f[b].ang += added.ang + munk.ang;
    Spatial& d = strip_drag[b];
    for (int j = 0; j < strip.num_points; ++j) {
      const Vector3& r = strip.points_m[j];
      const Vector3 u = v_r.lin + v_r.ang.cross(r);
      const double u_a = strip.axis.dot(u);
      const Vector3 u_n = u - u_a * strip.axis;
      const Vector3 force =
          strip.weights_m[j] * (strip.cross_drag_kgpm2 * u_n.norm() * u_n +
                                strip.axial_drag_kgpm2 * std::abs(u_a) * u_a * strip.axis);
      d.lin += force;
      d.ang += r.cross(force);
    }
    if (add_drag) {
      f[b].lin += d.lin;
      f[b].ang += d.ang;
    }
  }
}

void AddFroudeKrylov(const Tree& tree, const TreeKinematics& kinematics,
                     const CurrentSample& current, const FluidSamples& fluid, Spatial* f) {
  for (int b = 0; b <= tree.num_joints; ++b) {
    const Body& body = tree.bodies[b];
    if (body.displaced_mass_kg == 0.0) continue;
    Vector3 v_B_E, a_B_E = fluid.a_E[b];
    if (body.center_of_buoyancy_m != tree.flow_point_m[b]) {
      FluidAt(kinematics, current, fluid, b, body.center_of_buoyancy_m, &v_B_E, &a_B_E);
    }
    const Vector3 force = body.displaced_mass_kg * (kinematics.R_EB[b].transpose() * a_B_E);
    f[b].lin -= force;
    f[b].ang -= body.center_of_buoyancy_m.cross(force);
  }
}

}  // namespace uvms::internal
