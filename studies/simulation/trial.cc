#include "studies/simulation/trial.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "plant/kinematics.h"
#include "plant/random.h"

namespace uvms {
namespace {

std::string FormatTime(double t) {
  std::ostringstream out;
  out << t;
  return out.str();
}

bool AllFinite(const PlantState& x) { return x.xi.allFinite() && x.zeta.allFinite(); }

}  // namespace

TrialRunner::TrialRunner(const Study& study, const ControllerRegistry& registry)
    : study_(study),
      registry_(registry),
      plant_(std::make_shared<const UvmsModel>(study.plant)) {}

ModelParameters TrialRunner::NominalParameters(std::int64_t trial) const {
  ModelParameters p = study_.plant;
  if (!study_.realism.mismatch_enabled) return p;
  RandomStream stream(study_.seed, static_cast<std::uint64_t>(trial),
                      RandomPurpose::kModelMismatch);
  const double spread = study_.realism.mismatch_spread;
  // Fixed draw order, so that a trial's nominal model never depends on anything but its key.
  const auto factor = [&]() { return 1.0 + spread * (2.0 * stream.NextUniform() - 1.0); };
  p.vehicle.mass_kg *= factor();
  p.vehicle.inertia_kgm2 *= factor();
  for (int i = 0; i < 6; ++i) p.added_mass(i, i) *= factor();
  for (int i = 0; i < 6; ++i) p.quadratic_drag[i] *= factor();
  for (BodyParameters& link : p.links) {
    link.mass_kg *= factor();
    link.inertia_kgm2 *= factor();
  }
  return p;
}

TrialResult TrialRunner::Run(std::size_t controller_index, std::int64_t trial,
                             TrialRecording* recording) const {
  const auto start = std::chrono::steady_clock::now();
  const ControllerSpec& spec = study_.controllers.at(controller_index);
  TrialResult result;
  result.controller = controller_index;
  result.trial = trial;

  const std::shared_ptr<const UvmsModel> nominal =
      study_.realism.mismatch_enabled ? std::make_shared<const UvmsModel>(NominalParameters(trial))
                                      : plant_;
  const std::unique_ptr<Controller> controller =
      registry_.Create(spec.name, spec.params, nominal, study_.source,
                       "/controllers/" + std::to_string(controller_index) + "/params");
  const OceanCurrent current(
      study_.current, study_.duration_s,
      RandomStream(study_.seed, static_cast<std::uint64_t>(trial), RandomPurpose::kOceanCurrent));
  const std::unique_ptr<PlantIntegrator> integrator =
      MakePlantIntegrator(study_.integrator, *plant_, &current);
  RandomStream noise(study_.seed, static_cast<std::uint64_t>(trial),
                     RandomPurpose::kMeasurementNoise);

  const std::int64_t n = study_.num_samples();
  TrialRecording local;
  TrialRecording& rec = recording != nullptr ? *recording : local;
  rec.trace.Clear();
  rec.trace.Reserve(static_cast<std::size_t>(n));
  rec.current_E.clear();
  rec.trace.sliding_band = controller->QuasiSlidingBand(study_.sample_period_s());
  if (recording != nullptr) rec.current_E.reserve(static_cast<std::size_t>(n));

  const RealismOptions& realism = study_.realism;
  PlantState state = study_.initial_state;
  integrator->Reset(0.0, state);
  PlantState previous_measurement = state;
  const auto fail = [&](double t, const std::string& reason) {
    result.ok = false;
    result.failure_time_s = t;
    result.failure_reason = reason;
  };

  for (std::int64_t k = 0; k < n && result.ok; ++k) {
    const double t = static_cast<double>(k) / study_.control_rate_hz;
    const TrajectoryPoint point = study_.trajectory.Evaluate(t);

    const double position_error = (point.position.head<3>() - state.xi.head<3>()).norm();
    if (!AllFinite(state)) {
      fail(t, "non-finite state");
      break;
    }
    if (position_error > study_.sanity.max_position_error_m) {
      fail(t, "position error " + FormatTime(position_error) + " m beyond the sanity bound " +
                  FormatTime(study_.sanity.max_position_error_m) + " m");
      break;
    }
    if (state.zeta.head<3>().norm() > study_.sanity.max_speed_mps ||
        state.zeta.tail<5>().cwiseAbs().maxCoeff() > study_.sanity.max_angular_rate_radps) {
      fail(t, "velocity beyond the sanity bounds");
      break;
    }

    PlantState measurement = state;
    if (realism.noise_enabled) {
      for (int i = 0; i < kNumDof; ++i) {
        measurement.xi[i] += realism.xi_noise_std[i] * noise.NextNormal();
      }
      for (int i = 0; i < kNumDof; ++i) {
        measurement.zeta[i] += realism.zeta_noise_std[i] * noise.NextNormal();
      }
    }
    const PlantState& seen =
        realism.measurement_delay_samples > 0 ? previous_measurement : measurement;

    Vector8 tau;
    try {
      tau =
          controller->Step(t, seen, Reference{point.position, point.velocity, point.acceleration});
    } catch (const std::exception& e) {
      fail(t, std::string("controller: ") + e.what());
      break;
    }
    previous_measurement = measurement;
    if (realism.saturation_enabled) {
      tau = tau.cwiseMax(-realism.tau_max).cwiseMin(realism.tau_max);
    }

    rec.trace.t.push_back(t);
    rec.trace.xi.push_back(state.xi);
    rec.trace.xi_d.push_back(point.position);
    rec.trace.tau.push_back(tau);
    rec.trace.zeta.push_back(state.zeta);
    if (controller->has_sliding_surface()) rec.trace.s.push_back(controller->sliding_variable());
    if (controller->boundary_layer())
      rec.trace.boundary_layer.push_back(*controller->boundary_layer());
    if (recording != nullptr) rec.current_E.push_back(current.Sample(t).velocity_E);

    if (k + 1 == n) break;
    const double t_next = static_cast<double>(k + 1) / study_.control_rate_hz;
    const AdvanceResult advance = integrator->Advance(t_next, tau, &state);
    if (!advance.ok) fail(advance.time_s, "integrator: " + advance.reason);
  }

  result.solver = integrator->statistics();
  if (result.ok) {
    try {
      result.metrics = ComputeMetrics(rec.trace, study_.metrics);
    } catch (const std::exception& e) {
      fail(study_.duration_s, std::string("metrics: ") + e.what());
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void WriteTraceCsv(const std::string& path, const TrialRecording& recording) {
  static const char* kXi[kNumDof] = {"x_m",       "y_m",     "z_m",    "phi_rad",
                                     "theta_rad", "psi_rad", "q1_rad", "q2_rad"};
  static const char* kTau[kNumDof] = {"Fx_N",  "Fy_N",  "Fz_N",    "Wx_Nm",
                                      "Wy_Nm", "Wz_Nm", "tau1_Nm", "tau2_Nm"};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write trace " + path);
  const Trace& tr = recording.trace;
  const bool has_s = !tr.s.empty();
  const bool has_current = recording.current_E.size() == tr.size();
  out << "t_s";
  for (const char* name : kXi) out << "," << name;
  for (const char* name : kXi) out << ",d_" << name;
  for (const char* name : kXi) out << ",e_" << name;
  if (has_s) {
    for (const char* name : kXi) out << ",s_" << name << "_per_s";
  }
  for (const char* name : kTau) out << ",tau_" << name;
  if (has_current) out << ",current_x_mps,current_y_mps,current_z_mps";
  out << "\n";
  out.precision(10);
  for (std::size_t k = 0; k < tr.size(); ++k) {
    out << tr.t[k];
    for (int i = 0; i < kNumDof; ++i) out << "," << tr.xi[k][i];
    for (int i = 0; i < kNumDof; ++i) out << "," << tr.xi_d[k][i];
    for (int i = 0; i < kNumDof; ++i) out << "," << tr.xi_d[k][i] - tr.xi[k][i];
    if (has_s) {
      for (int i = 0; i < kNumDof; ++i) out << "," << tr.s[k][i];
    }
    for (int i = 0; i < kNumDof; ++i) out << "," << tr.tau[k][i];
    if (has_current) {
      for (int i = 0; i < 3; ++i) out << "," << recording.current_E[k][i];
    }
    out << "\n";
  }
}

}  // namespace uvms
