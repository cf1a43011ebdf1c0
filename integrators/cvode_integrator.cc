#include "integrators/cvode_integrator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <type_traits>

// The supported range (find_package(SUNDIALS) in the top-level CMakeLists.txt takes no version:
// SUNDIALS 6's config file rejects a range across major versions).
#if SUNDIALS_VERSION_MAJOR < 6 || SUNDIALS_VERSION_MAJOR >= 8
#error "uvmsbench supports SUNDIALS 6.x and 7.x"
#endif
#if SUNDIALS_VERSION_MAJOR >= 7
#include <sundials/sundials_errors.h>
#endif

namespace uvms {

namespace {

static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built with double reals");

// --- RAII for the SUNDIALS C objects. sundials::Context would ignore SUNContext_Create's return
// code, hence a checked one here.
struct ContextDeleter {
  void operator()(SUNContext context) const { SUNContext_Free(&context); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeMemoryDeleter {
  void operator()(void* memory) const { CVodeFree(&memory); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using CvodeMemoryPtr = std::unique_ptr<void, CvodeMemoryDeleter>;

// CVodeGetReturnFlagName returns a string the caller must free.
std::string FlagName(long flag) {
  std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : "flag " + std::to_string(flag);
}

void Check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed: " + FlagName(flag));
}

#if SUNDIALS_VERSION_MAJOR >= 7
// The SUNContext functions of SUNDIALS 7 return a SUNErrCode, not a CVODE flag.
void CheckSun(SUNErrCode code, const char* call) {
  if (code != SUN_SUCCESS) {
    const char* message = SUNGetErrMsg(code);
    throw std::runtime_error(std::string(call) + " failed: " +
                             (message != nullptr ? message : "error " + std::to_string(code)));
  }
}
#endif

template <typename Pointer>
Pointer CheckCreated(Pointer p, const char* call) {
  if (!p) throw std::runtime_error(std::string(call) + " returned null");
  return p;
}

constexpr int kStopTimeMaxErrorTestFailures = 30;

enum class RhsFailure { kNone, kNonFiniteState, kNonFiniteDerivative, kException };

}  // namespace

struct CvodeIntegrator::Impl {
  explicit Impl(const PlantOde& plant_ode) : ode(plant_ode) {}

  const PlantOde& ode;
  HeldInput input = HeldInput::Zero(ode.input_size());  // the held input, read by the callbacks
  // The callbacks' last failure, for the reason of a failed Advance.
  RhsFailure rhs_failure = RhsFailure::kNone;
  double rhs_failure_time = 0.0;
  std::string exception_message;
  std::string cvode_message;       // the last error CVODE reported through ErrorHandler
  SolverStatistics before_reinit;  // counters folded in before CVODE's are zeroed by a reinit
  // The first step CVODE accepted after the last re-initialisation [s]; 0 before the first
  // sample of a trial, when CVODE estimates it (cvHin).
  double restart_step_s = 0.0;

  // Declared in construction order, destroyed in reverse: CVODE's memory before the solvers it
  // uses, the context last.
  ContextPtr context;
  VectorPtr y;
  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  NonlinearSolverPtr nonlinear_solver;
  CvodeMemoryPtr cvode;
  bool newton = false;

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data);
  static int Jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data,
                      N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  // CVODE's error handler: SUNDIALS 7 calls every handler on the SUNContext's stack
  // (SUNContext_PushErrHandler), SUNDIALS 6 the one of cvode_mem (CVodeSetErrHandlerFn).
#if SUNDIALS_VERSION_MAJOR >= 7
  static void ErrorHandler(int line, const char* func, const char* file, const char* msg,
                           SUNErrCode err_code, void* err_user_data, SUNContext sunctx);
#else
  static void ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                           void* user_data);
#endif
  void RecordCvodeMessage(int error_code, const char* function, const char* msg) noexcept;

