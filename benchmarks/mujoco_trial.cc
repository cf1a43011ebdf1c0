#include "benchmarks/mujoco_trial.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/json_reader.h"

namespace uvms::peer {
namespace {

// The angle a + 2 pi j nearest `near` [rad].
double NearestBranch(double a, double near) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return a + kTwoPi * std::round((near - a) / kTwoPi);
}

// The held tau that the control callback writes into qfrc_applied at every evaluation of the
// dynamics of `data` (MujocoForceHold::kBodyFrame).
struct BodyFrameHold {
  const MujocoStateMap* map = nullptr;
  const mjData* data = nullptr;
  DofVector tau;  ///< [N, N m]
};

// The hold of the MuJoCo trial running on this thread, if any.
thread_local const BodyFrameHold* active_hold = nullptr;

// mjcb_control: MuJoCo calls it in mj_forward and at every RK4 stage (mj_forwardSkip), after the
// position and velocity stages and before it reads qfrc_applied.
void ApplyHeldForce(const mjModel* /*m*/, mjData* d) {
  const BodyFrameHold* hold = active_hold;
  if (hold != nullptr && hold->data == d) hold->map->ApplyBodyFrameForce(hold->tau, d);
}

// Installs ApplyHeldForce as MuJoCo's control callback for `hold` while it lives; restores the
// previous callback and hold after.
class ControlCallbackScope {
 public:
  explicit ControlCallbackScope(const BodyFrameHold* hold)
      : previous_callback_(mjcb_control), previous_hold_(active_hold) {
    active_hold = hold;
    mjcb_control = ApplyHeldForce;
  }
  ~ControlCallbackScope() {
    mjcb_control = previous_callback_;
    active_hold = previous_hold_;
  }
  ControlCallbackScope(const ControlCallbackScope&) = delete;
  ControlCallbackScope& operator=(const ControlCallbackScope&) = delete;

 private:
  mjfGeneric previous_callback_;
  const BodyFrameHold* previous_hold_;
};

// Why the state at a sample ends the trial, as TrialStepper's sanity check words it, or nullopt.
std::optional<std::string> SanityFailure(const SanityBounds& bounds, const PlantState& state,
                                         const Reference& reference) {
  if (!state.xi.allFinite() || !state.zeta.allFinite()) return "non-finite state";
  const double position_error = (reference.xi_d.head<3>() - state.xi.head<3>()).norm();
  if (position_error > bounds.max_position_error_m) {
    return "position error " + FormatNumber(position_error) + " m beyond the sanity bound " +
           FormatNumber(bounds.max_position_error_m) + " m";
  }
  if (state.zeta.head<3>().norm() > bounds.max_speed_mps ||
      state.zeta.tail(state.zeta.size() - 3).cwiseAbs().maxCoeff() >
          bounds.max_angular_rate_radps) {
    return "velocity beyond the sanity bounds";
  }
  return std::nullopt;
}

// MuJoCo's own complaint about a step, or nullopt. mj_checkPos, mj_checkVel and mj_checkAcc reset
// the data when they meet a non-finite or huge entry, and leave only this warning behind.
std::optional<std::string> MujocoWarning(const mjData& d) {
  for (const auto& [warning, what] :
       {std::pair{mjWARN_BADQPOS, "bad qpos"}, std::pair{mjWARN_BADQVEL, "bad qvel"},
        std::pair{mjWARN_BADQACC, "bad qacc"}}) {
    if (d.warning[warning].number > 0) {
      return std::string("MuJoCo: ") + what + " (it reset the state) at dof " +
             std::to_string(d.warning[warning].lastinfo);
    }
  }
  return std::nullopt;
}

// Empties `rec` for a trial of `num_samples` samples of a law with quasi-sliding band
// `sliding_band`.
void ClearRecording(TrialRecording* rec, std::int64_t num_samples,
                    std::optional<DofVector> sliding_band) {
  rec->trace.Clear();
  rec->current_E.clear();
  rec->trace.Reserve(static_cast<std::size_t>(num_samples));
  rec->trace.sliding_band = std::move(sliding_band);
}

// Marks `result` failed at `time_s` [s] for `reason`.
void Fail(TrialResult* result, double time_s, const std::string& reason) {
  result->ok = false;
  result->failure_time_s = time_s;
  result->failure_reason = reason;
}

// The controller's command at sample time `t` [s] into `tau`, or why the controller threw.
std::optional<std::string> StepController(Controller& controller, double t, const PlantState& state,
                                          const Reference& reference, DofVector* tau) {
  try {
    *tau = controller.Step(t, state, reference);
  } catch (const std::exception& e) {
    return std::string("controller: ") + e.what();
  } catch (...) {
    return "controller: an exception that is not a std::exception";
  }
  return std::nullopt;
}

// Appends sample `t` [s] to `trace`, as TrialStepper records it.
void RecordSample(Trace& trace, const Controller& controller, double t, const PlantState& state,
                  const Reference& reference, const DofVector& tau) {
  trace.t.push_back(t);
  trace.xi.push_back(state.xi);
  trace.xi_d.push_back(reference.xi_d);
  trace.tau.push_back(tau);
  trace.zeta.push_back(state.zeta);
  if (controller.has_sliding_surface()) trace.s.push_back(controller.sliding_variable());
  if (controller.boundary_layer()) trace.boundary_layer.push_back(*controller.boundary_layer());
}

// Integrates `d` over one sample period: `substeps` steps of `m`'s integrator, each of
// `evaluations` evaluations of the dynamics, counted into `solver`.
void IntegrateSample(const mjModel& m, mjData& d, int substeps, int evaluations,
                     SolverStatistics* solver) {
  for (int s = 0; s < substeps; ++s) mj_step(&m, &d);
  ++solver->advances;
  solver->steps += substeps;
  solver->rhs_evaluations += static_cast<long long>(substeps) * evaluations;
}

}  // namespace

