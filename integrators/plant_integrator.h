#pragma once
// One interface for integrating the plant from one control sample to the next with the input
// held (zero-order hold). The sampled-data loop (studies/) calls the controller once per sample
// and then Advance(); no controller is ever evaluated inside the ODE.
//
// Two methods: Rk4Integrator (fixed step, integrators/rk4_integrator.h) and CvodeIntegrator
// (SUNDIALS CVODE, Adams or BDF, integrators/cvode_integrator.h). See docs/integrators.md for
// the measurements behind the defaults.
//
// An integrator is per trial and per thread (it owns mutable solver state); the model and the
// current it borrows are immutable and may be shared.

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "common/input_keys.h"
#include "integrators/plant_ode.h"

namespace uvms {

/// Cumulative over a trial: zeroed by Reset(). Deterministic (no timings), so two runs of the
/// same trial compare equal.
struct SolverStatistics {
  long long advances = 0;              ///< samples integrated [-]
  long long steps = 0;                 ///< internal steps (RK4 substeps, CVODE steps) [-]
  long long rhs_evaluations = 0;       ///< f(t, x) evaluations by the method itself [-]
  long long jacobian_evaluations = 0;  ///< CVODE Newton only [-]
  /// f evaluations spent on CVODE's internal difference-quotient Jacobian; 0 with the
  /// structured Jacobian, whose cost is counted in jacobian_evaluations [-].
  long long jacobian_rhs_evaluations = 0;
  long long error_test_failures = 0;        ///< steps rejected by the local error test [-]
  long long nonlinear_iterations = 0;       ///< CVODE corrector iterations [-]
  long long nonlinear_solver_failures = 0;  ///< CVODE corrector convergence failures [-]
  long long linear_solver_setups = 0;       ///< CVODE Newton matrix factorisations [-]
  long long reinitializations = 0;          ///< CVodeReInit calls, including Reset() [-]
  bool operator==(const SolverStatistics&) const = default;
  SolverStatistics& operator+=(const SolverStatistics& other);
};
void to_json(nlohmann::json& j, const SolverStatistics& statistics);

/// The outcome of one Advance(). On failure the state is the last one reached, at time_s.
struct AdvanceResult {
  bool ok = true;
  std::string reason;   ///< empty when ok; one line, e.g. "CVODE: CV_TOO_MUCH_WORK at t = ..."
  double time_s = 0.0;  ///< t1 on success, the time reached on failure [s]
};

class PlantIntegrator {
 public:
  virtual ~PlantIntegrator();
  PlantIntegrator(const PlantIntegrator&) = delete;
  PlantIntegrator& operator=(const PlantIntegrator&) = delete;

  /// Starts a trial at t0 [s] in state x0, with the actuators (if any) at rest (w = 0); zeroes
  /// the statistics and clears a failure.
  void Reset(double t0, const PlantState& x0);

  /// Integrates from time() to t1 [s] with the input held — tau [N, N m] without actuators, the
  /// actuator command [f_cmd; tau_q,cmd] with them (plant_ode.h) — and writes the state at t1 to
  /// *state. Fails (never throws for numerical trouble) on a non-finite input or state, a solver
  /// failure, or the Euler singularity (|cos(theta)| < kEulerSingularityCosine); after a failure
  /// every Advance() fails until Reset(). Throws std::logic_error if Reset() was never called
  /// or t1 < time().
  AdvanceResult Advance(double t1, const HeldInput& input, PlantState* state);

  double time() const { return t_; }
  PlantState state() const { return PlantState::FromStacked(x_, ode_.model().num_dof()); }
  /// The actuators' states w at time() (empty without actuators).
  ActuatorStateVector actuator_state() const {
    return x_.tail(x_.size() - 2 * ode_.model().num_dof());
  }
  const SolverStatistics& statistics() const { return statistics_; }
  /// "rk4", "cvode_adams" or "cvode_bdf".
  virtual std::string name() const = 0;

 protected:
  PlantIntegrator(const UvmsModel& model, const OceanCurrent* current, const Actuators* actuators,
                  const FlowField* waves);
  const PlantOde& ode() const { return ode_; }
  SolverStatistics& mutable_statistics() { return statistics_; }

 private:
  /// Prepares a trial from (t0, x0); statistics are already zeroed.
  virtual void DoReset(double t0, const StateVector& x0) = 0;
  /// Integrates *x from t0 to t1 > t0 with the input held. On failure *x is the last state
  /// reached and the result carries its time.
  virtual AdvanceResult DoAdvance(double t0, double t1, const HeldInput& input, StateVector* x) = 0;

