// Measures how CVODE should handle the zero-order-hold input's jump at every sample: re-
// initialising at each sample against integrating through with a stop time, for Adams
// (fixed-point or Newton corrector) and BDF (Newton, structured or CVODE's internal Jacobian),
// at equal accuracy. Not a test: run it by hand, its output goes into docs/integrators.md.
//
// Case: the paper model, 20 s, a test-local PD at 100 Hz tracking a slow helix (the same loop as
// the CvodeAgreesWithRk4 tests), in still water and in the default Gauss-Markov current.
// Reference: RK4 at 0.1 ms (checked against 0.05 ms). Error: max over the samples of the
// position error |p - p_ref| [m]. Cost: steps, f evaluations, Jacobians, wall time (best of
// `repeats` runs).
//
//   integrators_zoh_measurement [repeats [jacobians]]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "integrators/cvode_integrator.h"
#include "integrators/rk4_integrator.h"
#include "tests/integrators/integrator_testing.h"

namespace uvms {
namespace {

constexpr double kDuration = 20.0;
constexpr double kSample = 0.01;

struct Row {
  std::string config;
  std::string strategy;
  double tolerance;  // rtol, or the RK4 substep
  double error_m;
  SolverStatistics statistics;
  double wall_ms;
  bool ok;
};

struct Scenario {
  const char* name;
  const OceanCurrent* current;
};

Row Measure(const std::string& config, const std::string& strategy, double tolerance,
            const IntegratorOptions& options, const Scenario& scenario,
            const testing::SampledRun& reference, int repeats) {
  static const UvmsModel model(testing::PaperModelParameters());
  const testing::PdLaw pd(model, testing::SlowHelixStart().xi, 1.0);
  auto law = [&](double t, const PlantState& s) { return pd(testing::SlowHelix(t), s); };
  Row row{config, strategy, tolerance, 0, {}, std::numeric_limits<double>::infinity(), true};
  for (int r = 0; r < repeats; ++r) {
    auto integrator = MakePlantIntegrator(options, model, scenario.current);
    const auto start = std::chrono::steady_clock::now();
    const auto run =
        testing::RunSampled(*integrator, testing::SlowHelixStart(), kDuration, kSample, law);
    const auto stop = std::chrono::steady_clock::now();
    row.wall_ms =
        std::min(row.wall_ms, std::chrono::duration<double, std::milli>(stop - start).count());
    row.ok = run.last.ok && run.states.size() == reference.states.size();
    row.error_m = row.ok ? testing::MaxPositionError(run.states, reference.states)
                         : std::numeric_limits<double>::infinity();
    row.statistics = integrator->statistics();
    if (!run.last.ok)
      std::fprintf(stderr, "  %s %s %g: %s\n", config.c_str(), strategy.c_str(), tolerance,
                   run.last.reason.c_str());
  }
  return row;
}

void Print(const Row& r) {
  const SolverStatistics& s = r.statistics;
  std::printf("| %-22s | %-18s | %7.0e | %9.2e | %7lld | %8lld | %5lld | %6lld | %5lld | %8.1f |\n",
              r.config.c_str(), r.strategy.c_str(), r.tolerance, r.error_m, s.steps,
              s.rhs_evaluations + s.jacobian_rhs_evaluations, s.jacobian_evaluations,
              s.error_test_failures, s.nonlinear_solver_failures, r.wall_ms);
}

// Every CVODE configuration and strategy at each tolerance, then RK4 at each substep, each row
// printed as it is measured.
std::vector<Row> MeasureAll(const Scenario& scenario, const testing::SampledRun& reference,
                            int repeats) {
  struct Config {
    const char* name;
    CvodeMethod method;
    CvodeIteration iteration;
    CvodeJacobian jacobian;
  };
  const Config configs[] = {
      {"adams fixed-point", CvodeMethod::kAdams, CvodeIteration::kFixedPoint,
       CvodeJacobian::kStructured},
      {"adams newton", CvodeMethod::kAdams, CvodeIteration::kNewton, CvodeJacobian::kStructured},
      {"bdf newton structured", CvodeMethod::kBdf, CvodeIteration::kNewton,
       CvodeJacobian::kStructured},
      {"bdf newton cvode-dq", CvodeMethod::kBdf, CvodeIteration::kNewton,
       CvodeJacobian::kInternalDifferenceQuotient},
  };
  const std::pair<ZohStrategy, const char*> strategies[] = {
      {ZohStrategy::kReinitEachSample, "reinit_each_sample"},
      {ZohStrategy::kStopTime, "stop_time"}};
  std::vector<Row> rows;
  for (const Config& config : configs) {
    for (const auto& [strategy, strategy_name] : strategies) {
      for (double rtol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11}) {
        IntegratorOptions options;
        options.kind = IntegratorKind::kCvode;
        options.cvode.method = config.method;
        options.cvode.iteration = config.iteration;
        options.cvode.jacobian = config.jacobian;
        options.cvode.zoh_strategy = strategy;
        options.cvode.relative_tolerance = rtol;
        options.cvode.absolute_tolerance = 1e-2 * rtol;
        options.cvode.max_steps = 100000;
        rows.push_back(
            Measure(config.name, strategy_name, rtol, options, scenario, reference, repeats));
        Print(rows.back());
      }
    }
  }
  for (double h : {1e-2, 5e-3, 2e-3, 1e-3, 5e-4}) {
    IntegratorOptions options;
    options.kind = IntegratorKind::kRk4;
    options.rk4.max_substep_s = h;
    rows.push_back(Measure("rk4", "-", h, options, scenario, reference, repeats));
    Print(rows.back());
  }
  return rows;
}

// Equal accuracy: for each method and strategy, the cheapest run within each error target.
void PrintCheapest(const std::vector<Row>& rows) {
  std::printf("\nCheapest run reaching each accuracy (wall ms / f evals / rtol):\n\n");
  std::printf("| %-22s | %-18s |", "method", "ZOH strategy");
  const double targets[] = {1e-5, 1e-7, 1e-9};
  for (double target : targets) std::printf(" err <= %.0e m        |", target);
  std::printf("\n");
  std::vector<std::pair<std::string, std::string>> groups;
  for (const Row& r : rows) {
    if (std::find(groups.begin(), groups.end(), std::make_pair(r.config, r.strategy)) ==
        groups.end()) {
      groups.emplace_back(r.config, r.strategy);
    }
  }
  for (const auto& [config, strategy] : groups) {
    std::printf("| %-22s | %-18s |", config.c_str(), strategy.c_str());
    for (double target : targets) {
      const Row* best = nullptr;
      for (const Row& r : rows) {
        if (r.config == config && r.strategy == strategy && r.ok && r.error_m <= target &&
            (best == nullptr || r.wall_ms < best->wall_ms)) {
          best = &r;
        }
      }
      if (best == nullptr) {
        std::printf(" %-23s |", "not reached");
      } else {
        std::printf(" %6.1f / %6lld / %.0e |", best->wall_ms,
                    best->statistics.rhs_evaluations + best->statistics.jacobian_rhs_evaluations,
                    best->tolerance);
      }
    }
    std::printf("\n");
  }
}

void RunScenario(const Scenario& scenario, int repeats) {
  const UvmsModel model(testing::PaperModelParameters());
  const testing::PdLaw pd(model, testing::SlowHelixStart().xi, 1.0);
  auto law = [&](double t, const PlantState& s) { return pd(testing::SlowHelix(t), s); };
  Rk4Integrator fine(model, scenario.current, Rk4Options{1e-4});
  Rk4Integrator finer(model, scenario.current, Rk4Options{5e-5});
  const auto reference =
      testing::RunSampled(fine, testing::SlowHelixStart(), kDuration, kSample, law);
  const auto check = testing::RunSampled(finer, testing::SlowHelixStart(), kDuration, kSample, law);
  std::printf(
      "\n### %s\n\nreference RK4 0.1 ms vs 0.05 ms: max position difference %.2e m; "
      "travelled %.2f m\n\n",
      scenario.name, testing::MaxPositionError(reference.states, check.states),
      (reference.states.back().xi.head<3>() - reference.states.front().xi.head<3>()).norm());
  std::printf("| %-22s | %-18s | %7s | %9s | %7s | %8s | %5s | %6s | %5s | %8s |\n", "method",
              "ZOH strategy", "rtol/h", "max err m", "steps", "f evals", "jacs", "errfail", "ncfn",
              "wall ms");
  std::printf(
      "|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n", std::string(24, '-').c_str(),
      std::string(20, '-').c_str(), std::string(9, '-').c_str(), std::string(11, '-').c_str(),
      std::string(9, '-').c_str(), std::string(10, '-').c_str(), std::string(7, '-').c_str(),
      std::string(8, '-').c_str(), std::string(7, '-').c_str(), std::string(10, '-').c_str());

  PrintCheapest(MeasureAll(scenario, reference, repeats));
}

// Cost of one f evaluation and of each Jacobian, best of `repeats` batches [us].
void TimeJacobians(int repeats) {
  const UvmsModel model(testing::PaperModelParameters());
  OceanCurrentParameters parameters;
  parameters.enabled = true;
  const OceanCurrent current(parameters, 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(model, &current);
  PlantState s = testing::SlowHelixStart();
  s.zeta << 0.1, -0.05, 0.02, 0.01, -0.02, 0.03, 0.1, -0.1;
  const StateVector x = s.Stacked();
  DofVector tau(8);
  tau << 10, -5, 20, 1, -1, 2, 0.5, -0.5;
  const StateVector f = ode.Derivative(1.0, x, tau);
  constexpr int kBatch = 20000;
  auto time_us = [&](auto&& call) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < kBatch; ++i) call(i);
      const auto stop = std::chrono::steady_clock::now();
      best =
          std::min(best, std::chrono::duration<double, std::micro>(stop - start).count() / kBatch);
    }
    return best;
  };
  StateMatrix jacobian;
  double sink = 0.0;
  const double rhs = time_us([&](int i) { sink += ode.Derivative(1e-5 * i, x, tau)[10]; });
  const double structured = time_us([&](int i) {
    ode.Jacobian(1e-5 * i, x, tau, f, &jacobian);
    sink += jacobian(10, 10);
  });
  const double plain = time_us([&](int i) {
    ode.DifferenceQuotientJacobian(1e-5 * i, x, tau, f, &jacobian);
    sink += jacobian(10, 10);
  });
  std::printf(
      "\n### Cost per call (best of %d batches of %d)\n\n"
      "| call | us | f-equivalents |\n|---|---|---|\n"
      "| f(t, x) | %.2f | 1 |\n| structured Jacobian | %.2f | %.1f |\n"
      "| 16-column difference quotient | %.2f | %.1f |\n(sink %g)\n",
      repeats, kBatch, rhs, structured, structured / rhs, plain, plain / rhs, sink);
}

}  // namespace
}  // namespace uvms

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  uvms::OceanCurrentParameters current_parameters;  // the defaults, switched on
  current_parameters.enabled = true;
  const uvms::OceanCurrent current(current_parameters, 21.0,
                                   uvms::RandomStream(1, 0, uvms::RandomPurpose::kOceanCurrent));
  uvms::TimeJacobians(repeats);
  if (argc > 2) return 0;  // "integrators_zoh_measurement N jacobians": the timing only
  uvms::RunScenario({"still water", nullptr}, repeats);
  uvms::RunScenario({"Gauss-Markov current (OceanCurrentParameters defaults)", &current}, repeats);
  return 0;
}