int EvaluationsPerStep(MujocoIntegrator integrator) {
  return integrator == MujocoIntegrator::kRk4 ? 4 : 1;
}

MujocoStateMap::MujocoStateMap(const MujocoPeer& peer) : num_joints_(peer.num_joints()) {
  const mjModel& m = peer.model();
  // The joint of each body: the free joint on the vehicle, hinge i on link i.
  vehicle_body_ = peer.body_id(0);
  const int free_joint = m.body_jntadr[vehicle_body_];
  vehicle_qpos_ = m.jnt_qposadr[free_joint];
  vehicle_dof_ = m.jnt_dofadr[free_joint];
  for (int i = 0; i < num_joints_; ++i) {
    const int hinge = m.body_jntadr[peer.body_id(i + 1)];
    joint_qpos_[i] = m.jnt_qposadr[hinge];
    joint_dof_[i] = m.jnt_dofadr[hinge];
  }
}

PlantState MujocoStateMap::Read(const mjData& d, const DofVector* near) const {
  const mjtNum* qpos = d.qpos + vehicle_qpos_;
  const Matrix3 R =
      Eigen::Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized().toRotationMatrix();
  const int num_dof = kVehicleDof + num_joints_;
  PlantState state{DofVector(num_dof), DofVector(num_dof)};
  state.xi.head<3>() = Eigen::Map<const Vector3>(qpos);
  double phi = std::atan2(R(2, 1), R(2, 2));
  const double theta = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  double psi = std::atan2(R(1, 0), R(0, 0));
  if (near != nullptr) {
    phi = NearestBranch(phi, (*near)(3));
    psi = NearestBranch(psi, (*near)(5));
  }
  state.xi(3) = phi;
  state.xi(4) = theta;
  state.xi(5) = psi;
  state.zeta.head<3>() = R.transpose() * Eigen::Map<const Vector3>(d.qvel + vehicle_dof_);
  state.zeta.segment<3>(3) = Eigen::Map<const Vector3>(d.qvel + vehicle_dof_ + 3);
  for (int j = 0; j < num_joints_; ++j) {
    state.xi(kVehicleDof + j) = d.qpos[joint_qpos_[j]];
    state.zeta(kVehicleDof + j) = d.qvel[joint_dof_[j]];
  }
  return state;
}

void MujocoStateMap::ApplyBodyFrameForce(const DofVector& tau, mjData* d) const {
  // xmat is row-major.
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat +
                                                                         9 * vehicle_body_);
  Eigen::Map<Vector3>(d->qfrc_applied + vehicle_dof_) = R * tau.head<3>();
  Eigen::Map<Vector3>(d->qfrc_applied + vehicle_dof_ + 3) = tau.segment<3>(3);
  for (int j = 0; j < num_joints_; ++j) d->qfrc_applied[joint_dof_[j]] = tau(kVehicleDof + j);
}

