// Per call: the plant's right-hand side, on the paper's 2-joint model and the 4-joint BlueROV2 +
// Reach Alpha 5 ("PlantRightHandSide/<model>"). Per trial: the paper's 100 s case under CVODE and
// RK4. Monte Carlo: trials per second on 1 and 2 threads (docs/architecture.md#the-trial-loop).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "integrators/plant_ode.h"
#include "studies/scaleout/monte_carlo.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms {
namespace {

const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

Study LoadPublished(const std::string& name, const std::vector<std::string>& overrides) {
  const std::string path = std::string(UVMS_SOURCE_DIR) + "/studies/" + name + ".json";
  nlohmann::json doc = ReadStudyDocument(path);
  for (const std::string& o : overrides) ApplyOverride(&doc, o);
  return ParseStudy(doc, path, Registry());
}

// x = [xi; zeta] and tau with entries uniform in [-1, 1] and [-50, 50], drawn in index order (for
// the paper's model, the inputs this benchmark always used).
void PlantRightHandSide(benchmark::State& state, const std::string& model_path) {
  const UvmsModel model(LoadModelParameters(model_path));
  const OceanCurrent current(UniformCurrentParameters(0.3, 0.5), 10.0,
                             RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const PlantOde ode(model, &current);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<StateVector> xs(64, StateVector(2 * model.num_dof()));
  std::vector<DofVector> taus(64, DofVector(model.num_dof()));
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < xs[i].size(); ++j) xs[i][j] = u(rng);
    for (int j = 0; j < taus[i].size(); ++j) taus[i][j] = 50.0 * u(rng);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ode.Derivative(1.0, xs[i], taus[i]));
    i = (i + 1) & 63;
  }
}
[[maybe_unused]] const bool kRightHandSidesRegistered = [] {
  for (const std::string& path :
       {DefaultModelPath(), std::string(UVMS_SOURCE_DIR) + "/plant/models/bluerov2_alpha5.json"}) {
    benchmark::RegisterBenchmark(
        ("PlantRightHandSide/" + std::filesystem::path(path).stem().string()).c_str(),
        PlantRightHandSide, path);
  }
  return true;
}();

// One whole trial of the paper's case: 100 s, 100 Hz, smc_eal.
void PaperTrial(benchmark::State& state, const std::string& integrator) {
  const Study study = LoadPublished("paper_helix", {"integrator.kind=" + integrator});
  const TrialRunner runner(study, Registry());
  for (auto _ : state) {
    const TrialResult result = runner.Run(study.ControllerIndex("smc_eal"), 0);
    if (!result.ok) state.SkipWithError(result.failure_reason.c_str());
    state.counters["rhs_evaluations"] = static_cast<double>(result.solver.rhs_evaluations);
  }
}
BENCHMARK_CAPTURE(PaperTrial, cvode, std::string("cvode"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(PaperTrial, rk4, std::string("rk4"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// Monte Carlo throughput: compare_current's realism (current, noise, mismatch, saturation) on
// 8 trials of 10 s for three controllers, on 1 and 2 threads.
void MonteCarloThroughput(benchmark::State& state) {
  const Study study =
      LoadPublished("compare_current", {"trials=8", "duration_s=10", "metrics.transient_s=1",
                                        "metrics.tracking_duration_s=0",
                                        "controllers=[\"smc_eal\",\"smc_bl\",\"pid\"]"});
  const int threads = static_cast<int>(state.range(0));
  std::size_t trials = 0;
  double wall_s = 0.0;
  for (auto _ : state) {
    // Wall time, not the main thread's CPU time: the workers are other threads.
    const auto start = std::chrono::steady_clock::now();
    trials += RunTrials(study, Registry(), threads, false).size();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["trials_per_s"] = static_cast<double>(trials) / wall_s;
}
BENCHMARK(MonteCarloThroughput)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace
}  // namespace uvms
