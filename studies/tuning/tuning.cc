#include "studies/tuning/tuning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <nlopt.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "plant/input_error.h"
#include "studies/analysis/json_input.h"
#include "studies/analysis/metrics.h"
#include "studies/scaleout/parallel.h"
#include "studies/analysis/statistics.h"
#include "studies/simulation/trial.h"

namespace uvms::tuning {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --- Algorithms -------------------------------------------------------------------------------

struct AlgorithmInfo {
  const char* name;
  nlopt::algorithm id;
  bool global;
  bool constraints;  // takes inequality constraints natively
  bool random;       // draws from NLopt's generator, so the seed matters
};

// The derivative-free algorithms of NLopt 2.7 that need nothing but bounds; MLSL and AUGLAG
// are left out because they wrap a second, local algorithm of their own.
constexpr AlgorithmInfo kAlgorithms[] = {
    {"GN_DIRECT", nlopt::GN_DIRECT, true, false, false},
    {"GN_DIRECT_L", nlopt::GN_DIRECT_L, true, false, false},
    {"GN_DIRECT_L_RAND", nlopt::GN_DIRECT_L_RAND, true, false, true},
    {"GN_CRS2_LM", nlopt::GN_CRS2_LM, true, false, true},
    {"GN_ISRES", nlopt::GN_ISRES, true, true, true},
    {"GN_ESCH", nlopt::GN_ESCH, true, false, true},
    {"LN_SBPLX", nlopt::LN_SBPLX, false, false, false},
    {"LN_BOBYQA", nlopt::LN_BOBYQA, false, false, false},
    {"LN_COBYLA", nlopt::LN_COBYLA, false, true, false},
    {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, false, false, false},
    {"LN_PRAXIS", nlopt::LN_PRAXIS, false, false, true},
};

const AlgorithmInfo* FindAlgorithm(const std::string& name) {
  for (const AlgorithmInfo& a : kAlgorithms) {
    if (name == a.name) return &a;
  }
  return nullptr;
}

std::vector<std::string> AlgorithmNames(bool global) {
  std::vector<std::string> names;
  for (const AlgorithmInfo& a : kAlgorithms) {
    if (a.global == global) names.emplace_back(a.name);
  }
  return names;
}

// NLopt's own names: "MAXEVAL_REACHED", "XTOL_REACHED", ...
std::string ResultName(nlopt::result r) {
  const char* name = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return name != nullptr ? name : "RESULT " + std::to_string(static_cast<int>(r));
}

// --- Minimize ---------------------------------------------------------------------------------

// The points seen so far, each evaluated once, and the best of them.
class PointLog {
 public:
  PointLog(const PointFunction& f, std::size_t dimension) : f_(f), dimension_(dimension) {}

  // Index of u's point, evaluating it if new.
  std::size_t Evaluate(const std::vector<double>& u, const std::string& phase) {
    if (const auto it = index_.find(u); it != index_.end()) return it->second;
    PointValue value = f_(u);
    if (!std::isfinite(value.cost)) {
      throw std::invalid_argument("tuning objective returned a non-finite cost");
    }
    for (double g : value.excess) {
      if (!std::isfinite(g)) {
        throw std::invalid_argument("tuning objective returned a non-finite constraint value");
      }
    }
    if (!result_.points.empty() && value.excess.size() != result_.points[0].value.excess.size()) {
      throw std::invalid_argument("tuning objective changed its number of constraints");
    }
    const std::size_t i = result_.points.size();
    result_.points.push_back({u, std::move(value), phase});
    index_.emplace(u, i);
    if (i > 0 && Better(result_.points[i].value, result_.points[result_.best].value)) {
      result_.best = i;
    }
    return i;
  }

  const OptimizerPoint& point(std::size_t i) const { return result_.points[i]; }
  const OptimizerPoint& best() const { return result_.points[result_.best]; }
  std::size_t size() const { return result_.points.size(); }
  std::size_t num_constraints() const { return result_.points[0].value.excess.size(); }
  std::size_t dimension() const { return dimension_; }
  OptimizerResult& result() { return result_; }

 private:
  const PointFunction& f_;
  std::size_t dimension_;
  std::map<std::vector<double>, std::size_t> index_;
  OptimizerResult result_;
};

// What NLopt's callbacks of one phase share.
struct PhaseRun {
  PointLog* log = nullptr;
  nlopt::opt* opt = nullptr;
  std::string phase;
  int budget = 0;
  bool native = false;
  double penalty = 0.0;
  PhaseSummary summary;
  bool budget_exhausted = false;
  std::exception_ptr error;

