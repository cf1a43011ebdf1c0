#include "integrators/plant_integrator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <variant>

#include "common/input_keys.h"
#include "common/json_reader.h"
#include "integrators/cvode_integrator.h"
#include "integrators/rk4_integrator.h"
#include "plant/kinematics.h"

namespace uvms {

namespace {

std::string FormatTime(double t) {
  std::ostringstream out;
  out.precision(6);
  out << std::fixed << t;
  return out.str();
}

// Why the plant cannot go on from state x (of a plant with num_dof = 6 + n) at time t, or empty.
std::string StateProblem(const StateVector& x, int num_dof, double t) {
  if (!x.allFinite()) return "non-finite state at t = " + FormatTime(t) + " s";
  const DofVector xi = x.head(num_dof);
  if (IsNearEulerSingularity(xi)) {
    return "Euler singularity: pitch theta = " + FormatNumber(xi[4]) +
           " rad at t = " + FormatTime(t) + " s";
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// The options' field tables. Each key of a study file's "integrator" object is one row, which
// reads it (ReadFields), writes it back (WriteFields, echoed into result tables) and checks a
// value built in code (CheckFields), so that a key, its bound and its unit are written once.

// An enumeration as a study file spells it: names[i] spells values[i].
template <typename E, std::size_t N>
struct EnumSpelling {
  std::array<E, N> values;
  std::array<std::string_view, N> names;
};

constexpr EnumSpelling<IntegratorKind, 2> kKinds{{IntegratorKind::kCvode, IntegratorKind::kRk4},
                                                 {"cvode", "rk4"}};
constexpr EnumSpelling<CvodeMethod, 2> kMethods{{CvodeMethod::kAdams, CvodeMethod::kBdf},
                                                {"adams", "bdf"}};
constexpr EnumSpelling<CvodeIteration, 3> kIterations{
    {CvodeIteration::kDefault, CvodeIteration::kFixedPoint, CvodeIteration::kNewton},
    {"default", "fixed_point", "newton"}};
constexpr EnumSpelling<ZohStrategy, 2> kZohStrategies{
    {ZohStrategy::kReinitEachSample, ZohStrategy::kStopTime}, {"reinit_each_sample", "stop_time"}};
constexpr EnumSpelling<CvodeJacobian, 2> kJacobians{
    {CvodeJacobian::kStructured, CvodeJacobian::kInternalDifferenceQuotient},
    {"structured", "internal_difference_quotient"}};

// A member of the options struct S and how its value is bounded.
template <typename S>
struct NumberMember {
  double S::*member;
  Range range;
};
template <typename S>
struct CountMember {
  long S::*member;
  IntegerRange range;
};
template <typename S, typename E>
struct EnumMember {
  E S::*member;
  std::span<const E> values;
  Keys names;  ///< names[i] spells values[i]
};

template <typename S, typename E, std::size_t N>
constexpr EnumMember<S, E> Spelled(E S::*member, const EnumSpelling<E, N>& spelling) {
  return {member, spelling.values, spelling.names};
}

template <typename E>
std::string_view NameOf(std::span<const E> values, Keys names, E value) {
  const auto it = std::find(values.begin(), values.end(), value);
  return it == values.end() ? std::string_view("unknown") : names[it - values.begin()];
}
template <typename E, std::size_t N>
std::string_view NameOf(const EnumSpelling<E, N>& spelling, E value) {
  return NameOf<E>(spelling.values, spelling.names, value);
}

// The enumerator `key` names, `fallback` when the key is missing.
template <typename E>
E ReadEnum(const JsonReader& in, std::string_view key, E fallback, std::span<const E> values,
           Keys names) {
  const std::string name = in.Enum(key, std::string(NameOf(values, names, fallback)), names);
  return values[std::find(names.begin(), names.end(), name) - names.begin()];
}

// One key of S: its name in a study file and the member it sets. Enums lists the enumeration
// types among S's members.
template <typename S, typename... Enums>
struct Field {
  std::string_view key;
  std::variant<NumberMember<S>, CountMember<S>, EnumMember<S, Enums>...> member;
  std::string_view description;  ///< one line, for the schema and the docs (common/input_keys.h)
};

using CvodeField = Field<CvodeOptions, CvodeMethod, CvodeIteration, ZohStrategy, CvodeJacobian>;
using Rk4Field = Field<Rk4Options>;

// Rows in the order of the header's documentation.
constexpr std::array<CvodeField, 8> kCvodeFields{{
    {"method", Spelled(&CvodeOptions::method, kMethods), "linear multistep method"},
    {"iteration", Spelled(&CvodeOptions::iteration, kIterations), "nonlinear iteration"},
    {"relative_tolerance",
     NumberMember<CvodeOptions>{&CvodeOptions::relative_tolerance, Range::Closed(1e-15, 0.1, "-")},
     "relative tolerance"},
    {"absolute_tolerance",
     NumberMember<CvodeOptions>{&CvodeOptions::absolute_tolerance,
                                Range::Positive("m | rad | m/s | rad/s")},
     "absolute tolerance"},
    {"max_steps", CountMember<CvodeOptions>{&CvodeOptions::max_steps, IntegerRange{.lower = 1}},
     "steps per sample"},
    {"max_step_s", NumberMember<CvodeOptions>{&CvodeOptions::max_step_s, Range::NonNegative("s")},
     "largest step, 0 for no limit"},
    {"zoh_strategy", Spelled(&CvodeOptions::zoh_strategy, kZohStrategies),
     "how a sample's held input is integrated"},
    {"jacobian", Spelled(&CvodeOptions::jacobian, kJacobians), "Jacobian of the right-hand side"},
}};
constexpr std::array<Rk4Field, 1> kRk4Fields{{
    {"max_substep_s", NumberMember<Rk4Options>{&Rk4Options::max_substep_s, Range::Positive("s")},
     "largest substep inside a sample"},
}};

template <typename F, std::size_t N>
constexpr std::array<std::string_view, N> KeysOf(const std::array<F, N>& fields) {
  std::array<std::string_view, N> keys;
  for (std::size_t i = 0; i < N; ++i) keys[i] = fields[i].key;
  return keys;
}
constexpr auto kCvodeKeys = KeysOf(kCvodeFields);
constexpr auto kRk4Keys = KeysOf(kRk4Fields);
template <typename... Visitors>
struct Overloaded : Visitors... {
  using Visitors::operator()...;
};
// C++20 deduces this without a guide; clang 14 (the fuzz build) does not yet.
template <typename... Visitors>
Overloaded(Visitors...) -> Overloaded<Visitors...>;

constexpr KeyTable<3> kIntegrator{
    "integrator",
    "the plant integrator (docs/integrators.md)",
    {{
        input::Enum("kind", kKinds.names, "cvode", "the integrator"),
        input::Object("cvode", "",
                      "CVODE's options (docs/integrators.md has the measurements "
                      "behind the defaults)"),
        input::Object("rk4", "", "fixed-step RK4's options"),
    }}};

// The table of S's fields as common/input_keys.h lists keys, each default S's own.
template <typename S, typename... Enums, std::size_t N>
InputObject InputObjectOf(std::string_view id, std::string_view description,
                          const std::array<Field<S, Enums...>, N>& fields) {
  const S defaults{};
  InputObject object{id, description, {}};
  for (const auto& field : fields) {
    object.keys.push_back(std::visit(
        Overloaded{
            [&](const NumberMember<S>& m) {
              return input::Number(field.key, m.range, defaults.*m.member, field.description);
            },
            [&](const CountMember<S>& m) {
              InputKey k = input::Integer(
                  field.key, m.range, static_cast<double>(defaults.*m.member), field.description);
              return k.InUnit("-");
            },
            [&]<typename E>(const EnumMember<S, E>& m) {
              return input::Enum(field.key, m.names, NameOf(m.values, m.names, defaults.*m.member),
                                 field.description);
            }},
        field.member));
  }
  return object;
}

// The keys present in `in`; a missing key keeps *options' value.
template <typename S, typename... Enums, std::size_t N>
void ReadFields(const JsonReader& in, const std::array<Field<S, Enums...>, N>& fields, S* options) {
  S& o = *options;
  for (const auto& field : fields) {
    const std::string_view key = field.key;
    std::visit(Overloaded{[&](const NumberMember<S>& m) {
                            o.*m.member = in.Number(key, o.*m.member, m.range);
                          },
                          [&](const CountMember<S>& m) {
                            o.*m.member = static_cast<long>(in.Integer(key, o.*m.member, m.range));
                          },
                          [&]<typename E>(const EnumMember<S, E>& m) {
                            o.*m.member = ReadEnum(in, key, o.*m.member, m.values, m.names);
                          }},
               field.member);
  }
}

template <typename S, typename... Enums, std::size_t N>
nlohmann::json WriteFields(const std::array<Field<S, Enums...>, N>& fields, const S& o) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& field : fields) {
    std::visit(Overloaded{[&](const NumberMember<S>& m) { j[field.key] = o.*m.member; },
                          [&](const CountMember<S>& m) { j[field.key] = o.*m.member; },
                          [&]<typename E>(const EnumMember<S, E>& m) {
                            j[field.key] = NameOf(m.values, m.names, o.*m.member);
                          }},
               field.member);
  }
  return j;
}

// The bounds of a value built in code, with the message a study file would get. Enumerations
// are not checked: a value of an enum type is one of its enumerators unless cast from an int.
template <typename S, typename... Enums, std::size_t N>
void CheckFields(const std::array<Field<S, Enums...>, N>& fields, const S& o,
                 const std::string& source, const std::string& json_path) {
  for (const auto& field : fields) {
    const std::string path = json_path + "/" + std::string(field.key);
    std::visit(Overloaded{[&](const NumberMember<S>& m) {
                            CheckNumber(o.*m.member, m.range, source, path);
                          },
                          [&](const CountMember<S>& m) {
                            // CheckNumber takes doubles; a count is read back from JSON instead,
                            // so that it is refused as "an integer >= 1" like a file's.
                            const nlohmann::json holder = {{field.key, o.*m.member}};
                            const std::array<std::string_view, 1> keys{field.key};
                            JsonReader(holder, source, json_path, keys).Integer(field.key, m.range);
                          },
                          [](const auto&) {}},
               field.member);
  }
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

PlantIntegrator::PlantIntegrator(const UvmsModel& model, const OceanCurrent* current,
                                 const Actuators* actuators, const FlowField* waves)
    : ode_(model, current, actuators, waves) {}

PlantIntegrator::~PlantIntegrator() = default;

void PlantIntegrator::Reset(double t0, const PlantState& x0) {
  if (!std::isfinite(t0)) throw std::invalid_argument("PlantIntegrator::Reset: t0 is not finite");
  const int n = ode_.model().num_dof();
  if (x0.xi.size() != n || x0.zeta.size() != n) {
    throw std::invalid_argument("PlantIntegrator::Reset: the state has " +
                                std::to_string(x0.xi.size()) + " + " +
                                std::to_string(x0.zeta.size()) + " entries, the model 2 x " +
                                std::to_string(n) + " (6 + n each)");
  }
  statistics_ = SolverStatistics{};
  failure_.clear();
  t_ = t0;
  x_.setZero(ode_.state_size());
  x_.head(2 * n) = x0.Stacked();
  initialized_ = true;
  DoReset(t0, x_);
}

AdvanceResult PlantIntegrator::Advance(double t1, const HeldInput& input, PlantState* state) {
  if (!initialized_) throw std::logic_error("PlantIntegrator::Advance before Reset");
  const int num_dof = ode_.model().num_dof();
  if (input.size() != ode_.input_size()) {
    throw std::invalid_argument("PlantIntegrator::Advance: the input has " +
                                std::to_string(input.size()) + " entries, the plant " +
                                std::to_string(ode_.input_size()));
  }
  if (!(t1 >= t_)) {
    throw std::logic_error("PlantIntegrator::Advance: t1 = " + FormatNumber(t1) +
                           " s is before the current time " + FormatNumber(t_) + " s");
  }
  AdvanceResult result{true, {}, t_};
  std::string problem;
  if (!failure_.empty()) {
    problem = "integrator already failed (" + failure_ + "); Reset() first";
  } else if (!input.allFinite()) {
    problem = "non-finite input tau at t = " + FormatTime(t_) + " s";
  } else {
    problem = StateProblem(x_, num_dof, t_);
  }
  if (problem.empty() && t1 > t_) {
    result = DoAdvance(t_, t1, input, &x_);
    ++statistics_.advances;
    if (result.ok) {
      result.time_s = t1;
      problem = StateProblem(x_, num_dof, t1);
    }
    t_ = result.time_s;
  }
  if (!problem.empty()) {
    result.ok = false;
    result.reason = problem;
  }
  if (!result.ok && failure_.empty()) failure_ = result.reason;
  if (state != nullptr) *state = PlantState::FromStacked(x_, num_dof);
  return result;
}

// ---------------------------------------------------------------------------------------------

void ValidateRk4Options(const Rk4Options& o, const std::string& source,
                        const std::string& json_path) {
  CheckFields(kRk4Fields, o, source, json_path);
}

void ValidateCvodeOptions(const CvodeOptions& c, const std::string& source,
                          const std::string& json_path) {
  CheckFields(kCvodeFields, c, source, json_path);
}

void ValidateIntegratorOptions(const IntegratorOptions& o, const std::string& source,
                               const std::string& json_path) {
  ValidateRk4Options(o.rk4, source, json_path + "/rk4");
  ValidateCvodeOptions(o.cvode, source, json_path + "/cvode");
}

IntegratorOptions ParseIntegratorOptions(const nlohmann::json& j, const std::string& source,
                                         const std::string& json_path) {
  const JsonReader in(j, source, json_path, kIntegrator);
  IntegratorOptions o;
  o.kind = ReadEnum<IntegratorKind>(in, "kind", o.kind, kKinds.values, kIntegrator["kind"].choices);
  if (const auto cvode = in.OptionalChild("cvode", kCvodeKeys)) {
    ReadFields(*cvode, kCvodeFields, &o.cvode);
  }
  if (const auto rk4 = in.OptionalChild("rk4", kRk4Keys)) ReadFields(*rk4, kRk4Fields, &o.rk4);
  return o;
}

std::vector<InputObject> IntegratorInputObjects() {
  return {kIntegrator.Object(),
          InputObjectOf("integrator.cvode",
                        "CVODE's options (docs/integrators.md has the measurements behind the "
                        "defaults)",
                        kCvodeFields),
          InputObjectOf("integrator.rk4", "fixed-step RK4's options", kRk4Fields)};
}

void to_json(nlohmann::json& j, const IntegratorOptions& o) {
  j = nlohmann::json{{"kind", NameOf(kKinds, o.kind)},
                     {"cvode", WriteFields(kCvodeFields, o.cvode)},
                     {"rk4", WriteFields(kRk4Fields, o.rk4)}};
}

void from_json(const nlohmann::json& j, IntegratorOptions& options) {
  options = ParseIntegratorOptions(j, "<json>", "");
}

std::unique_ptr<PlantIntegrator> MakePlantIntegrator(const IntegratorOptions& options,
                                                     const UvmsModel& model,
                                                     const OceanCurrent* current,
                                                     const Actuators* actuators,
                                                     const FlowField* waves) {
  ValidateIntegratorOptions(options, "integrator options", "");
  switch (options.kind) {
    case IntegratorKind::kRk4:
      return std::make_unique<Rk4Integrator>(model, current, options.rk4, actuators, waves);
    case IntegratorKind::kCvode:
      return std::make_unique<CvodeIntegrator>(model, current, options.cvode, actuators, waves);
  }
  throw std::invalid_argument("MakePlantIntegrator: unknown integrator kind");
}

}  // namespace uvms