MujocoTrialRunner::MujocoTrialRunner(const Study& study, const ControllerRegistry& registry,
                                     const MujocoTrialOptions& options)
    : study_(study), registry_(registry), options_(options) {
  const auto refuse = [&](const std::string& what) {
    throw std::invalid_argument("MuJoCo trial: " + study.source + ": " + what +
                                "; MuJoCo's tree is the rigid plant in still water, without "
                                "noise, delay, model mismatch or thrusters");
  };
  if (!study.plant.rigid) refuse("the plant is not rigid (set ModelParameters::rigid)");
  if (study.current.enabled) refuse("/current is enabled");
  if (study.waves.enabled) refuse("/waves is enabled");
  if (study.realism.noise_enabled) refuse("/realism: measurement noise is on");
  if (study.realism.measurement_delay_samples != 0) refuse("/realism: a measurement delay");
  if (study.realism.mismatch_enabled) refuse("/realism: model mismatch is on");
  if (study.actuation.thrusters) refuse("/actuation: the thruster level");
  if (options.substeps < 1) {
    throw std::invalid_argument("MuJoCo trial: substeps " + std::to_string(options.substeps) +
                                ": expected an integer >= 1");
  }
  nominal_ = std::make_shared<const UvmsModel>(study.plant);
  peer_ = std::make_unique<MujocoPeer>(study.plant);
  map_ = std::make_unique<MujocoStateMap>(*peer_);
  mjModel& m = peer_->mutable_model();
  m.opt.timestep = study.sample_period_s() / options.substeps;
  m.opt.integrator = options.integrator == MujocoIntegrator::kRk4 ? mjINT_RK4 : mjINT_EULER;
}

MujocoTrialRunner::~MujocoTrialRunner() = default;

TrialResult MujocoTrialRunner::Run(std::size_t controller_index, std::int64_t trial,
                                   TrialRecording* recording) {
  const auto start = std::chrono::steady_clock::now();
  const ControllerSpec& spec = study_.controllers.at(controller_index);
  const std::unique_ptr<Controller> controller = spec.law.Make(nominal_);
  const int num_dof = nominal_->num_dof();
  const RealismOptions realism = study_.realism.ForModel(num_dof, study_.source);
  const std::int64_t num_samples = study_.num_samples();

  TrialRecording local;
  TrialRecording& rec = recording != nullptr ? *recording : local;
  ClearRecording(&rec, num_samples, controller->QuasiSlidingBand(study_.sample_period_s()));

  TrialResult result;
  result.controller = controller_index;
  result.trial = trial;

  const mjModel& m = peer_->model();
  mjData& d = peer_->data();
  mj_resetData(&m, &d);
  peer_->SetState(study_.initial_state.xi, study_.initial_state.zeta);
  BodyFrameHold hold{map_.get(), &d, DofVector::Zero(num_dof)};
  std::optional<ControlCallbackScope> callback;
  if (options_.hold == MujocoForceHold::kBodyFrame) callback.emplace(&hold);
  const int substeps = options_.substeps;
  const int evaluations = EvaluationsPerStep(options_.integrator);

  PlantState state = study_.initial_state;
  for (std::int64_t k = 0; k < num_samples; ++k) {
    const double t = static_cast<double>(k) / study_.control_rate_hz;
    // Sample 0 is the initial state both engines were given, exactly: read back through the
    // quaternion, an angle of exactly zero error would come back as 1e-17, and a sign law (sgn(0)
    // = 0 against +-1) would start the two trials on different switching sequences.
    if (k > 0) state = map_->Read(d, &state.xi);
    const Reference reference = study_.trajectory.Evaluate(t);
    if (const std::optional<std::string> reason = SanityFailure(study_.sanity, state, reference)) {
      Fail(&result, t, *reason);
      break;
    }
    DofVector tau;
    if (const std::optional<std::string> reason =
            StepController(*controller, t, state, reference, &tau)) {
      Fail(&result, t, *reason);
      break;
    }
    if (realism.saturation_enabled) tau = tau.cwiseMax(-realism.tau_max).cwiseMin(realism.tau_max);

    RecordSample(rec.trace, *controller, t, state, reference, tau);
    if (k + 1 == num_samples) break;

    if (options_.hold == MujocoForceHold::kBodyFrame) {
      hold.tau = tau;
    } else {
      peer_->SetAppliedForce(state.xi, tau);
    }
    IntegrateSample(m, d, substeps, evaluations, &result.solver);
    if (const std::optional<std::string> warning = MujocoWarning(d)) {
      Fail(&result, static_cast<double>(k + 1) / study_.control_rate_hz, *warning);
      break;
    }
  }
  if (result.ok) {
    try {
      result.metrics = ComputeMetrics(rec.trace, study_.metrics);
    } catch (const std::exception& e) {
      Fail(&result, study_.duration_s, std::string("metrics: ") + e.what());
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<std::string> Rk4Overrides(double sample_period_s, int substeps) {
  std::ostringstream step;
  step.precision(17);
  step << sample_period_s / substeps;
  return {"integrator.kind=rk4", "integrator.rk4.max_substep_s=" + step.str()};
}

Study LoadPeerStudy(const std::string& path, const std::vector<std::string>& overrides, bool rigid,
                    const ControllerRegistry& registry) {
  nlohmann::json document = ReadStudyDocument(path);
  for (const std::string& o : overrides) ApplyOverride(&document, o);
  Study study = ParseStudy(document, path, registry);
  if (rigid) {
    study.plant.rigid = true;
    study.plant = ApplyRigidSwitch(study.plant);
  }
  return study;
}

}  // namespace uvms::peer