  double Objective(const PointValue& v) const {
    return native ? v.cost : v.cost + penalty * v.Violation();
  }
};

struct ConstraintRun {
  PhaseRun* run = nullptr;
  std::size_t j = 0;
};

// Exceptions must not cross NLopt's C code: they are kept, NLopt is stopped, and Minimize
// rethrows them.
double PhaseObjective(unsigned n, const double* x, double* /*grad*/, void* data) {
  PhaseRun& run = *static_cast<PhaseRun*>(data);
  try {
    // CRS2 and ISRES may ask for a few points past maxeval; the budget is a promise on the
    // number of (expensive) evaluations, so it is enforced here.
    if (run.summary.calls >= run.budget) {
      run.budget_exhausted = true;
      run.opt->force_stop();
      return run.Objective(run.log->best().value);
    }
    ++run.summary.calls;
    const std::size_t before = run.log->size();
    const std::size_t i = run.log->Evaluate(std::vector<double>(x, x + n), run.phase);
    if (run.log->size() > before) ++run.summary.new_points;
    return run.Objective(run.log->point(i).value);
  } catch (...) {
    run.error = std::current_exception();
    run.opt->force_stop();
    return 0.0;
  }
}

// NLopt evaluates the objective before the constraints at each point (COBYLA, ISRES), so this
// is a look-up of the point just evaluated.
double PhaseConstraint(unsigned n, const double* x, double* /*grad*/, void* data) {
  const ConstraintRun& c = *static_cast<ConstraintRun*>(data);
  PhaseRun& run = *c.run;
  try {
    const std::size_t before = run.log->size();
    const std::size_t i = run.log->Evaluate(std::vector<double>(x, x + n), run.phase);
    if (run.log->size() > before) ++run.summary.new_points;
    return run.log->point(i).value.excess[c.j];
  } catch (...) {
    run.error = std::current_exception();
    run.opt->force_stop();
    return 0.0;
  }
}

std::vector<double> ClampToUnitBox(std::vector<double> u) {
  for (double& x : u) x = std::clamp(x, 0.0, 1.0);
  return u;
}

PhaseSummary RunPhase(PointLog& log, const std::string& phase, const AlgorithmInfo& algorithm,
                      int budget, const std::vector<double>& x0, const AlgorithmSettings& s,
                      double penalty) {
  const std::size_t n = log.dimension();
  nlopt::opt opt(algorithm.id, static_cast<unsigned>(n));
  PhaseRun run;
  run.log = &log;
  run.opt = &opt;
  run.phase = phase;
  run.budget = budget;
  run.native = algorithm.constraints && log.num_constraints() > 0;
  run.penalty = penalty;
  run.summary.phase = phase;
  run.summary.algorithm = algorithm.name;
  run.summary.native_constraints = run.native;
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(PhaseObjective, &run);
  std::vector<ConstraintRun> constraints(run.native ? log.num_constraints() : 0);
  for (std::size_t j = 0; j < constraints.size(); ++j) {
    constraints[j] = {&run, j};
    opt.add_inequality_constraint(PhaseConstraint, &constraints[j], 0.0);
  }
  opt.set_maxeval(budget);
  if (!algorithm.global) {
    opt.set_xtol_rel(s.xtol_rel);
    opt.set_ftol_rel(s.ftol_rel);
    opt.set_initial_step(std::vector<double>(n, s.local_initial_step));
  } else if (algorithm.id == nlopt::GN_CRS2_LM || algorithm.id == nlopt::GN_ISRES ||
             algorithm.id == nlopt::GN_ESCH) {
    // NLopt's default populations (10 (n + 1) for CRS2, 20 (n + 1) for ISRES) can exceed a
    // simulation-sized budget, which would end the search before its first generation.
    const int fallback = algorithm.id == nlopt::GN_CRS2_LM ? 10 * static_cast<int>(n + 1)
                                                           : 20 * static_cast<int>(n + 1);
    if (fallback > budget / 2) {
      opt.set_population(static_cast<unsigned>(std::max<int>(static_cast<int>(n) + 2, budget / 3)));
    }
  }
  nlopt::srand(s.seed);
  std::vector<double> x = ClampToUnitBox(x0);
  double f = 0.0;
  try {
    run.summary.outcome = ResultName(opt.optimize(x, f));
  } catch (const nlopt::roundoff_limited&) {
    run.summary.outcome = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    run.summary.outcome = run.budget_exhausted ? "MAXEVAL_REACHED" : "FORCED_STOP";
  } catch (const std::invalid_argument& e) {
    if (run.error) std::rethrow_exception(run.error);
    throw std::invalid_argument(std::string("NLopt refused ") + algorithm.name + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::runtime_error& e) {
    // NLOPT_FAILURE: the phase is over; whatever it found is kept.
    run.summary.outcome = std::string("FAILURE: ") + e.what();
  }
  if (run.error) std::rethrow_exception(run.error);
  return run.summary;
}

}  // namespace

const std::vector<std::string>& GlobalAlgorithms() {
  static const std::vector<std::string> names = AlgorithmNames(true);
  return names;
}

const std::vector<std::string>& LocalAlgorithms() {
  static const std::vector<std::string> names = AlgorithmNames(false);
  return names;
}

bool HandlesConstraints(const std::string& algorithm) {
  const AlgorithmInfo* a = FindAlgorithm(algorithm);
  return a != nullptr && a->constraints;
}

double PointValue::Violation() const {
  double v = 0.0;
  for (double g : excess) v += std::max(0.0, g);
  return v;
}

bool Better(const PointValue& a, const PointValue& b) {
  const double va = a.Violation(), vb = b.Violation();
  if ((va == 0.0) != (vb == 0.0)) return va == 0.0;
  if (va == 0.0) return a.cost < b.cost;
  return va < vb || (va == vb && a.cost < b.cost);
}

OptimizerResult Minimize(const PointFunction& f, std::size_t dimension,
                         const std::vector<double>& start, const AlgorithmSettings& settings,
                         double constraint_penalty) {
  if (dimension == 0) throw std::invalid_argument("Minimize: no variables");
  if (start.size() != dimension) {
    throw std::invalid_argument("Minimize: start has " + std::to_string(start.size()) +
                                " coordinates, expected " + std::to_string(dimension));
  }
  const auto algorithm = [](const std::string& name, bool global) -> const AlgorithmInfo* {
    if (name == "none") return nullptr;
    const AlgorithmInfo* a = FindAlgorithm(name);
    if (a == nullptr || a->global != global) {
      throw std::invalid_argument("Minimize: unknown " + std::string(global ? "global" : "local") +
                                  " algorithm '" + name + "'");
    }
    return a;
  };
  const AlgorithmInfo* global = algorithm(settings.global, true);
  const AlgorithmInfo* local = algorithm(settings.local, false);

  PointLog log(f, dimension);
  log.Evaluate(start, "start");
  if (global != nullptr && settings.global_evaluations > 0) {
    log.result().phases.push_back(RunPhase(log, "global", *global, settings.global_evaluations,
                                           start, settings, constraint_penalty));
  }
  if (local != nullptr && settings.local_evaluations > 0) {
    const std::vector<double> from = log.best().u;
    log.result().phases.push_back(RunPhase(log, "local", *local, settings.local_evaluations, from,
                                           settings, constraint_penalty));
  }
  return std::move(log.result());
}

// --- The tune file ----------------------------------------------------------------------------

namespace {

TrialRange ParseRange(const JsonInput& in, const json& node, const std::string& path,
                      TrialRange fallback) {
  if (node.is_null()) return fallback;
  const std::string expected = "[begin, end): two integers, 0 <= begin, begin + 2 <= end";
  if (!node.is_array() || node.size() != 2 || !node[0].is_number_integer() ||
      !node[1].is_number_integer()) {
    in.Fail(path, node, expected);
  }
  const TrialRange r{node[0].get<std::int64_t>(), node[1].get<std::int64_t>()};
  // Two trials at least: a confidence interval needs a standard deviation.
  if (r.begin < 0 || r.end < r.begin + 2 || r.end > (std::int64_t{1} << 40)) {
    in.Fail(path, node, expected);
  }
  return r;
}

void CheckMetric(const JsonInput& in, const std::string& path, const std::string& name) {
  static const std::vector<std::string> names = MetricNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    in.Fail(path, name,
            "a metric name, e.g. rms_position_error_m, rms_attitude_error_deg, tv_tau_per_s, "
            "effort_N2_s (`uvmsbench simulate` prints them all)");
  }
}

std::vector<double> ParseNumbers(const JsonInput& in, const json& node, const std::string& path,
                                 double lower, const std::string& expected) {
  if (!node.is_array() || node.empty()) in.Fail(path, node, expected);
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const json& x = node[i];
    if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < lower) {
      in.Fail(path + "/" + std::to_string(i), x, expected);
    }
    out.push_back(x.get<double>());
  }
  return out;
}

std::vector<ParameterChoice> ParseParameterList(const JsonInput& in, const json& node,
                                                const std::string& path) {
  const std::string expected =
      "an array of parameter names or {\"name\", \"lower\", \"upper\"} objects";
  if (!node.is_array()) in.Fail(path, node, expected);
  std::vector<ParameterChoice> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string here = path + "/" + std::to_string(i);
    const json& entry = node[i];
    ParameterChoice choice;
    if (entry.is_string()) {
      choice.name = entry.get<std::string>();
    } else if (entry.is_object()) {
      in.Object(entry, here, {"name", "lower", "upper"});
      choice.name = in.String(entry, here, "name", "");
      if (choice.name.empty()) in.Fail(here + "/name", entry.value("name", json()), "a name");
      const double inf = std::numeric_limits<double>::infinity();
      if (entry.contains("lower")) choice.lower = in.Number(entry, here, "lower", 0.0, -inf, inf);
      if (entry.contains("upper")) choice.upper = in.Number(entry, here, "upper", 0.0, -inf, inf);
    } else {
      in.Fail(here, entry, expected);
    }
    out.push_back(std::move(choice));
  }
  return out;
}

// Every tunable parameter of a controller, for a tune file that names none.
std::vector<ParameterChoice> AllTunable(const ControllerEntry& entry) {
  std::vector<ParameterChoice> out;
  for (const ParameterDescription& d : entry.parameters) {
    if (d.tunable) out.push_back({d.name, std::nullopt, std::nullopt});
  }
  return out;
}

}  // namespace

