// uvms_work_precision: the work-precision diagram of docs/integrators.md section 4. For each case
// (a study, a controller and a trial) it runs the trial once with a reference integrator, RK4 at
// max_substep_s = 5e-5 s (200 substeps per 10 ms sample), and then under each integrator setting:
//   - CVODE Adams (fixed point) and BDF (Newton, structured Jacobian) at rtol = 1e-4 .. 1e-11,
//     atol = 1e-2 rtol (the convention of the defaults, 1e-9 / 1e-11);
//   - RK4 at 1, 2, 4 and 8 equal substeps per sample.
// Every run goes through the study API (ReadStudyDocument, ApplyOverride, ParseStudy,
// TrialRunner::Run), so what is measured is exactly what `uvmsbench run` integrates. It records
// the thread CPU time of TrialRunner::Run (the median of --repeats interleaved rounds over all
// settings; the solution is bitwise the same in every round), the RHS evaluations, and for the
// tracking metrics
//   error_m          = |m - m_ref|,
//   relative_error_m = |m - m_ref| / |m_ref|,
// written as results/work_precision.json (schema results/work_precision.schema.json).
//
//   uvms_work_precision [--out FILE] [--repeats N] [--case NAME]...
// Exit status: 0 on success, 2 on bad arguments or input.
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "benchmarks/work_precision_table.h"
#include "studies/scaleout/arguments.h"
#include "studies/scaleout/provenance.h"
#include "studies/simulation/study.h"
#include "studies/simulation/trial.h"

namespace uvms {
namespace {

using work_precision::Headline;
using work_precision::kCompared;
using work_precision::Registry;
using work_precision::ThreadCpuSeconds;

// One trial of one study, with the study's own plant, current, realism and metrics.
struct Case {
  std::string name;        ///< "<study>/<controller>/trial<k>"
  std::string study_file;  ///< relative to the source tree
  std::string controller;  ///< label or name
  std::int64_t trial;      ///< the trial index k (its random streams)
};

// One integrator setting: its family and label in the output, and the study overrides that
// select it.
struct Setting {
  std::string family;   ///< cvode_adams, cvode_bdf, rk4
  std::string setting;  ///< rtol=1e-06, substeps=2, max_substep_s=5e-05
  std::vector<std::string> overrides;
};

// "1e-06": the spelling a study override and the output share.
std::string Scientific(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0e", x);
  return text;
}

std::vector<Setting> Settings(double sample_period_s) {
  std::vector<Setting> settings;
  for (const char* method : {"adams", "bdf"}) {
    for (int e = 4; e <= 11; ++e) {
      const double rtol = std::pow(10.0, -e);
      settings.push_back(
          {std::string("cvode_") + method,
           "rtol=" + Scientific(rtol),
           {"integrator.kind=cvode", std::string("integrator.cvode.method=") + method,
            "integrator.cvode.relative_tolerance=" + Scientific(rtol),
            "integrator.cvode.absolute_tolerance=" + Scientific(1e-2 * rtol)}});
    }
  }
  for (int substeps : {1, 2, 4, 8}) {
    std::ostringstream step;
    step.precision(17);
    step << sample_period_s / substeps;
    settings.push_back({"rk4",
                        "substeps=" + std::to_string(substeps),
                        {"integrator.kind=rk4", "integrator.rk4.max_substep_s=" + step.str()}});
  }
  return settings;
}

// One setting's study and runner, and what its runs measured.
struct Measurement {
  Setting setting;
  std::unique_ptr<const Study> study;  // on the heap: the runner keeps a reference to it
  std::unique_ptr<TrialRunner> runner;
  std::size_t controller = 0;
  TrialResult result;
  std::vector<double> times_s;  ///< thread CPU time of each repeat [s]