  PlantOde ode_;
  SolverStatistics statistics_;
  double t_ = 0.0;
  StateVector x_;
  bool initialized_ = false;
  std::string failure_;  ///< non-empty after a failed Advance
};

// ---------------------------------------------------------------------------------------------
// Options, as they appear in a study file, and a factory.

struct Rk4Options {
  /// The sample is split into N = ceil((t1 - t0) / max_substep_s) equal substeps, so every
  /// Advance lands exactly on t1 [s].
  double max_substep_s = 5e-3;
  bool operator==(const Rk4Options&) const = default;
};

enum class CvodeMethod { kAdams, kBdf };
/// How the corrector equation is solved. kDefault: fixed point for Adams, Newton for BDF.
enum class CvodeIteration { kDefault, kFixedPoint, kNewton };
/// How the input's jump at each sample is handled (docs/integrators.md):
///  - kReinitEachSample: CVodeReInit at every sample; each sample starts afresh at order 1.
///  - kStopTime: CVodeSetStopTime(t1) and carry the history through the jump.
enum class ZohStrategy { kReinitEachSample, kStopTime };
/// Newton's Jacobian: PlantOde::Jacobian (structured differences) or CVODE's internal
/// 16-column difference quotient.
enum class CvodeJacobian { kStructured, kInternalDifferenceQuotient };

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kAdams;
  CvodeIteration iteration = CvodeIteration::kDefault;
  // The tolerances: the loosest decade that keeps the tracking RMS metrics of the CVODE studies'
  // controllers within 1e-5 relative of a reference solution (RK4 at 0.05 ms), all but
  // smc_cr_same_eps of paper_helix_reaching, at 2e-5 (docs/integrators.md section 4).
  double relative_tolerance = 1e-10;  ///< rtol [-]
  double absolute_tolerance = 1e-12;  ///< atol, on every state [m, rad, m/s, rad/s]
  long max_steps = 20000;             ///< steps allowed per Advance [-]
  double max_step_s = 0.0;            ///< largest step; 0 = no limit [s]
  ZohStrategy zoh_strategy = ZohStrategy::kReinitEachSample;
  CvodeJacobian jacobian = CvodeJacobian::kStructured;
  bool operator==(const CvodeOptions&) const = default;
};

enum class IntegratorKind { kCvode, kRk4 };

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::kCvode;
  CvodeOptions cvode;
  Rk4Options rk4;
  bool operator==(const IntegratorOptions&) const = default;
};

/// Throw InputError (naming source, path, value and bound) for a value out of bound.
void ValidateRk4Options(const Rk4Options& options, const std::string& source,
                        const std::string& json_path);
void ValidateCvodeOptions(const CvodeOptions& options, const std::string& source,
                          const std::string& json_path);
void ValidateIntegratorOptions(const IntegratorOptions& options, const std::string& source,
                               const std::string& json_path);

/// {"kind": "cvode" | "rk4",
///  "cvode": {"method": "adams" | "bdf", "iteration": "default" | "fixed_point" | "newton",
///            "relative_tolerance", "absolute_tolerance", "max_steps", "max_step_s",
///            "zoh_strategy": "reinit_each_sample" | "stop_time",
///            "jacobian": "structured" | "internal_difference_quotient"},
///  "rk4": {"max_substep_s"}}
/// A missing key keeps its default; an unknown key, a wrong type or an out-of-range value throws
/// InputError.
/// The key tables of a study's "integrator" object and its "cvode" and "rk4" parts.
std::vector<InputObject> IntegratorInputObjects();
IntegratorOptions ParseIntegratorOptions(const nlohmann::json& j, const std::string& source,
                                         const std::string& json_path);
void to_json(nlohmann::json& j, const IntegratorOptions& options);
void from_json(const nlohmann::json& j, IntegratorOptions& options);

/// Validates (InputError) and builds the integrator the options name; `actuators` null for
/// generalised forces, `waves` null for no space-varying flow. All borrowed (PlantOde).
std::unique_ptr<PlantIntegrator> MakePlantIntegrator(const IntegratorOptions& options,
                                                     const UvmsModel& model,
                                                     const OceanCurrent* current,
                                                     const Actuators* actuators = nullptr,
                                                     const FlowField* waves = nullptr);

}  // namespace uvms
