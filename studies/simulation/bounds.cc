#include "studies/simulation/bounds.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/json_output.h"
#include "common/json_reader.h"
#include "plant/dof_vocabulary.h"
#include "plant/kinematics.h"
#include "plant/random.h"
#include "studies/analysis/statistics.h"
#include "studies/simulation/trial.h"

namespace uvms {
namespace {

/// (6 + n) x 3.
using DofMatrixX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxDof, 3>;

/// d(J(xi) zeta)/d(phi, theta, psi): how an attitude error moves xi_dot = J zeta.
/// With R = Rz(psi) Ry(theta) Rx(phi) and dRx/dphi = Rx S(e_x), dRy/dtheta = Ry S(e_y),
/// dRz/dpsi = S(e_z) Rz; T(phi, theta) as in plant/kinematics.cc.
DofMatrixX3 AttitudeDerivativeOfXiDot(const DofVector& xi, const DofVector& zeta) {
  const double phi = xi[3], theta = xi[4], psi = xi[5];
  const Matrix3 R = RotationZyx(phi, theta, psi);
  const Matrix3 Rx = Eigen::AngleAxisd(phi, Vector3::UnitX()).toRotationMatrix();
  const Vector3 v = zeta.head<3>();
  const double q = zeta[4], r = zeta[5];
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta), tt = st / ct, sec2 = 1.0 / (ct * ct);
  DofMatrixX3 D = DofMatrixX3::Zero(xi.size(), 3);
  D.block<3, 1>(0, 0) = R * Vector3::UnitX().cross(v);
  D.block<3, 1>(0, 1) = R * Rx.transpose() * Vector3::UnitY().cross(Rx * v);
  D.block<3, 1>(0, 2) = Vector3::UnitZ().cross(R * v);
  D.block<3, 1>(3, 0) << cf * tt * q - sf * tt * r, -sf * q - cf * r, (cf * q - sf * r) / ct;
  D.block<3, 1>(3, 1) << (sf * q + cf * r) * sec2, 0.0, (sf * q + cf * r) * st * sec2;
  return D;
}

/// The sorted sample's p50, p99 and max, entry by entry over the DOFs.
struct PooledQuantiles {
  DofVector p50, p99, max;
};

PooledQuantiles Pool(std::vector<std::vector<double>>* per_dof) {
  const int n = static_cast<int>(per_dof->size());
  PooledQuantiles q{DofVector(n), DofVector(n), DofVector(n)};
  for (int i = 0; i < n; ++i) {
    std::vector<double>& x = (*per_dof)[i];
    std::sort(x.begin(), x.end());
    q.p50[i] = Quantile(x, 0.50);
    q.p99[i] = Quantile(x, 0.99);
    q.max[i] = x.empty() ? std::nan("") : x.back();
  }
  return q;
}

}  // namespace

std::vector<std::string> DisturbanceUnits(int num_dof) {
  // d is an acceleration in xi coordinates: xi's unit per second squared.
  std::vector<std::string> out;
  for (int i = 0; i < num_dof; ++i) out.push_back(std::string(DofUnit(i)) + "/s^2");
  return out;
}

BodyReference BodyReferenceOf(const Reference& reference) {
  BodyReference body;
  body.zeta = ZetaFromXiDot(reference.xi_d, reference.xi_d_dot);
  body.zeta_dot =
      ZetaFromXiDot(reference.xi_d,
                    reference.xi_d_ddot - KinematicJacobianDotTimesZeta(reference.xi_d, body.zeta));
  return body;
}

DofVector MatchedDisturbance(const UvmsModel& plant, const UvmsModel& nominal,
                             const Reference& reference, const CurrentSample& current) {
  const DofVector& xi = reference.xi_d;
  if (IsNearEulerSingularity(xi)) {
    throw std::domain_error(
        "the reference reaches the Euler singularity (theta = " + FormatNumber(xi[4]) + " rad)");
  }
  const BodyReference body = BodyReferenceOf(reference);
  const DofVector tau_true = plant.InverseDynamics(xi, body.zeta, body.zeta_dot, current);
  const DofVector tau_nominal = nominal.InverseDynamics(xi, body.zeta, body.zeta_dot);
  const DofVector acceleration = nominal.MassMatrix(xi).llt().solve(tau_true - tau_nominal);
  return XiDot(xi, acceleration);
}

