#include "studies/tuning/optimizer.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <new>
#include <nlopt.hpp>
#include <stdexcept>
#include <utility>

namespace uvms::tuning {
namespace {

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

}  // namespace uvms::tuning