  double MedianTime() const {
    std::vector<double> sorted = times_s;
    std::sort(sorted.begin(), sorted.end());
    return sorted[sorted.size() / 2];
  }
};

Study ParseWith(const nlohmann::json& document, const std::string& path,
                const std::vector<std::string>& overrides) {
  nlohmann::json doc = document;
  for (const std::string& o : overrides) ApplyOverride(&doc, o);
  return ParseStudy(doc, path, Registry());
}

// Runs every setting `repeats` times in interleaved rounds (setting 1, 2, ..., n, then again),
// so that a change of the machine's load spreads over all settings instead of biasing one.
void MeasureInterleaved(const Case& c, int repeats, std::vector<Measurement>* measurements) {
  for (int r = 0; r < repeats; ++r) {
    for (Measurement& m : *measurements) {
      const double start = ThreadCpuSeconds();
      m.result = m.runner->Run(m.controller, c.trial);
      m.times_s.push_back(ThreadCpuSeconds() - start);
    }
    std::cerr << "  round " << r + 1 << " of " << repeats << " done\n";
  }
}

nlohmann::json RunCase(const Case& c, int repeats) {
  const std::string path = std::string(UVMS_SOURCE_DIR) + "/" + c.study_file;
  const nlohmann::json document = ReadStudyDocument(path);
  const double sample_period_s = ParseStudy(document, path, Registry()).sample_period_s();

  const double reference_step_s = 5e-5;
  std::cerr << c.name << ": reference (RK4, " << reference_step_s << " s)\n";
  const Study reference_study = ParseWith(
      document, path,
      {"integrator.kind=rk4", "integrator.rk4.max_substep_s=" + Scientific(reference_step_s)});
  const TrialResult reference = TrialRunner(reference_study, Registry())
                                    .Run(reference_study.ControllerIndex(c.controller), c.trial);
  if (!reference.ok) {
    throw std::runtime_error(c.name + ": the reference failed: " + reference.failure_reason);
  }
  const nlohmann::json reference_metrics = Headline(reference.metrics);

  std::vector<Measurement> measurements;
  for (const Setting& s : Settings(sample_period_s)) {
    Measurement m;
    m.setting = s;
    m.study = std::make_unique<const Study>(ParseWith(document, path, s.overrides));
    m.runner = std::make_unique<TrialRunner>(*m.study, Registry());
    m.controller = m.study->ControllerIndex(c.controller);
    measurements.push_back(std::move(m));
  }
  MeasureInterleaved(c, repeats, &measurements);

  nlohmann::json points = nlohmann::json::array();
  for (const Measurement& m : measurements) {
    const TrialResult& result = m.result;
    nlohmann::json point = {{"family", m.setting.family},
                            {"setting", m.setting.setting},
                            {"wall_time_s", m.MedianTime()},
                            {"rhs_evaluations", result.solver.rhs_evaluations},
                            {"status", result.ok ? "ok" : "failed"}};
    if (result.ok) {
      const nlohmann::json metrics = Headline(result.metrics);
      nlohmann::json error, relative;
      for (const char* name : kCompared) {
        const double value = metrics[name], ref = reference_metrics[name];
        error[name] = std::abs(value - ref);
        relative[name] = std::abs(value - ref) / std::abs(ref);
      }
      point["metrics"] = metrics;
      point["error"] = error;
      point["relative_error"] = relative;
    } else {
      point["failure_reason"] = result.failure_reason;
    }
    std::cerr << "  " << m.setting.family << " " << m.setting.setting << ": " << m.MedianTime()
              << " s, " << result.solver.rhs_evaluations << " f, error "
              << (result.ok ? point["error"]["rms_position_error_m"].dump() : "failed") << " m\n";
    points.push_back(point);
  }
  return {{"name", c.name},
          {"study", c.study_file},
          {"controller", c.controller},
          {"trial", c.trial},
          {"plant", "hydrodynamic"},
          {"reference",
           {{"family", "rk4"},
            {"setting", "max_substep_s=" + Scientific(reference_step_s)},
            {"rhs_evaluations", reference.solver.rhs_evaluations},
            {"metrics", reference_metrics}}},
          {"points", points}};
}

int Main(int argc, char** argv) {
  Arguments args(argc, argv);
  const work_precision::CommonOptions options =
      work_precision::ParseCommonOptions(args, "results/work_precision.json");
  const std::vector<std::string> selected = args.Repeated("--case");
  args.ExpectNoneLeft("uvms_work_precision", "uvms_work_precision [--out FILE] [--repeats N] "
                                             "[--case NAME]...");
  const std::string& out = options.out;
  const int repeats = options.repeats;
  const std::vector<Case> cases{
      {"paper_helix/smc_eal/trial0", "studies/paper_helix.json", "smc_eal", 0},
      {"compare_current/smc_eal/trial0", "studies/compare_current.json", "smc_eal", 0},
  };
  nlohmann::json results = nlohmann::json::array();
  for (const Case& c : cases) {
    if (!selected.empty() &&
        std::find(selected.begin(), selected.end(), c.name) == selected.end()) {
      continue;
    }
    results.push_back(RunCase(c, repeats));
  }
  nlohmann::json provenance = BuildProvenance();
  provenance["repeats"] = repeats;
  provenance["timing"] = "median thread CPU time of TrialRunner::Run [s]";
  return work_precision::WriteTable(out, results, provenance, "uvms_work_precision");
}

}  // namespace
}  // namespace uvms

int main(int argc, char** argv) {
  try {
    return uvms::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "uvms_work_precision: " << e.what() << "\n";
    return 2;
  }
}
