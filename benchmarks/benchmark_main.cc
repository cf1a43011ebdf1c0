// The benchmark program's entry point: Google Benchmark's usual run, with every flag
// (--benchmark_format=json included), followed on stderr (so that the JSON on stdout stays valid)
// by the ratios of ours to MuJoCo's that the interleaved benchmarks measured in this same run
// (peer_benchmark.cc): per pair, the median over the rounds, its quartiles and the target.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

namespace {

// Forwards everything to the display reporter the flags chose, keeping the counters of the
// interleaved benchmarks ("Interleaved/<ours>-vs-<theirs>/<model>").
class RatioReporter : public benchmark::BenchmarkReporter {
 public:
  explicit RatioReporter(benchmark::BenchmarkReporter* display) : display_(display) {}

  bool ReportContext(const Context& context) override { return display_->ReportContext(context); }

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string& name = run.run_name.function_name;  // without "/iterations:1" etc.
      if (run.run_type == Run::RT_Iteration && name.starts_with("Interleaved/") &&
          run.counters.count("ratio")) {
        interleaved_.push_back({name, run.counters});
      }
    }
    display_->ReportRuns(runs);
  }

  void Finalize() override {
    display_->Finalize();
    for (const auto& [name, counters] : interleaved_) {
      const auto value = [&](const char* key) { return counters.at(key).value; };
      std::fprintf(stderr, "ratio %-70s = %.3f [%.3f, %.3f]  (%.0f ns / %.0f ns", name.c_str(),
                   value("ratio"), value("ratio_q1"), value("ratio_q3"), value("ours_ns"),
                   value("theirs_ns"));
      if (counters.count("target")) {
        std::fprintf(stderr, "; target <= %g: %s)\n", value("target"),
                     value("ratio") <= value("target") ? "met" : "MISSED");
      } else {
        std::fprintf(stderr, "; no target)\n");
      }
    }
  }

 private:
  struct Interleaved {
    std::string name;
    benchmark::UserCounters counters;
  };
  benchmark::BenchmarkReporter* display_;  // owned by Google Benchmark
  std::vector<Interleaved> interleaved_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter(benchmark::CreateDefaultDisplayReporter());
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
