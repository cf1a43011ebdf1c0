#include "integrators/plant_integrator.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "integrators/cvode_integrator.h"
#include "integrators/rk4_integrator.h"
#include "plant/input_error.h"
#include "plant/kinematics.h"

namespace uvms {

namespace {

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::string FormatTime(double t) {
  std::ostringstream out;
  out.precision(6);
  out << std::fixed << t;
  return out.str();
}

// Why the plant cannot go on from state x at time t, or empty.
std::string StateProblem(const Vector16& x, double t) {
  if (!x.allFinite()) return "non-finite state at t = " + FormatTime(t) + " s";
  if (IsNearEulerSingularity(x.head<kNumDof>())) {
    return "Euler singularity: pitch theta = " + FormatNumber(x[4]) +
           " rad at t = " + FormatTime(t) + " s";
  }
  return {};
}

// Enumerations as they are spelled in a study file.
template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};
constexpr EnumName<IntegratorKind> kKindNames[] = {{IntegratorKind::kCvode, "cvode"},
                                                   {IntegratorKind::kRk4, "rk4"}};
constexpr EnumName<CvodeMethod> kMethodNames[] = {{CvodeMethod::kAdams, "adams"},
                                                  {CvodeMethod::kBdf, "bdf"}};
constexpr EnumName<CvodeIteration> kIterationNames[] = {
    {CvodeIteration::kDefault, "default"},
    {CvodeIteration::kFixedPoint, "fixed_point"},
    {CvodeIteration::kNewton, "newton"}};
constexpr EnumName<ZohStrategy> kZohNames[] = {
    {ZohStrategy::kReinitEachSample, "reinit_each_sample"}, {ZohStrategy::kStopTime, "stop_time"}};
constexpr EnumName<CvodeJacobian> kJacobianNames[] = {
    {CvodeJacobian::kStructured, "structured"},
    {CvodeJacobian::kInternalDifferenceQuotient, "internal_difference_quotient"}};

template <typename Enum, std::size_t N>
const char* NameOf(const EnumName<Enum> (&names)[N], Enum value) {
  for (const auto& entry : names) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

template <typename Enum, std::size_t N>
Enum ParseEnum(const EnumName<Enum> (&names)[N], const nlohmann::json& value,
               const std::string& source, const std::string& path) {
  std::string expected;
  for (const auto& entry : names) {
    expected += (expected.empty() ? "one of \"" : ", \"") + std::string(entry.name) + "\"";
  }
  if (value.is_string()) {
    for (const auto& entry : names) {
      if (value.get<std::string>() == entry.name) return entry.value;
    }
  }
  throw InputError(FormatInputError(source, path, value.dump(), expected));
}

double ParseNumber(const nlohmann::json& value, const std::string& source,
                   const std::string& path) {
  if (!value.is_number())
    throw InputError(FormatInputError(source, path, value.dump(), "a number"));
  return value.get<double>();
}

long ParseCount(const nlohmann::json& value, const std::string& source, const std::string& path) {
  if (!value.is_number_integer()) {
    throw InputError(FormatInputError(source, path, value.dump(), "an integer"));
  }
  return value.get<long>();
}

void RequireObject(const nlohmann::json& j, const std::string& source, const std::string& path) {
  if (!j.is_object()) throw InputError(FormatInputError(source, path, j.dump(), "an object"));
}

[[noreturn]] void UnknownKey(const std::string& source, const std::string& path,
                             const std::string& known) {
  throw InputError(FormatInputError(source, path, "unknown key", "one of " + known));
}

void RequireBound(bool ok, double value, const char* expected, const std::string& source,
                  const std::string& path) {
  if (!ok) throw InputError(FormatInputError(source, path, FormatNumber(value), expected));
}

}  // namespace

SolverStatistics& SolverStatistics::operator+=(const SolverStatistics& o) {
  advances += o.advances;
  steps += o.steps;
  rhs_evaluations += o.rhs_evaluations;
  jacobian_evaluations += o.jacobian_evaluations;
  jacobian_rhs_evaluations += o.jacobian_rhs_evaluations;
  error_test_failures += o.error_test_failures;
  nonlinear_iterations += o.nonlinear_iterations;
  nonlinear_solver_failures += o.nonlinear_solver_failures;
  linear_solver_setups += o.linear_solver_setups;
  reinitializations += o.reinitializations;
  return *this;
}

void to_json(nlohmann::json& j, const SolverStatistics& s) {
  j = nlohmann::json{{"advances", s.advances},
                     {"steps", s.steps},
                     {"rhs_evaluations", s.rhs_evaluations},
                     {"jacobian_evaluations", s.jacobian_evaluations},
                     {"jacobian_rhs_evaluations", s.jacobian_rhs_evaluations},
                     {"error_test_failures", s.error_test_failures},
                     {"nonlinear_iterations", s.nonlinear_iterations},
                     {"nonlinear_solver_failures", s.nonlinear_solver_failures},
                     {"linear_solver_setups", s.linear_solver_setups},
                     {"reinitializations", s.reinitializations}};
}

// ---------------------------------------------------------------------------------------------

PlantIntegrator::PlantIntegrator(const UvmsModel& model, const OceanCurrent* current)
    : ode_(model, current) {}

PlantIntegrator::~PlantIntegrator() = default;

void PlantIntegrator::Reset(double t0, const PlantState& x0) {
  if (!std::isfinite(t0)) throw std::invalid_argument("PlantIntegrator::Reset: t0 is not finite");
  statistics_ = SolverStatistics{};
  failure_.clear();
  t_ = t0;
  x_ = PackState(x0);
  initialized_ = true;
  DoReset(t0, x_);
}

AdvanceResult PlantIntegrator::Advance(double t1, const Vector8& tau, PlantState* state) {
  if (!initialized_) throw std::logic_error("PlantIntegrator::Advance before Reset");
  if (!(t1 >= t_)) {
    throw std::logic_error("PlantIntegrator::Advance: t1 = " + FormatNumber(t1) +
                           " s is before the current time " + FormatNumber(t_) + " s");
  }
  AdvanceResult result{true, {}, t_};
  std::string problem;
  if (!failure_.empty()) {
    problem = "integrator already failed (" + failure_ + "); Reset() first";
  } else if (!tau.allFinite()) {
    problem = "non-finite input tau at t = " + FormatTime(t_) + " s";
  } else {
    problem = StateProblem(x_, t_);
  }
  if (problem.empty() && t1 > t_) {
    result = DoAdvance(t_, t1, tau, &x_);
    ++statistics_.advances;
    if (result.ok) {
      result.time_s = t1;
      problem = StateProblem(x_, t1);
    }
    t_ = result.time_s;
  }
  if (!problem.empty()) {
    result.ok = false;
    result.reason = problem;
  }
  if (!result.ok && failure_.empty()) failure_ = result.reason;
  if (state != nullptr) *state = UnpackState(x_);
  return result;
}

// ---------------------------------------------------------------------------------------------

void ValidateRk4Options(const Rk4Options& o, const std::string& source,
                        const std::string& json_path) {
  RequireBound(std::isfinite(o.max_substep_s) && o.max_substep_s > 0.0, o.max_substep_s,
               "a number > 0", source, json_path + "/max_substep_s");
}

void ValidateCvodeOptions(const CvodeOptions& c, const std::string& source,
                          const std::string& json_path) {
  const std::string path = json_path + "/";
  RequireBound(std::isfinite(c.relative_tolerance) && c.relative_tolerance >= 1e-15 &&
                   c.relative_tolerance <= 1e-1,
               c.relative_tolerance, "a number in [1e-15, 0.1]", source,
               path + "relative_tolerance");
  RequireBound(std::isfinite(c.absolute_tolerance) && c.absolute_tolerance > 0.0,
               c.absolute_tolerance, "a number > 0", source, path + "absolute_tolerance");
  RequireBound(c.max_steps > 0, static_cast<double>(c.max_steps), "an integer > 0", source,
               path + "max_steps");
  RequireBound(std::isfinite(c.max_step_s) && c.max_step_s >= 0.0, c.max_step_s,
               "a number >= 0 (0: no limit)", source, path + "max_step_s");
}

void ValidateIntegratorOptions(const IntegratorOptions& o, const std::string& source,
                               const std::string& json_path) {
  ValidateRk4Options(o.rk4, source, json_path + "/rk4");
  ValidateCvodeOptions(o.cvode, source, json_path + "/cvode");
}

IntegratorOptions ParseIntegratorOptions(const nlohmann::json& j, const std::string& source,
                                         const std::string& json_path) {
  RequireObject(j, source, json_path);
  IntegratorOptions o;
  for (const auto& [key, value] : j.items()) {
    const std::string path = json_path + "/" + key;
    if (key == "kind") {
      o.kind = ParseEnum(kKindNames, value, source, path);
    } else if (key == "rk4") {
      RequireObject(value, source, path);
      for (const auto& [rk4_key, rk4_value] : value.items()) {
        if (rk4_key != "max_substep_s") UnknownKey(source, path + "/" + rk4_key, "max_substep_s");
        o.rk4.max_substep_s = ParseNumber(rk4_value, source, path + "/" + rk4_key);
      }
    } else if (key == "cvode") {
      RequireObject(value, source, path);
      CvodeOptions& c = o.cvode;
      for (const auto& [k, v] : value.items()) {
        const std::string p = path + "/" + k;
        if (k == "method") {
          c.method = ParseEnum(kMethodNames, v, source, p);
        } else if (k == "iteration") {
          c.iteration = ParseEnum(kIterationNames, v, source, p);
        } else if (k == "relative_tolerance") {
          c.relative_tolerance = ParseNumber(v, source, p);
        } else if (k == "absolute_tolerance") {
          c.absolute_tolerance = ParseNumber(v, source, p);
        } else if (k == "max_steps") {
          c.max_steps = ParseCount(v, source, p);
        } else if (k == "max_step_s") {
          c.max_step_s = ParseNumber(v, source, p);
        } else if (k == "zoh_strategy") {
          c.zoh_strategy = ParseEnum(kZohNames, v, source, p);
        } else if (k == "jacobian") {
          c.jacobian = ParseEnum(kJacobianNames, v, source, p);
        } else {
          UnknownKey(source, p,
                     "method, iteration, relative_tolerance, absolute_tolerance, max_steps, "
                     "max_step_s, zoh_strategy, jacobian");
        }
      }
    } else {
      UnknownKey(source, path, "kind, cvode, rk4");
    }
  }
  ValidateIntegratorOptions(o, source, json_path);
  return o;
}

void to_json(nlohmann::json& j, const IntegratorOptions& o) {
  const CvodeOptions& c = o.cvode;
  j = nlohmann::json{{"kind", NameOf(kKindNames, o.kind)},
                     {"cvode",
                      {{"method", NameOf(kMethodNames, c.method)},
                       {"iteration", NameOf(kIterationNames, c.iteration)},
                       {"relative_tolerance", c.relative_tolerance},
                       {"absolute_tolerance", c.absolute_tolerance},
                       {"max_steps", c.max_steps},
                       {"max_step_s", c.max_step_s},
                       {"zoh_strategy", NameOf(kZohNames, c.zoh_strategy)},
                       {"jacobian", NameOf(kJacobianNames, c.jacobian)}}},
                     {"rk4", {{"max_substep_s", o.rk4.max_substep_s}}}};
}

void from_json(const nlohmann::json& j, IntegratorOptions& options) {
  options = ParseIntegratorOptions(j, "<json>", "");
}

std::unique_ptr<PlantIntegrator> MakePlantIntegrator(const IntegratorOptions& options,
                                                     const UvmsModel& model,
                                                     const OceanCurrent* current) {
  ValidateIntegratorOptions(options, "integrator options", "");
  switch (options.kind) {
    case IntegratorKind::kRk4:
      return std::make_unique<Rk4Integrator>(model, current, options.rk4);
    case IntegratorKind::kCvode:
      return std::make_unique<CvodeIntegrator>(model, current, options.cvode);
  }
  throw std::invalid_argument("MakePlantIntegrator: unknown integrator kind");
}

}  // namespace uvms