TuneSpec ParseTuneFile(const json& document, const std::string& source,
                       const ControllerRegistry& registry) {
  const JsonInput in(source);
  in.Object(document, "",
            {"schema", "name", "description", "study", "study_overrides", "controller",
             "controllers", "parameters", "per_dof", "cost", "training_trials", "validation_trials",
             "algorithm", "pareto"});
  TuneSpec spec;
  spec.source = source;
  spec.document = document;
  if (in.String(document, "", "schema", "") != "uvmsbench.tune/1") {
    in.Fail("/schema", document.value("schema", json()), "\"uvmsbench.tune/1\"");
  }

  // The study, with its overrides, parsed now so that a bad study is refused before any trial.
  const std::string study = in.String(document, "", "study", "");
  if (study.empty()) in.Fail("/study", document.value("study", json()), "a study file path");
  const std::filesystem::path folder = std::filesystem::path(source).parent_path();
  spec.study_path = std::filesystem::path(study).is_absolute() ? study : (folder / study).string();
  spec.study_document = ReadJsonFile(spec.study_path);
  if (document.contains("study_overrides")) {
    const json& overrides = document["study_overrides"];
    if (!overrides.is_object()) {
      in.Fail("/study_overrides", overrides, "an object {\"dotted.key\": value}");
    }
    for (auto it = overrides.begin(); it != overrides.end(); ++it) {
      try {
        ApplyOverride(&spec.study_document, it.key() + "=" + it.value().dump());
      } catch (const InputError& e) {
        in.Fail("/study_overrides/" + it.key(), it.value(),
                std::string("an override ApplyOverride accepts (") + e.what() + ")");
      }
    }
  }
  const Study parsed = ParseStudy(spec.study_document, spec.study_path, registry);

  // Controllers.
  if (document.contains("controller") == document.contains("controllers")) {
    in.Fail("/controller", document.value("controller", json()),
            "exactly one of \"controller\": NAME or \"controllers\": [NAME, ...]");
  }
  if (document.contains("controller")) {
    spec.controllers.push_back(in.String(document, "", "controller", ""));
  } else {
    const json& list = document["controllers"];
    if (!list.is_array() || list.empty()) {
      in.Fail("/controllers", list, "a non-empty array of controller names");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string()) in.Fail("/controllers/" + std::to_string(i), list[i], "a name");
      spec.controllers.push_back(list[i].get<std::string>());
    }
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < spec.controllers.size(); ++i) {
    const std::string& name = spec.controllers[i];
    if (!registry.Contains(name)) {
      std::string known;
      for (const std::string& n : registry.Names()) known += (known.empty() ? "" : ", ") + n;
      in.Fail(document.contains("controller") ? "/controller" : "/controllers/" + std::to_string(i),
              name, "a registered controller: " + known);
    }
    if (!seen.insert(name).second) {
      in.Fail("/controllers/" + std::to_string(i), name, "each controller once");
    }
  }

  // Parameters: one list for every controller, or one per controller.
  const json parameters = document.value("parameters", json());
  for (const std::string& name : spec.controllers) {
    if (parameters.is_null()) {
      spec.parameters[name] = AllTunable(registry.Find(name));
    } else if (!parameters.is_object()) {
      spec.parameters[name] = ParseParameterList(in, parameters, "/parameters");
    }
  }
  if (parameters.is_object()) {
    for (auto it = parameters.begin(); it != parameters.end(); ++it) {
      if (std::find(spec.controllers.begin(), spec.controllers.end(), it.key()) ==
          spec.controllers.end()) {
        in.Fail("/parameters/" + it.key(), it.value(), "a controller this file tunes");
      }
    }
    for (const std::string& name : spec.controllers) {
      if (!parameters.contains(name)) {
        spec.parameters[name] = AllTunable(registry.Find(name));
      } else {
        spec.parameters[name] = ParseParameterList(in, parameters[name], "/parameters/" + name);
      }
    }
  }

  const json per_dof = document.value("per_dof", json(false));
  if (per_dof == json(false)) {
    spec.grouping = DofGrouping::kAll;
  } else if (per_dof == json(true)) {
    spec.grouping = DofGrouping::kEach;
  } else if (per_dof == json("groups")) {
    spec.grouping = DofGrouping::kGroups;
  } else {
    in.Fail("/per_dof", per_dof,
            "false (one value for all DOFs), \"groups\" (translation, rotation, joints) or true "
            "(each DOF)");
  }

  // Cost.
  if (document.contains("cost")) {
    const json& cost = document["cost"];
    in.Object(cost, "/cost",
              {"weights", "constraints", "failure_penalty", "constraint_penalty", "references"});
    if (cost.contains("weights")) {
      const json& weights = cost["weights"];
      if (!weights.is_object() || weights.empty()) {
        in.Fail("/cost/weights", weights, "an object {metric: weight >= 0}");
      }
      spec.cost.weights.clear();
      for (auto it = weights.begin(); it != weights.end(); ++it) {
        const std::string path = "/cost/weights/" + it.key();
        CheckMetric(in, path, it.key());
        spec.cost.weights[it.key()] = in.Number(weights, "/cost/weights", it.key().c_str(), 0.0,
                                                0.0, std::numeric_limits<double>::max());
      }
    }
    if (cost.contains("constraints")) {
      const json& list = cost["constraints"];
      if (!list.is_array()) in.Fail("/cost/constraints", list, "an array of {metric, max}");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string here = "/cost/constraints/" + std::to_string(i);
        in.Object(list[i], here, {"metric", "max"});
        MetricConstraint c;
        c.metric = in.String(list[i], here, "metric", "");
        CheckMetric(in, here + "/metric", c.metric);
        if (!list[i].contains("max")) in.Fail(here + "/max", json(), "a bound > 0");
        c.max = in.Number(list[i], here, "max", 0.0, std::numeric_limits<double>::min(),
                          std::numeric_limits<double>::max());
        spec.cost.constraints.push_back(c);
      }
    }
    spec.cost.failure_penalty =
        in.Number(cost, "/cost", "failure_penalty", spec.cost.failure_penalty, 1.0, 1e12);
    spec.cost.constraint_penalty =
        in.Number(cost, "/cost", "constraint_penalty", spec.cost.constraint_penalty, 0.0, 1e12);
    if (cost.contains("references")) {
      const json& refs = cost["references"];
      if (!refs.is_object()) in.Fail("/cost/references", refs, "an object {metric: value > 0}");
      for (auto it = refs.begin(); it != refs.end(); ++it) {
        CheckMetric(in, "/cost/references/" + it.key(), it.key());
        spec.cost.references[it.key()] =
            in.Number(refs, "/cost/references", it.key().c_str(), 1.0,
                      std::numeric_limits<double>::min(), std::numeric_limits<double>::max());
      }
    }
  }
  bool any_weight = false;
  for (const auto& [metric, w] : spec.cost.weights) any_weight = any_weight || w > 0.0;
  if (!any_weight) {
    in.Fail("/cost/weights", document.at("cost").at("weights"), "at least one positive weight");
  }

  spec.training =
      ParseRange(in, document.value("training_trials", json()), "/training_trials", spec.training);
  spec.validation = ParseRange(in, document.value("validation_trials", json()),
                               "/validation_trials", spec.validation);
  if (spec.training.Overlaps(spec.validation)) {
    in.Fail("/validation_trials", document.value("validation_trials", json()),
            "a range disjoint from training_trials [" + std::to_string(spec.training.begin) + ", " +
                std::to_string(spec.training.end) + "): held-out trials");
  }

  // Algorithm.
  if (document.contains("algorithm")) {
    const json& a = document["algorithm"];
    in.Object(a, "/algorithm",
              {"global", "local", "global_evaluations", "local_evaluations", "xtol_rel", "ftol_rel",
               "local_initial_step", "seed"});
    AlgorithmSettings& s = spec.algorithm;
    const auto choice = [&](const char* key, const std::string& fallback, bool global) {
      const json value = a.value(key, json(fallback));
      const std::string name =
          value.is_null() ? "none" : (value.is_string() ? value.get<std::string>() : "");
      const std::vector<std::string>& known = global ? GlobalAlgorithms() : LocalAlgorithms();
      if (name != "none" && std::find(known.begin(), known.end(), name) == known.end()) {
        std::string list;
        for (const std::string& n : known) list += n + ", ";
        in.Fail(std::string("/algorithm/") + key, value, "one of: " + list + "none");
      }
      return name;
    };
    s.global = choice("global", s.global, true);
    s.local = choice("local", s.local, false);
    s.global_evaluations = static_cast<int>(
        in.Integer(a, "/algorithm", "global_evaluations", s.global_evaluations, 0, 100000));
    s.local_evaluations = static_cast<int>(
        in.Integer(a, "/algorithm", "local_evaluations", s.local_evaluations, 0, 100000));
    s.xtol_rel = in.Number(a, "/algorithm", "xtol_rel", s.xtol_rel, 0.0, 1.0);
    s.ftol_rel = in.Number(a, "/algorithm", "ftol_rel", s.ftol_rel, 0.0, 1.0);
    s.local_initial_step =
        in.Number(a, "/algorithm", "local_initial_step", s.local_initial_step, 1e-6, 1.0);
    s.seed = static_cast<std::uint64_t>(in.Integer(a, "/algorithm", "seed",
                                                   static_cast<std::int64_t>(s.seed), 0,
                                                   std::numeric_limits<std::int64_t>::max()));
    const bool has_global = s.global != "none" && s.global_evaluations > 0;
    const bool has_local = s.local != "none" && s.local_evaluations > 0;
    if (!has_global && !has_local) {
      in.Fail("/algorithm", a, "a global or a local algorithm with a positive budget");
    }
  }

  // Pareto sweep settings (used with --pareto).
  if (document.contains("pareto")) {
    const json& p = document["pareto"];
    in.Object(p, "/pareto", {"metric", "y_metric", "weights", "bounds", "local_evaluations"});
    ParetoSettings& s = spec.pareto;
    s.metric = in.String(p, "/pareto", "metric", s.metric);
    CheckMetric(in, "/pareto/metric", s.metric);
    s.y_metric = in.String(p, "/pareto", "y_metric", s.y_metric);
    CheckMetric(in, "/pareto/y_metric", s.y_metric);
    if (p.contains("weights") && p.contains("bounds")) {
      in.Fail("/pareto/bounds", p["bounds"], "either weights or bounds, not both");
    }
    if (p.contains("weights")) {
      s.weights = ParseNumbers(in, p["weights"], "/pareto/weights", 0.0,
                               "a non-empty array of weights >= 0");
    }
    if (p.contains("bounds")) {
      s.bounds = ParseNumbers(in, p["bounds"], "/pareto/bounds", std::numeric_limits<double>::min(),
                              "a non-empty array of bounds > 0");
      s.weights.clear();
    }
    s.local_evaluations = static_cast<int>(
        in.Integer(p, "/pareto", "local_evaluations", s.local_evaluations, 1, 100000));
  }

  // The search spaces, built now so that every parameter problem is refused before any trial.
  for (std::size_t i = 0; i < spec.controllers.size(); ++i) {
    const std::string& name = spec.controllers[i];
    const std::string path =
        parameters.is_object() && parameters.contains(name) ? "/parameters/" + name : "/parameters";
    (void)SearchSpace(registry.Find(name), BaselineParameters(parsed, registry, name),
                      spec.parameters.at(name), spec.grouping, source, path);
  }
  return spec;
}