  SolverStatistics CurrentCounters() const;
  // A failed Advance of CVODE `method` (adams, bdf): `what` at `t` [s], with the callbacks' last
  // failure and CVODE's last message.
  AdvanceResult Failure(const std::string& method, const std::string& what, double t) const;
};

int CvodeIntegrator::Impl::Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  Impl& impl = *static_cast<Impl*>(user_data);
  try {
    const Eigen::Map<const StateVector> x(N_VGetArrayPointer(y), N_VGetLength(y));
    if (!x.allFinite()) {
      impl.rhs_failure = RhsFailure::kNonFiniteState;
      impl.rhs_failure_time = t;
      return 1;
    }
    const StateVector f = impl.ode.Derivative(t, x, impl.input);
    if (!f.allFinite()) {
      impl.rhs_failure = RhsFailure::kNonFiniteDerivative;
      impl.rhs_failure_time = t;
      return 1;
    }
    Eigen::Map<StateVector>(N_VGetArrayPointer(ydot), N_VGetLength(ydot)) = f;
    return 0;
  } catch (const std::exception& e) {
    impl.rhs_failure = RhsFailure::kException;
    impl.rhs_failure_time = t;
    try {
      impl.exception_message = e.what();
    } catch (...) {
    }
    return -1;
  } catch (...) {
    impl.rhs_failure = RhsFailure::kException;
    impl.rhs_failure_time = t;
    return -1;
  }
}

int CvodeIntegrator::Impl::Jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                                    void* user_data, N_Vector, N_Vector, N_Vector) {
  Impl& impl = *static_cast<Impl*>(user_data);
  try {
    const sunindextype size = N_VGetLength(y);
    const Eigen::Map<const StateVector> x(N_VGetArrayPointer(y), size);
    const Eigen::Map<const StateVector> f(N_VGetArrayPointer(fy), size);
    StateMatrix jacobian;
    impl.ode.Jacobian(t, x, impl.input, f, &jacobian);
    if (!jacobian.allFinite()) return 1;  // CVODE retries the step with a smaller one
    // SUNDIALS' dense matrix is column-major like Eigen's default.
    Eigen::Map<StateMatrix>(SUNDenseMatrix_Data(J), size, size) = jacobian;
    return 0;
  } catch (...) {
    return -1;
  }
}

#if SUNDIALS_VERSION_MAJOR >= 7
void CvodeIntegrator::Impl::ErrorHandler(int /*line*/, const char* func, const char* /*file*/,
                                         const char* msg, SUNErrCode err_code, void* err_user_data,
                                         SUNContext /*sunctx*/) {
  static_cast<Impl*>(err_user_data)->RecordCvodeMessage(err_code, func, msg);
}
#else
void CvodeIntegrator::Impl::ErrorHandler(int error_code, const char* /*module*/,
                                         const char* function, char* msg, void* user_data) {
  static_cast<Impl*>(user_data)->RecordCvodeMessage(error_code, function, msg);
}
#endif

void CvodeIntegrator::Impl::RecordCvodeMessage(int error_code, const char* function,
                                               const char* msg) noexcept {
  // Warnings (e.g. "t + h = t") are not failures; CVODE's return code decides. (SUNDIALS 7
  // sends CVODE's warnings to its logger, not to the error handlers.)
  if (error_code == CV_WARNING) return;
  try {
    cvode_message =
        std::string(function != nullptr ? function : "CVODE") + ": " + (msg != nullptr ? msg : "");
  } catch (...) {
  }
}

SolverStatistics CvodeIntegrator::Impl::CurrentCounters() const {
  void* mem = cvode.get();
  long nst = 0, nfe = 0, netf = 0, nni = 0, ncfn = 0, nsetups = 0, nje = 0, nfe_ls = 0;
  Check(CVodeGetNumSteps(mem, &nst), "CVodeGetNumSteps");
  Check(CVodeGetNumRhsEvals(mem, &nfe), "CVodeGetNumRhsEvals");
  Check(CVodeGetNumErrTestFails(mem, &netf), "CVodeGetNumErrTestFails");
  Check(CVodeGetNumNonlinSolvIters(mem, &nni), "CVodeGetNumNonlinSolvIters");
  Check(CVodeGetNumNonlinSolvConvFails(mem, &ncfn), "CVodeGetNumNonlinSolvConvFails");
  Check(CVodeGetNumLinSolvSetups(mem, &nsetups), "CVodeGetNumLinSolvSetups");
  if (newton) {
    Check(CVodeGetNumJacEvals(mem, &nje), "CVodeGetNumJacEvals");
    Check(CVodeGetNumLinRhsEvals(mem, &nfe_ls), "CVodeGetNumLinRhsEvals");
  }
  SolverStatistics s;
  s.steps = nst;
  s.rhs_evaluations = nfe;
  s.error_test_failures = netf;
  s.nonlinear_iterations = nni;
  s.nonlinear_solver_failures = ncfn;
  s.linear_solver_setups = nsetups;
  s.jacobian_evaluations = nje;
  s.jacobian_rhs_evaluations = nfe_ls;
  return s;
}