std::vector<DofVector> DisturbanceAlongReference(const Study& study, const UvmsModel& plant,
                                                 const UvmsModel& nominal,
                                                 const OceanCurrent* current,
                                                 const FlowField* waves) {
  const std::int64_t n = study.num_samples();
  std::vector<DofVector> d;
  d.reserve(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / study.control_rate_hz;
    CurrentSample sample = current != nullptr ? current->Sample(t) : CurrentSample{};
    sample.field = waves;
    sample.time_s = t;
    try {
      d.push_back(MatchedDisturbance(plant, nominal, study.trajectory.Evaluate(t), sample));
    } catch (const std::domain_error& e) {
      throw std::domain_error("t = " + FormatNumber(t) + " s: " + e.what());
    }
  }
  return d;
}

DofVector SurfaceNoiseStd(const Reference& reference, const DofVector& c,
                          const DofVector& xi_noise_std, const DofVector& zeta_noise_std) {
  const DofVector& xi = reference.xi_d;
  // ds/dxi_m = -(diag(c) + d(J zeta_d)/dxi): on the attitude rows the slope and the rotation act
  // on the same noise n_xi,k, so they add before squaring.
  DofMatrix S_xi = c.asDiagonal();
  S_xi.middleCols<3>(3) += AttitudeDerivativeOfXiDot(xi, BodyReferenceOf(reference).zeta);
  const DofVector variance = S_xi.cwiseAbs2() * xi_noise_std.cwiseAbs2() +
                             KinematicJacobian(xi).cwiseAbs2() * zeta_noise_std.cwiseAbs2();
  return variance.cwiseSqrt();
}

std::string TrialDisturbanceBytes(const Study& study, const TrialRunner& runner,
                                  std::int64_t trial) {
  std::unique_ptr<const UvmsModel> perturbed;
  if (study.realism.mismatch_enabled) {
    perturbed = std::make_unique<const UvmsModel>(runner.NominalParameters(trial));
  }
  const UvmsModel& nominal = perturbed ? *perturbed : runner.plant();
  const OceanCurrent current(
      study.current, study.duration_s,
      RandomStream(study.seed, static_cast<std::uint64_t>(trial), RandomPurpose::kOceanCurrent));
  const std::optional<WaveField> waves = TrialWaves(study, trial);
  const std::vector<DofVector> d = DisturbanceAlongReference(study, runner.plant(), nominal,
                                                             &current, waves ? &*waves : nullptr);
  const std::size_t sample_bytes =
      static_cast<std::size_t>(runner.plant().num_dof()) * sizeof(double);
  std::string bytes(d.size() * sample_bytes, '\0');
  for (std::size_t k = 0; k < d.size(); ++k) {
    const DofVector magnitude = d[k].cwiseAbs();
    std::memcpy(bytes.data() + k * sample_bytes, magnitude.data(), sample_bytes);
  }
  return bytes;
}

DisturbanceBounds PoolDisturbanceBounds(const Study& study,
                                        const std::vector<std::string>& per_trial) {
  const std::int64_t n = study.num_samples();
  DisturbanceBounds bounds;
  bounds.study = study.name;
  bounds.source = study.source;
  bounds.trials = static_cast<std::int64_t>(per_trial.size());
  bounds.samples_per_trial = n;
  bounds.dofs = study.Vocabulary();
  const int num_dof = bounds.dofs.size();
  const std::size_t sample_bytes = static_cast<std::size_t>(num_dof) * sizeof(double);
  const std::int64_t trials = bounds.trials;

  std::vector<std::vector<double>> pooled(num_dof);
  for (std::vector<double>& x : pooled) x.reserve(static_cast<std::size_t>(trials * n));
  for (const std::string& bytes : per_trial) {
    DofVector trial_max = DofVector::Zero(num_dof);
    for (std::size_t k = 0; k < bytes.size() / sample_bytes; ++k) {
      DofVector magnitude(num_dof);
      std::memcpy(magnitude.data(), bytes.data() + k * sample_bytes, sample_bytes);
      trial_max = trial_max.cwiseMax(magnitude);
      for (int i = 0; i < num_dof; ++i) pooled[i].push_back(magnitude[i]);
    }
    bounds.d_abs_max_per_trial.push_back(trial_max);
  }
  const PooledQuantiles d = Pool(&pooled);
  bounds.d_abs_p50 = d.p50;
  bounds.d_abs_p99 = d.p99;
  bounds.d_abs_max = d.max;

  for (const ControllerSpec& spec : study.controllers) {
    const auto c = spec.params().find("c");
    if (c == spec.params().end() || !c->is_array() || c->size() != std::size_t(num_dof)) continue;
    SurfaceNoise noise{.label = spec.label, .c = DofVector(num_dof), .p50 = {}, .max = {}};
    for (int i = 0; i < num_dof; ++i) noise.c[i] = (*c)[i].get<double>();
    bounds.sigma_s.push_back(noise);
  }
  bounds.sigma_s.push_back(
      SurfaceNoise{.label = "c=1", .c = DofVector::Ones(num_dof), .p50 = {}, .max = {}});
  const RealismOptions realism = study.realism.ForModel(num_dof, study.source);
  for (SurfaceNoise& noise : bounds.sigma_s) {
    noise.p50 = DofVector::Zero(num_dof);
    noise.max = DofVector::Zero(num_dof);
    if (!realism.noise_enabled) continue;
    std::vector<std::vector<double>> samples(num_dof);
    for (std::int64_t k = 0; k < n; ++k) {
      const Reference point =
          study.trajectory.Evaluate(static_cast<double>(k) / study.control_rate_hz);
      const DofVector sigma =
          SurfaceNoiseStd(point, noise.c, realism.xi_noise_std, realism.zeta_noise_std);
      for (int i = 0; i < num_dof; ++i) samples[i].push_back(sigma[i]);
    }
    const PooledQuantiles q = Pool(&samples);
    noise.p50 = q.p50;
    noise.max = q.max;
  }
  return bounds;
}