TuneSpec LoadTuneFile(const std::string& path, const ControllerRegistry& registry) {
  return ParseTuneFile(ReadJsonFile(path), path, registry);
}

json ToJson(const TuneSpec& spec) {
  json parameters = json::object();
  for (const auto& [controller, choices] : spec.parameters) {
    json list = json::array();
    for (const ParameterChoice& c : choices) {
      json entry = {{"name", c.name}};
      if (c.lower) entry["lower"] = *c.lower;
      if (c.upper) entry["upper"] = *c.upper;
      list.push_back(entry);
    }
    parameters[controller] = list;
  }
  json constraints = json::array();
  for (const MetricConstraint& c : spec.cost.constraints) {
    constraints.push_back({{"metric", c.metric}, {"max", c.max}});
  }
  const AlgorithmSettings& a = spec.algorithm;
  json pareto = {{"metric", spec.pareto.metric},
                 {"y_metric", spec.pareto.y_metric},
                 {"local_evaluations", spec.pareto.local_evaluations}};
  if (spec.pareto.bounds.empty()) {
    pareto["weights"] = spec.pareto.weights;
  } else {
    pareto["bounds"] = spec.pareto.bounds;
  }
  return {
      {"study", spec.study_path},
      {"controllers", spec.controllers},
      {"parameters", parameters},
      {"per_dof", spec.grouping == DofGrouping::kAll
                      ? json(false)
                      : (spec.grouping == DofGrouping::kEach ? json(true) : json("groups"))},
      {"cost",
       {{"weights", spec.cost.weights},
        {"constraints", constraints},
        {"failure_penalty", spec.cost.failure_penalty},
        {"constraint_penalty", spec.cost.constraint_penalty},
        {"references", spec.cost.references}}},
      {"training_trials", {spec.training.begin, spec.training.end}},
      {"validation_trials", {spec.validation.begin, spec.validation.end}},
      {"algorithm",
       {{"global", a.global},
        {"local", a.local},
        {"global_evaluations", a.global_evaluations},
        {"local_evaluations", a.local_evaluations},
        {"xtol_rel", a.xtol_rel},
        {"ftol_rel", a.ftol_rel},
        {"local_initial_step", a.local_initial_step},
        {"seed", a.seed}}},
      {"pareto", pareto},
  };
}

std::vector<std::string> TrackedMetrics(const TuneSpec& spec) {
  std::set<std::string> names = {"rms_position_error_m", "rms_attitude_error_deg",
                                 "rms_joint_error_deg", "tv_tau_per_s", "effort_N2_s"};
  for (const auto& [metric, w] : spec.cost.weights) names.insert(metric);
  for (const MetricConstraint& c : spec.cost.constraints) names.insert(c.metric);
  names.insert(spec.pareto.metric);
  names.insert(spec.pareto.y_metric);
  return {names.begin(), names.end()};
}

// --- The search space -------------------------------------------------------------------------