AdvanceResult CvodeIntegrator::Impl::Failure(const std::string& method, const std::string& what,
                                             double t) const {
  std::ostringstream reason;
  reason << "CVODE " << method << ": " << what << " at t = " << t << " s";
  switch (rhs_failure) {
    case RhsFailure::kNone:
      break;
    case RhsFailure::kNonFiniteState:
      reason << "; last right-hand side failure: non-finite state at t = " << rhs_failure_time
             << " s";
      break;
    case RhsFailure::kNonFiniteDerivative:
      reason << "; last right-hand side failure: non-finite derivative at t = " << rhs_failure_time
             << " s";
      break;
    case RhsFailure::kException:
      reason << "; right-hand side threw at t = " << rhs_failure_time
             << " s: " << exception_message;
      break;
  }
  if (!cvode_message.empty()) reason << " (" << cvode_message << ")";
  return AdvanceResult{false, reason.str(), t};
}

CvodeIntegrator::CvodeIntegrator(const UvmsModel& model, const OceanCurrent* current,
                                 const CvodeOptions& options, const Actuators* actuators,
                                 const FlowField* waves)
    : PlantIntegrator(model, current, actuators, waves), options_(options) {
  ValidateCvodeOptions(options, "cvode options", "");

  impl_ = std::make_unique<Impl>(ode());
  Impl& impl = *impl_;
  SUNContext context = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  CheckSun(SUNContext_Create(SUN_COMM_NULL, &context), "SUNContext_Create");
  impl.context.reset(CheckCreated(context, "SUNContext_Create"));
  // Replace the default handler (SUNLogErrHandlerFn, which writes to stderr) rather than add to
  // it: the handlers on the stack are all called.
  CheckSun(SUNContext_ClearErrHandlers(context), "SUNContext_ClearErrHandlers");
  CheckSun(SUNContext_PushErrHandler(context, &Impl::ErrorHandler, &impl),
           "SUNContext_PushErrHandler");
#else
  Check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
  impl.context.reset(CheckCreated(context, "SUNContext_Create"));
#endif
  const sunindextype state_size = ode().state_size();
  impl.y.reset(CheckCreated(N_VNew_Serial(state_size, context), "N_VNew_Serial"));
  N_VConst(0.0, impl.y.get());

  const int lmm = options.method == CvodeMethod::kAdams ? CV_ADAMS : CV_BDF;
  impl.cvode.reset(CheckCreated(CVodeCreate(lmm, context), "CVodeCreate"));
  void* mem = impl.cvode.get();
#if SUNDIALS_VERSION_MAJOR < 7
  Check(CVodeSetErrHandlerFn(mem, &Impl::ErrorHandler, &impl), "CVodeSetErrHandlerFn");
#endif
  Check(CVodeInit(mem, &Impl::Rhs, 0.0, impl.y.get()), "CVodeInit");
  Check(CVodeSetUserData(mem, &impl), "CVodeSetUserData");
  Check(CVodeSStolerances(mem, options.relative_tolerance, options.absolute_tolerance),
        "CVodeSStolerances");
  // Re-initialised, an Advance takes its first step alone (CV_ONE_STEP) and the rest in one
  // CV_NORMAL call, which may then take max_steps - 1 (for max_steps = 1, DoAdvance stops after
  // the first step).
  const bool first_step_alone = options.zoh_strategy == ZohStrategy::kReinitEachSample;
  const long normal_call_steps =
      first_step_alone ? std::max(1L, options.max_steps - 1) : options.max_steps;
  Check(CVodeSetMaxNumSteps(mem, normal_call_steps), "CVodeSetMaxNumSteps");
  if (options.max_step_s > 0.0) Check(CVodeSetMaxStep(mem, options.max_step_s), "CVodeSetMaxStep");
  if (options.zoh_strategy == ZohStrategy::kStopTime) {
    // Through a jump of the input the first step must shrink to h ~ tol / |jump of f|; with
    // h cut at most tenfold per failure, CVODE's default of 7 error-test failures per step cannot
    // get there at tight tolerances (CV_ERR_FAILURE at rtol 1e-10).
    Check(CVodeSetMaxErrTestFails(mem, kStopTimeMaxErrorTestFailures), "CVodeSetMaxErrTestFails");
  }

  CvodeIteration iteration = options.iteration;
  if (iteration == CvodeIteration::kDefault) {
    iteration = options.method == CvodeMethod::kAdams ? CvodeIteration::kFixedPoint
                                                      : CvodeIteration::kNewton;
  }
  impl.newton = iteration == CvodeIteration::kNewton;
  if (impl.newton) {
    impl.nonlinear_solver.reset(
        CheckCreated(SUNNonlinSol_Newton(impl.y.get(), context), "SUNNonlinSol_Newton"));
    Check(CVodeSetNonlinearSolver(mem, impl.nonlinear_solver.get()), "CVodeSetNonlinearSolver");
    impl.matrix.reset(
        CheckCreated(SUNDenseMatrix(state_size, state_size, context), "SUNDenseMatrix"));
    impl.linear_solver.reset(
        CheckCreated(SUNLinSol_Dense(impl.y.get(), impl.matrix.get(), context), "SUNLinSol_Dense"));
    Check(CVodeSetLinearSolver(mem, impl.linear_solver.get(), impl.matrix.get()),
          "CVodeSetLinearSolver");
    if (options.jacobian == CvodeJacobian::kStructured) {
      Check(CVodeSetJacFn(mem, &Impl::Jacobian), "CVodeSetJacFn");
    }
  } else {
    // m = 0: plain fixed-point iteration, no Anderson acceleration.
    impl.nonlinear_solver.reset(
        CheckCreated(SUNNonlinSol_FixedPoint(impl.y.get(), 0, context), "SUNNonlinSol_FixedPoint"));
    Check(CVodeSetNonlinearSolver(mem, impl.nonlinear_solver.get()), "CVodeSetNonlinearSolver");
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

std::string CvodeIntegrator::name() const {
  return options_.method == CvodeMethod::kAdams ? "cvode_adams" : "cvode_bdf";
}

void CvodeIntegrator::DoReset(double t0, const StateVector& x0) {
  Impl& impl = *impl_;
  Eigen::Map<StateVector>(N_VGetArrayPointer(impl.y.get()), x0.size()) = x0;
  Check(CVodeReInit(impl.cvode.get(), t0, impl.y.get()), "CVodeReInit");
  impl.before_reinit = SolverStatistics{};
  impl.before_reinit.reinitializations = 1;
  impl.restart_step_s = 0.0;
  Check(CVodeSetInitStep(impl.cvode.get(), 0.0), "CVodeSetInitStep");
  mutable_statistics().reinitializations = 1;
}

AdvanceResult CvodeIntegrator::DoAdvance(double t0, double t1, const HeldInput& input,
                                         StateVector* x) {
  Impl& impl = *impl_;
  void* mem = impl.cvode.get();
  impl.input = input;
  impl.rhs_failure = RhsFailure::kNone;
  impl.cvode_message.clear();
  N_Vector y = impl.y.get();
  Eigen::Map<StateVector> y_map(N_VGetArrayPointer(y), N_VGetLength(y));

  auto failure = [&](const std::string& what, double t) {
    return impl.Failure(name().substr(6), what, t);
  };

  SolverStatistics& statistics = mutable_statistics();
  try {
    if (options_.zoh_strategy == ZohStrategy::kReinitEachSample &&
        statistics.advances > 0) {  // Reset() has just re-initialised for the first sample
      impl.before_reinit = statistics;
      impl.before_reinit.advances = 0;
      ++impl.before_reinit.reinitializations;
      y_map = *x;
      const int flag = CVodeReInit(mem, t0, y);
      if (flag < 0) return failure("CVodeReInit returned " + FlagName(flag), t0);
    }
    const bool restarted = options_.zoh_strategy == ZohStrategy::kReinitEachSample;
    if (restarted && statistics.advances > 0) {
      const int flag = CVodeSetInitStep(mem, impl.restart_step_s);
      if (flag < 0) return failure("CVodeSetInitStep returned " + FlagName(flag), t0);
    }
    // Never step past the sample with the old input, whatever the strategy.
    int flag = CVodeSetStopTime(mem, t1);
    if (flag < 0) return failure("CVodeSetStopTime returned " + FlagName(flag), t0);
    sunrealtype t_reached = t0;
    if (restarted) {
      // The first step on its own, for the step it accepted: the next sample starts from it.
      flag = CVode(mem, t1, y, &t_reached, CV_ONE_STEP);
      if (flag >= 0) {
        sunrealtype h = 0.0;
        flag = CVodeGetLastStep(mem, &h);
        if (flag < 0) return failure("CVodeGetLastStep returned " + FlagName(flag), t_reached);
        impl.restart_step_s = h;
        if (options_.max_steps == 1 && t_reached < t1) flag = CV_TOO_MUCH_WORK;
      }
    }
    if (flag >= 0 && t_reached < t1) flag = CVode(mem, t1, y, &t_reached, CV_NORMAL);

    const long long advances = statistics.advances;
    statistics = impl.before_reinit;
    statistics += impl.CurrentCounters();
    statistics.advances = advances;

    if (flag < 0) {
      if (y_map.allFinite()) *x = y_map;
      return failure(FlagName(flag), t_reached);
    }
    *x = y_map;
    return AdvanceResult{true, {}, t1};
  } catch (const std::exception& e) {
    return failure(std::string("exception: ") + e.what(), t0);
  }
}

}  // namespace uvms