nlohmann::json ToJson(const DisturbanceBounds& bounds) {
  nlohmann::json per_trial = nlohmann::json::array();
  for (const DofVector& m : bounds.d_abs_max_per_trial) per_trial.push_back(ToJsonArray(m));
  nlohmann::json sigma_s = nlohmann::json::object();
  for (const SurfaceNoise& noise : bounds.sigma_s) {
    sigma_s[noise.label] = {{"c", ToJsonArray(noise.c)},
                            {"p50", ToJsonArray(noise.p50)},
                            {"max", ToJsonArray(noise.max)}};
  }
  return {
      {"schema", "uvmsbench.bounds/1"},
      {"study", bounds.study},
      {"source", bounds.source},
      {"trials", bounds.trials},
      {"samples_per_trial", bounds.samples_per_trial},
      {"dofs", bounds.dofs.dof_names},
      {"units", DisturbanceUnits(bounds.dofs.size())},
      {"d_abs",
       {{"p50", ToJsonArray(bounds.d_abs_p50)},
        {"p99", ToJsonArray(bounds.d_abs_p99)},
        {"max", ToJsonArray(bounds.d_abs_max)}}},
      {"d_abs_max_per_trial", per_trial},
      {"sigma_s", sigma_s},
      {"formula", "d = J Mhat^-1 (tau_true - tau_nominal) along the reference"},
  };
}

std::string FormatDisturbanceBounds(const DisturbanceBounds& bounds) {
  // sigma_s always ends with "c=1", so the first entry is a study controller when there is one.
  const SurfaceNoise& noise = bounds.sigma_s.front();
  std::ostringstream out;
  out << "bounds: study " << bounds.study << " (" << bounds.source << "), " << bounds.trials
      << " trials x " << bounds.samples_per_trial
      << " samples; d = J Mhat^-1 (tau_true - tau_nominal) along the reference\n";
  char line[160];
  std::snprintf(line, sizeof line, "%-6s %-8s %11s %11s %11s   %-7s %s\n", "dof", "unit", "p50|d|",
                "p99|d|", "max|d|", "", ("sigma_s p50 (" + noise.label + ")").c_str());
  out << line;
  const std::vector<std::string> units = DisturbanceUnits(bounds.dofs.size());
  for (int i = 0; i < bounds.dofs.size(); ++i) {
    const std::string s_unit = std::string(DofUnit(i)) + "/s";  // s is a rate of xi
    std::snprintf(line, sizeof line, "%-6s %-8s %11.4e %11.4e %11.4e   %-7s %11.4e\n",
                  bounds.dofs.dof_names[i].c_str(), units[i].c_str(), bounds.d_abs_p50[i],
                  bounds.d_abs_p99[i], bounds.d_abs_max[i], s_unit.c_str(), noise.p50[i]);
    out << line;
  }
  return out.str();
}

}  // namespace uvms