namespace {

struct DofGroup {
  const char* name;
  std::vector<int> dofs;
};

std::vector<DofGroup> Groups(DofGrouping grouping) {
  switch (grouping) {
    case DofGrouping::kAll:
      return {{"", {0, 1, 2, 3, 4, 5, 6, 7}}};
    case DofGrouping::kGroups:
      return {{"translation", {0, 1, 2}}, {"rotation", {3, 4, 5}}, {"joints", {6, 7}}};
    case DofGrouping::kEach:
      return {{"x", {0}},     {"y", {1}},   {"z", {2}},  {"phi", {3}},
              {"theta", {4}}, {"psi", {5}}, {"q1", {6}}, {"q2", {7}}};
  }
  return {};
}

std::string FormatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

SearchSpace::SearchSpace(const ControllerEntry& entry, const json& baseline,
                         const std::vector<ParameterChoice>& choices, DofGrouping grouping,
                         const std::string& source, const std::string& json_path)
    : entry_(&entry), baseline_(baseline) {
  const JsonInput in(source);
  std::string tunable;
  for (const ParameterDescription& d : entry.parameters) {
    if (d.tunable) tunable += (tunable.empty() ? "" : ", ") + d.name;
  }
  if (choices.empty()) {
    in.Fail(json_path, json::array(),
            "at least one tunable parameter of " + entry.name + ": " + tunable);
  }
  std::set<std::string> seen;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    const ParameterChoice& choice = choices[k];
    const std::string here = json_path + "/" + std::to_string(k);
    const auto it =
        std::find_if(entry.parameters.begin(), entry.parameters.end(),
                     [&](const ParameterDescription& d) { return d.name == choice.name; });
    if (it == entry.parameters.end()) {
      in.Fail(here, choice.name, "a tunable parameter of " + entry.name + ": " + tunable);
    }
    const ParameterDescription& d = *it;
    if (!d.tunable) {
      in.Fail(here, choice.name,
              "a tunable parameter of " + entry.name + " (" + d.name +
                  " is a switch or a safety limit): " + tunable);
    }
    if (!seen.insert(d.name).second) in.Fail(here, choice.name, "each parameter once");
    const std::string registry_bounds = "within the registry's bounds [" + FormatNumber(d.lower) +
                                        ", " + FormatNumber(d.upper) + "] " + d.unit;
    const double lower = choice.lower.value_or(d.lower);
    const double upper = choice.upper.value_or(d.upper);
    if (lower < d.lower) in.Fail(here + "/lower", lower, "a lower bound " + registry_bounds);
    if (upper > d.upper) in.Fail(here + "/upper", upper, "an upper bound " + registry_bounds);
    if (!(lower < upper)) in.Fail(here, json{{"lower", lower}, {"upper", upper}}, "lower < upper");

    if (!d.per_dof) {
      variables_.push_back({.name = d.name,
                            .parameter = d.name,
                            .dofs = {},
                            .ratio = Vector8::Ones(),
                            .log_scale = d.log_scale,
                            .lower = lower,
                            .upper = upper,
                            .baseline = ResolvedValue(baseline, d.name)});
      continue;
    }
    for (const DofGroup& group : Groups(grouping)) {
      std::string name = d.name;
      if (group.name[0] != '\0') name.append("[").append(group.name).append("]");
      SearchVariable v{.name = std::move(name),
                       .parameter = d.name,
                       .dofs = group.dofs,
                       .ratio = Vector8::Ones(),
                       .log_scale = d.log_scale};
      Vector8 base = Vector8::Zero();
      int lead = -1;
      for (int i : group.dofs) {
        base[i] = ResolvedValue(baseline, d.name, i);
        if (lead < 0 && base[i] != 0.0) lead = i;
      }
      v.baseline = lead < 0 ? 0.0 : base[lead];
      v.lower = -std::numeric_limits<double>::infinity();
      v.upper = std::numeric_limits<double>::infinity();
      for (int i : group.dofs) {
        const double r = lead < 0 ? 1.0 : base[i] / base[lead];
        v.ratio[i] = i == lead ? 1.0 : r;
        if (v.ratio[i] > 0.0) {
          v.lower = std::max(v.lower, lower / v.ratio[i]);
          v.upper = std::min(v.upper, upper / v.ratio[i]);
        } else if (v.ratio[i] < 0.0) {
          v.lower = std::max(v.lower, upper / v.ratio[i]);
          v.upper = std::min(v.upper, lower / v.ratio[i]);
        } else if (lower > 0.0 || upper < 0.0) {
          in.Fail(here, choice.name,
                  "bounds that include 0 for " + d.name + "[" + std::to_string(i) +
                      "], whose baseline 0 the tuner scales but cannot move");
        }
      }
      if (!(v.lower < v.upper)) {
        in.Fail(here, choice.name,
                "bounds that leave room for " + v.name +
                    " with the baseline's proportions between DOFs (or \"per_dof\": true)");
      }
      variables_.push_back(std::move(v));
    }
  }
}

std::vector<double> SearchSpace::BaselineValues() const {
  std::vector<double> out;
  for (const SearchVariable& v : variables_) out.push_back(v.baseline);
  return out;
}

std::vector<double> SearchSpace::ToUnit(const std::vector<double>& values) const {
  std::vector<double> u(variables_.size());
  for (std::size_t j = 0; j < variables_.size(); ++j) {
    const SearchVariable& v = variables_[j];
    u[j] = v.log_scale ? std::log(values[j] / v.lower) / std::log(v.upper / v.lower)
                       : (values[j] - v.lower) / (v.upper - v.lower);
  }
  return u;
}

std::vector<double> SearchSpace::FromUnit(const std::vector<double>& u) const {
  std::vector<double> values(variables_.size());
  for (std::size_t j = 0; j < variables_.size(); ++j) {
    const SearchVariable& v = variables_[j];
    const double t = std::clamp(u[j], 0.0, 1.0);
    const double x = v.log_scale ? v.lower * std::exp(t * std::log(v.upper / v.lower))
                                 : v.lower + t * (v.upper - v.lower);
    values[j] = std::clamp(x, v.lower, v.upper);
  }
  return values;
}

json SearchSpace::Parameters(const std::vector<double>& values) const {
  json params = baseline_;
  for (std::size_t j = 0; j < variables_.size(); ++j) {
    const SearchVariable& v = variables_[j];
    const ParameterDescription& d =
        *std::find_if(entry_->parameters.begin(), entry_->parameters.end(),
                      [&](const ParameterDescription& p) { return p.name == v.parameter; });
    // v ratio_i can miss the bound by a rounding error; the registry's bounds are hard.
    const auto bounded = [&](double x) { return std::clamp(x, d.lower, d.upper); };
    if (v.dofs.empty()) {
      params[v.parameter] = bounded(values[j]);
      continue;
    }
    json& array = params[v.parameter];
    if (!array.is_array()) array = json(std::vector<double>(kNumDof, array.get<double>()));
    for (int i : v.dofs) array[i] = bounded(values[j] * v.ratio[i]);
  }
  return params;
}

json SearchSpace::VariablesJson(const std::vector<double>& values) const {
  json out = json::object();
  for (std::size_t j = 0; j < variables_.size(); ++j) out[variables_[j].name] = values[j];
  return out;
}

json SearchSpace::ToJson() const {
  json out = json::array();
  for (const SearchVariable& v : variables_) {
    json entry = {
        {"name", v.name},   {"parameter", v.parameter}, {"scale", v.log_scale ? "log" : "linear"},
        {"lower", v.lower}, {"upper", v.upper},         {"baseline", v.baseline}};
    if (!v.dofs.empty()) {
      entry["dofs"] = v.dofs;
      json ratio = json::array();
      for (int i : v.dofs) ratio.push_back(v.ratio[i]);
      entry["ratio"] = ratio;
    }
    out.push_back(entry);
  }
  return out;
}

// --- Trials -----------------------------------------------------------------------------------

json BaselineParameters(const Study& study, const ControllerRegistry& registry,
                        const std::string& controller) {
  for (const ControllerSpec& c : study.controllers) {
    if (c.label == controller) return registry.ResolveParameters(c.name, c.params);
  }
  for (const ControllerSpec& c : study.controllers) {
    if (c.name == controller) return registry.ResolveParameters(c.name, c.params);
  }
  return registry.ResolveParameters(controller, json());
}

TrialSetRunner SimulationRunner(const Study& study, const ControllerRegistry& registry,
                                const std::string& controller,
                                const std::vector<std::string>& metrics, int threads) {
  return [&study, &registry, controller, metrics, threads](const json& params,
                                                           const TrialRange& range) {
    Study one = study;
    one.controllers = {ControllerSpec{.name = controller,
                                      .label = controller,
                                      .params = registry.ResolveParameters(controller, params)}};
    const TrialRunner runner(one, registry);
    // Results travel as JSON text, on one rank as across ranks, so that every rank forms the
    // cost from the same bytes and drives NLopt identically (nlohmann writes doubles so that
    // they read back exactly).
    const std::vector<std::string> texts =
        parallel::DistributedMap(range.size(), threads, [&](std::int64_t k) {
          const TrialResult r = runner.Run(0, range.begin + k);
          json values = json::array();
          for (const std::string& m : metrics) {
            values.push_back(r.ok ? FiniteOrNull(MetricValue(r.metrics, m)) : json());
          }
          return json{{"ok", r.ok}, {"reason", r.failure_reason}, {"metrics", values}}.dump();
        });
    std::vector<TrialOutcome> out;
    for (std::int64_t k = 0; k < range.size(); ++k) {
      const json row = json::parse(texts[static_cast<std::size_t>(k)]);
      TrialOutcome o{.trial = range.begin + k,
                     .ok = row["ok"].get<bool>(),
                     .failure_reason = row["reason"].get<std::string>(),
                     .metrics = {}};
      for (const json& x : row["metrics"])
        o.metrics.push_back(x.is_null() ? kNaN : x.get<double>());
      out.push_back(std::move(o));
    }
    return out;
  };
}

// --- The cost ---------------------------------------------------------------------------------

namespace {

// Mean of metric i over the trials that did not fail; NaN if none did.
double MeanOfFinite(const std::vector<TrialOutcome>& trials, std::size_t i) {
  double sum = 0.0;
  int n = 0;
  for (const TrialOutcome& t : trials) {
    if (t.ok && std::isfinite(t.metrics[i])) {
      sum += t.metrics[i];
      ++n;
    }
  }
  return n == 0 ? kNaN : sum / n;
}

}  // namespace

CostModel::CostModel(CostSettings settings, std::vector<std::string> metrics,
                     std::map<std::string, double> references)
    : settings_(std::move(settings)),
      metrics_(std::move(metrics)),
      references_(std::move(references)) {
  const auto index = [&](const std::string& name) {
    const auto it = std::find(metrics_.begin(), metrics_.end(), name);
    if (it == metrics_.end())
      throw std::invalid_argument("CostModel: metric " + name + " not tracked");
    return static_cast<std::size_t>(it - metrics_.begin());
  };
  for (const auto& [metric, w] : settings_.weights) {
    if (w == 0.0) continue;
    const auto ref = references_.find(metric);
    if (ref == references_.end() || !(ref->second > 0.0) || !std::isfinite(ref->second)) {
      throw std::invalid_argument("CostModel: no positive reference for " + metric);
    }
    weighted_.emplace_back(index(metric), w / ref->second);
  }
  for (const MetricConstraint& c : settings_.constraints) {
    constrained_.emplace_back(index(c.metric), c.max);
  }
}

double CostModel::TrialCost(const TrialOutcome& trial) const {
  if (!trial.ok) return settings_.failure_penalty;
  double j = 0.0;
  for (const auto& [i, scale] : weighted_) {
    const double m = trial.metrics[i];
    // A metric the trial could not produce counts as a failure: the cost must stay finite.
    if (!std::isfinite(m)) return settings_.failure_penalty;
    j += scale * m;
  }
  return std::min(j, settings_.failure_penalty);
}

std::vector<double> CostModel::TrialCosts(const std::vector<TrialOutcome>& trials) const {
  std::vector<double> out;
  for (const TrialOutcome& t : trials) out.push_back(TrialCost(t));
  return out;
}

PointValue CostModel::Value(const std::vector<TrialOutcome>& trials) const {
  PointValue value;
  for (const TrialOutcome& t : trials) value.cost += TrialCost(t);
  value.cost /= static_cast<double>(std::max<std::size_t>(trials.size(), 1));
  for (const auto& [i, max] : constrained_) {
    const double mean = MeanOfFinite(trials, i);
    // With no trial to measure, the constraint counts as violated by 100 %.
    value.excess.push_back(std::isnan(mean) ? 1.0 : (mean - max) / max);
  }
  return value;
}

// --- Tuning one controller --------------------------------------------------------------------

namespace {

// The tuning's evaluations, each parameter set simulated once: the main search and every
// Pareto sweep share them, because the trials do not depend on the cost's weights.
class EvaluationLog {
 public:
  EvaluationLog(const TuneSpec& spec, const SearchSpace& space, const TrialSetRunner& runner,
                ControllerTuning* tuning, const EvaluationObserver& observer)
      : spec_(spec), space_(space), runner_(runner), tuning_(tuning), observer_(observer) {}

  std::size_t Add(const std::vector<double>& u, const std::vector<double>& values,
                  const json& params) {
    const auto start = std::chrono::steady_clock::now();
    Evaluation e;
    e.index = tuning_->evaluations.size();
    e.u = u;
    e.values = values;
    e.trials = runner_(params, spec_.training);
    e.wall_time_s = SecondsSince(start);
    if (model_) e.value = model_->Value(e.trials);
    tuning_->evaluations.push_back(std::move(e));
    index_.emplace(u, tuning_->evaluations.back().index);
    by_values_.emplace(values, tuning_->evaluations.back().index);
    return tuning_->evaluations.back().index;
  }

  void SetModel(const CostModel* model) {
    model_ = model;
    for (Evaluation& e : tuning_->evaluations) e.value = model->Value(e.trials);
  }

  // The objective under `model` (the main cost, or a Pareto sweep's).
  PointFunction Objective(const CostModel& model) {
    return [this, &model](const std::vector<double>& u) {
      std::size_t i;
      if (const auto it = index_.find(u); it != index_.end()) {
        i = it->second;
      } else if (const std::vector<double> values = space_.FromUnit(u);
                 by_values_.contains(values)) {
        // Points a few ulps apart in u can map to the same gains near convergence.
        i = by_values_.at(values);
        index_.emplace(u, i);
      } else {
        i = Add(u, values, space_.Parameters(values));
        if (observer_) observer_(tuning_->evaluations[i], tuning_->evaluations[BestIndex()]);
      }
      return model.Value(tuning_->evaluations[i].trials);
    };
  }

  std::size_t IndexOf(const std::vector<double>& u) const { return index_.at(u); }

  // Names the phase of the evaluations an optimiser run added.
  void LabelPhases(const OptimizerResult& result, const std::string& prefix) {
    for (const OptimizerPoint& p : result.points) {
      Evaluation& e = tuning_->evaluations[IndexOf(p.u)];
      if (e.phase.empty()) e.phase = prefix + p.phase;
    }
  }

  std::size_t BestIndex() const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < tuning_->evaluations.size(); ++i) {
      if (Better(tuning_->evaluations[i].value, tuning_->evaluations[best].value)) best = i;
    }
    return best;
  }

 private:
  const TuneSpec& spec_;
  const SearchSpace& space_;
  const TrialSetRunner& runner_;
  ControllerTuning* tuning_;
  const EvaluationObserver& observer_;
  const CostModel* model_ = nullptr;
  std::map<std::vector<double>, std::size_t> index_;      // by unit-box point
  std::map<std::vector<double>, std::size_t> by_values_;  // by gains
};

}  // namespace

ControllerTuning TuneController(const TuneSpec& spec, const SearchSpace& space,
                                const TrialSetRunner& runner, bool pareto,
                                const EvaluationObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  ControllerTuning t;
  t.controller = space.controller();
  t.metrics = TrackedMetrics(spec);
  t.cost = spec.cost;
  EvaluationLog log(spec, space, runner, &t, observer);

  // Evaluation 0: the default parameters exactly as the study has them (not through the unit
  // box, which would round them), registered under their unit-box point so that the optimiser's
  // first call finds them.
  const std::vector<double> u0 = space.ToUnit(space.BaselineValues());
  log.Add(u0, space.BaselineValues(), space.baseline());
  t.evaluations[0].phase = "default";
  for (std::size_t i = 0; i < t.metrics.size(); ++i) {
    const std::string& m = t.metrics[i];
    const auto given = spec.cost.references.find(m);
    t.references[m] = given != spec.cost.references.end()
                          ? given->second
                          : MeanOfFinite(t.evaluations[0].trials, i);
  }
  for (const auto& [metric, w] : spec.cost.weights) {
    const double ref = t.references.at(metric);
    if (w > 0.0 && !(std::isfinite(ref) && ref > 0.0)) {
      throw InputError(FormatInputError(
          spec.source, "/cost/weights/" + metric, FormatNumber(ref),
          "a metric that " + t.controller +
              "'s default parameters make positive on the training trials (or a fixed "
              "/cost/references/" +
              metric + ")"));
    }
  }
  const CostModel model(t.cost, t.metrics, t.references);
  log.SetModel(&model);
  if (observer) observer(t.evaluations[0], t.evaluations[0]);

  const OptimizerResult result = Minimize(log.Objective(model), space.dimension(), u0,
                                          spec.algorithm, spec.cost.constraint_penalty);
  log.LabelPhases(result, "");
  t.phases = result.phases;
  t.best = log.IndexOf(result.points[result.best].u);
  t.search_evaluations = static_cast<int>(t.evaluations.size());

  // Held-out validation of the default and the best, on trials the search never saw.
  std::map<std::size_t, TrialSetResult> validated;
  const auto validate = [&](std::size_t i) -> const TrialSetResult& {
    if (const auto it = validated.find(i); it != validated.end()) return it->second;
    const json params = i == 0 ? space.baseline() : space.Parameters(t.evaluations[i].values);
    return validated[i] = TrialSetResult{spec.validation, runner(params, spec.validation)};
  };
  t.validation_default = validate(0);
  t.validation_tuned = validate(t.best);

  if (pareto) {
    const bool by_bound = !spec.pareto.bounds.empty();
    const std::vector<double>& sweep = by_bound ? spec.pareto.bounds : spec.pareto.weights;
    for (std::size_t k = 0; k < sweep.size(); ++k) {
      CostSettings cost = spec.cost;
      if (by_bound) {
        std::erase_if(cost.constraints,
                      [&](const MetricConstraint& c) { return c.metric == spec.pareto.metric; });
        cost.constraints.push_back({spec.pareto.metric, sweep[k]});
      } else {
        cost.weights[spec.pareto.metric] = sweep[k];
      }
      const CostModel swept(cost, t.metrics, t.references);
      // Warm start: the best of everything evaluated so far under this sweep point's cost.
      std::size_t from = 0;
      for (std::size_t i = 1; i < t.evaluations.size(); ++i) {
        if (Better(swept.Value(t.evaluations[i].trials), swept.Value(t.evaluations[from].trials))) {
          from = i;
        }
      }
      AlgorithmSettings settings = spec.algorithm;
      settings.global = "none";
      if (settings.local == "none") settings.local = by_bound ? "LN_COBYLA" : "LN_SBPLX";
      settings.local_evaluations = spec.pareto.local_evaluations;
      const std::size_t before = t.evaluations.size();
      const OptimizerResult r = Minimize(log.Objective(swept), space.dimension(),
                                         t.evaluations[from].u, settings, cost.constraint_penalty);
      log.LabelPhases(r, "pareto:" + std::to_string(k) + ":");
      ParetoPoint point;
      point.swept = sweep[k];
      point.evaluation = log.IndexOf(r.points[r.best].u);
      point.evaluations_used = static_cast<int>(t.evaluations.size() - before);
      point.validation = validate(point.evaluation);
      t.pareto.push_back(std::move(point));
    }
  }
  t.wall_time_s = SecondsSince(start);
  return t;
}

// --- Output -----------------------------------------------------------------------------------

namespace {

// Uniform per-DOF arrays written as one number, as a person would write them in a study file.
json CompactParameters(const json& params) {
  json out = params;
  for (auto it = out.begin(); it != out.end(); ++it) {
    if (!it->is_array() || it->empty()) continue;
    bool uniform = true;
    for (const json& x : *it) uniform = uniform && x == (*it)[0];
    if (uniform) *it = json((*it)[0]);
  }
  return out;
}

json MetricMeans(const ControllerTuning& t, const std::vector<TrialOutcome>& trials) {
  json out = json::object();
  for (std::size_t i = 0; i < t.metrics.size(); ++i) {
    out[t.metrics[i]] = FiniteOrNull(MeanOfFinite(trials, i));
  }
  return out;
}

int FailedTrials(const std::vector<TrialOutcome>& trials) {
  int n = 0;
  for (const TrialOutcome& o : trials) n += o.ok ? 0 : 1;
  return n;
}

std::vector<double> Column(const std::vector<TrialOutcome>& trials, std::size_t i) {
  std::vector<double> out;
  for (const TrialOutcome& o : trials) out.push_back(o.ok ? o.metrics[i] : kNaN);
  return out;
}

json Comparison(const std::vector<double>& tuned, const std::vector<double>& baseline) {
  const SampleStatistics d = Summarize(baseline);
  const PairedComparison c = ComparePaired(tuned, baseline);
  return {{"default", ToJson(d)},
          {"tuned", ToJson(Summarize(tuned))},
          {"tuned_minus_default", ToJson(c)},
          {"relative_change", FiniteOrNull(c.difference.mean / d.mean)}};
}

// Default against tuned on one trial set, paired trial by trial (common random numbers).
json CompareSets(const ControllerTuning& t, const CostModel& model, const TrialRange& range,
                 const std::vector<TrialOutcome>& baseline,
                 const std::vector<TrialOutcome>& tuned) {
  const std::vector<double> cost_default = model.TrialCosts(baseline);
  const std::vector<double> cost_tuned = model.TrialCosts(tuned);
  json metrics = json::object();
  for (std::size_t i = 0; i < t.metrics.size(); ++i) {
    metrics[t.metrics[i]] = Comparison(Column(tuned, i), Column(baseline, i));
  }
  json trials = json::array();
  for (const TrialOutcome& o : baseline) trials.push_back(o.trial);
  return {{"trials", {range.begin, range.end}},
          {"failed_trials", {{"default", FailedTrials(baseline)}, {"tuned", FailedTrials(tuned)}}},
          {"cost", Comparison(cost_tuned, cost_default)},
          {"metrics", metrics},
          {"per_trial",
           {{"trial", trials}, {"default_cost", cost_default}, {"tuned_cost", cost_tuned}}}};
}

}  // namespace

json TunedControllerEntry(const SearchSpace& space, const ControllerTuning& tuning) {
  const json params = tuning.best == 0 ? space.baseline()
                                       : space.Parameters(tuning.evaluations[tuning.best].values);
  return {{"name", tuning.controller},
          {"label", tuning.controller + "_tuned"},
          {"params", CompactParameters(params)}};
}

json ToJson(const TuneSpec& spec, const SearchSpace& space, const ControllerTuning& t,
            bool pareto) {
  const CostModel model(t.cost, t.metrics, t.references);
  json evaluations = json::array();
  for (const Evaluation& e : t.evaluations) {
    json constraints = json::object();
    for (std::size_t j = 0; j < t.cost.constraints.size(); ++j) {
      constraints[t.cost.constraints[j].metric] = e.value.excess[j];
    }
    evaluations.push_back({{"index", e.index},
                           {"phase", e.phase},
                           {"variables", space.VariablesJson(e.values)},
                           {"cost", e.value.cost},
                           {"feasible", e.value.Feasible()},
                           {"constraint_excess", constraints},
                           {"failed_trials", FailedTrials(e.trials)},
                           {"metrics", MetricMeans(t, e.trials)}});
  }
  json phases = json::array();
  for (const PhaseSummary& p : t.phases) {
    phases.push_back({{"phase", p.phase},
                      {"algorithm", p.algorithm},
                      {"calls", p.calls},
                      {"new_evaluations", p.new_points},
                      {"native_constraints", p.native_constraints},
                      {"outcome", p.outcome}});
  }
  json constraints = json::array();
  for (const MetricConstraint& c : t.cost.constraints) {
    constraints.push_back({{"metric", c.metric}, {"max", c.max}});
  }
  json references = json::object();
  for (const auto& [m, r] : t.references) references[m] = FiniteOrNull(r);
  const Evaluation& best = t.evaluations[t.best];
  const json entry = TunedControllerEntry(space, t);

  json out = {
      {"controller", t.controller},
      {"search_space", space.ToJson()},
      {"default_params", space.baseline()},
      {"cost",
       {{"weights", t.cost.weights},
        {"constraints", constraints},
        {"failure_penalty", t.cost.failure_penalty},
        {"constraint_penalty", t.cost.constraint_penalty},
        {"references", references}}},
      {"optimizer",
       {{"phases", phases},
        {"evaluations_used", t.search_evaluations},
        {"trials_per_evaluation", spec.training.size()}}},
      {"best",
       {{"evaluation", t.best},
        {"phase", best.phase},
        {"variables", space.VariablesJson(best.values)},
        {"params", entry["params"]},
        {"improved", t.best != 0},
        {"training_cost", best.value.cost},
        {"default_training_cost", t.evaluations[0].value.cost}}},
      {"tuned_controller", entry},
      {"comparison",
       {{"training", CompareSets(t, model, spec.training, t.evaluations[0].trials, best.trials)},
        {"validation", CompareSets(t, model, spec.validation, t.validation_default.trials,
                                   t.validation_tuned.trials)}}},
      {"evaluations", evaluations},
  };
  if (!pareto) return out;

  // The front: every evaluation without a failed trial that no other beats on both axes
  // (training means), sorted along the x axis (chattering).
  const auto axis = [&](const std::string& m) {
    return static_cast<std::size_t>(std::find(t.metrics.begin(), t.metrics.end(), m) -
                                    t.metrics.begin());
  };
  const std::size_t ix = axis(spec.pareto.metric), iy = axis(spec.pareto.y_metric);
  std::vector<std::pair<double, double>> xy;
  for (const Evaluation& e : t.evaluations) {
    const bool usable = FailedTrials(e.trials) == 0;
    xy.emplace_back(usable ? MeanOfFinite(e.trials, ix) : kNaN,
                    usable ? MeanOfFinite(e.trials, iy) : kNaN);
  }
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    if (!std::isfinite(xy[i].first) || !std::isfinite(xy[i].second)) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < xy.size() && !dominated; ++j) {
      dominated = j != i && xy[j].first <= xy[i].first && xy[j].second <= xy[i].second &&
                  (xy[j].first < xy[i].first || xy[j].second < xy[i].second);
    }
    // Equal points: keep the first.
    for (std::size_t j = 0; j < i && !dominated; ++j) dominated = xy[j] == xy[i];
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(),
            [&](std::size_t a, std::size_t b) { return xy[a] < xy[b]; });
  json front_json = json::array();
  for (std::size_t i : front) {
    front_json.push_back({{"evaluation", i},
                          {spec.pareto.metric, xy[i].first},
                          {spec.pareto.y_metric, xy[i].second}});
  }
  const bool by_bound = !spec.pareto.bounds.empty();
  json points = json::array();
  for (const ParetoPoint& p : t.pareto) {
    const Evaluation& e = t.evaluations[p.evaluation];
    points.push_back({{by_bound ? "bound" : "weight", p.swept},
                      {"evaluation", p.evaluation},
                      {"evaluations_used", p.evaluations_used},
                      {"variables", space.VariablesJson(e.values)},
                      {"params", CompactParameters(p.evaluation == 0 ? space.baseline()
                                                                     : space.Parameters(e.values))},
                      {"training",
                       {{spec.pareto.metric, FiniteOrNull(MeanOfFinite(e.trials, ix))},
                        {spec.pareto.y_metric, FiniteOrNull(MeanOfFinite(e.trials, iy))},
                        {"failed_trials", FailedTrials(e.trials)}}},
                      {"validation",
                       {{spec.pareto.metric, ToJson(Summarize(Column(p.validation.trials, ix)))},
                        {spec.pareto.y_metric, ToJson(Summarize(Column(p.validation.trials, iy)))},
                        {"failed_trials", FailedTrials(p.validation.trials)}}}});
  }
  out["pareto"] = {
      {"sweep", by_bound ? "bound" : "weight"},
      {"metric", spec.pareto.metric},
      {"x_metric", spec.pareto.metric},
      {"y_metric", spec.pareto.y_metric},
      {"default",
       {{"evaluation", 0},
        {spec.pareto.metric, FiniteOrNull(xy[0].first)},
        {spec.pareto.y_metric, FiniteOrNull(xy[0].second)}}},
      {"points", points},
      {"front", front_json},
  };
  return out;
}

json TimingJson(const ControllerTuning& t) {
  std::vector<double> times;
  for (const Evaluation& e : t.evaluations) times.push_back(e.wall_time_s);
  return {{"controller", t.controller},
          {"wall_time_s", t.wall_time_s},
          {"evaluation_wall_times_s", times}};
}

}  // namespace uvms::tuning
