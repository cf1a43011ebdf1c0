// `uvmsbench tune TUNE.json --out FILE.json [--threads N] [--pareto] [--quiet]`: NLopt gain
// tuning (studies/tuning/tuner.h, docs/tuning.md).

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "plant/input_error.h"
#include "studies/cli/commands.h"
#include "studies/cli/provenance.h"
#include "studies/scaleout/checkpoint.h"
#include "studies/scaleout/parallel.h"
#include "studies/simulation/interrupt.h"
#include "studies/simulation/study.h"
#include "studies/tuning/report.h"
#include "studies/tuning/tune_file.h"
#include "studies/tuning/tuner.h"

namespace uvms::cli {
namespace {

using nlohmann::json;

bool AllScalars(const json& array) {
  for (const json& x : array) {
    if (x.is_structured()) return false;
  }
  return true;
}

// Indented JSON with arrays of numbers on one line and one evaluation (or front point) per line,
// so that the file stays readable and diffs well.
void Write(std::string* out, const json& node, int indent, bool rows) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (node.is_object() && !node.empty()) {
    *out += "{\n";
    std::size_t k = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++k) {
      *out += pad + "  " + json(it.key()).dump() + ": ";
      Write(out, it.value(), indent + 2, it.key() == "evaluations" || it.key() == "front");
      *out += k + 1 < node.size() ? ",\n" : "\n";
    }
    *out += pad + "}";
  } else if (node.is_array() && !node.empty() && !AllScalars(node)) {
    *out += "[\n";
    for (std::size_t k = 0; k < node.size(); ++k) {
      *out += pad + "  ";
      if (rows) {
        *out += node[k].dump();
      } else {
        Write(out, node[k], indent + 2, false);
      }
      *out += k + 1 < node.size() ? ",\n" : "\n";
    }
    *out += pad + "]";
  } else {
    *out += node.dump();
  }
}

// The top-level keys in reading order (nlohmann::json would sort them).
std::string FormatTuneResult(const std::vector<std::pair<std::string, json>>& parts) {
  std::string out = "{\n";
  for (std::size_t k = 0; k < parts.size(); ++k) {
    out += "  " + json(parts[k].first).dump() + ": ";
    Write(&out, parts[k].second, 2, false);
    out += k + 1 < parts.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

std::string Interval(const json& comparison) {
  std::ostringstream s;
  const json& d = comparison["tuned_minus_default"];
  s << std::setprecision(3) << comparison["default"]["mean"].get<double>() << " -> "
    << comparison["tuned"]["mean"].get<double>() << " (difference "
    << d["mean_difference"].get<double>() << ", 95 % CI [" << d["ci_low"].get<double>() << ", "
    << d["ci_high"].get<double>() << "])";
  return s.str();
}

}  // namespace

int RunTuneCommand(Arguments& args, const Program& program) {
  const ControllerRegistry& registry = program.registry;
  const std::optional<std::string> out_path = args.Option("--out");
  const int threads = args.Threads();
  const bool pareto = args.Flag("--pareto");
  const bool quiet = args.Flag("--quiet");
  const bool resume = args.Flag("--resume");
  const std::optional<std::string> checkpoint_option = args.Option("--checkpoint");
  const std::optional<std::string> tune_path = args.Positional();
  args.ExpectNoneLeft("tune");
  if (!tune_path) {
    throw InputError(FormatInputError("command line", "tune", "no tune file",
                                      "uvmsbench tune TUNE.json --out FILE.json"));
  }
  if (!out_path || out_path->empty()) {
    throw InputError(
        FormatInputError("command line", "--out", "missing", "--out FILE.json for the result"));
  }

  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const tuning::TuneSpec spec = tuning::LoadTuneFile(*tune_path, registry);
  const Study study = ParseStudy(spec.study_document, spec.study_path, registry);
  const std::vector<std::string> metrics = tuning::TrackedMetrics(spec);
  // Refused now rather than after minutes of simulation.
  CheckWritable(*out_path);
  const std::string checkpoint_path = checkpoint_option.value_or(*out_path + ".checkpoint.jsonl");
  const std::unique_ptr<Checkpoint> checkpoint = Checkpoint::Open(
      checkpoint_path,
      CheckpointIdentity{
          .command = "tune",
          .name = std::filesystem::path(spec.source).stem().string(),
          .input = HashText(spec.document.dump() + "\n" + ToJson(study).dump() + "\n" +
                            ReadTextFile(study.resolved_model_path) + (pareto ? "\npareto" : "")),
          .code = CodeHash(program.plugins)},
      resume);
  const bool talk = !quiet && parallel::Rank() == 0;
  if (checkpoint->resumed_items() > 0 && talk) {
    std::cerr << "resuming from " << checkpoint_path << ": " << checkpoint->resumed_items()
              << " trials of earlier evaluations done\n";
  }

  json controllers = json::array(), entries = json::array(), timings = json::array();
  std::size_t evaluations = 0;
  json unfinished = json::array();  // the controller being tuned: its evaluations so far
  const auto parts = [&](bool complete) {
    std::vector<std::pair<std::string, json>> out = {{"schema", "uvmsbench.tune/1"}};
    if (!complete) {
      out.emplace_back("complete", false);
      out.emplace_back("checkpoint", checkpoint_path);
    }
    out.insert(out.end(), {{"tune", spec.document},
                           {"settings", tuning::ToJson(spec)},
                           {"pareto_sweep", pareto},
                           {"study", ToJson(study)},
                           {"evaluations_used", evaluations}});
    if (complete) out.emplace_back("study_controllers", entries);
    out.emplace_back("controllers", controllers);
    if (!complete) out.emplace_back("unfinished", unfinished);
    out.emplace_back("timing", json{{"wall_time_s", seconds()},
                                    {"threads", threads},
                                    {"ranks", parallel::Ranks()},
                                    {"controllers", timings}});
    out.emplace_back("provenance", BuildProvenance());
    return out;
  };
  try {
    for (const std::string& name : spec.controllers) {
      const tuning::SearchSpace space = tuning::SearchSpaceFor(spec, study, registry, name);
      const tuning::TrialSetRunner runner =
          tuning::SimulationRunner(study, registry, name, metrics, threads, checkpoint.get());
      unfinished = json::array();
      const tuning::EvaluationObserver observer = [&](const tuning::Evaluation& e,
                                                      const tuning::Evaluation& best) {
        unfinished.push_back({{"controller", name},
                              {"index", e.index},
                              {"values", e.values},
                              {"cost", e.value.cost},
                              {"feasible", e.value.Feasible()}});
        if (talk) {
          std::cerr << "tune " << name << ": evaluation " << e.index << " cost " << e.value.cost
                    << (e.value.Feasible() ? "" : " (infeasible)") << ", best " << best.value.cost
                    << " (" << std::fixed << std::setprecision(1) << e.wall_time_s << " s)"
                    << std::defaultfloat << std::setprecision(6) << "\n";
        }
      };
      const tuning::ControllerTuning t =
          tuning::TuneController(spec, space, runner, pareto, observer);
      json result = tuning::ToJson(spec, space, t, pareto);
      if (talk) {
        std::cerr << "tune " << name << ": " << t.evaluations.size() << " evaluations, "
                  << "best " << t.best << "; held-out cost "
                  << Interval(result["comparison"]["validation"]["cost"]) << "\n";
      }
      controllers.push_back(std::move(result));
      entries.push_back(tuning::TunedControllerEntry(space, t));
      timings.push_back(tuning::TimingJson(t));
      evaluations += t.evaluations.size();
    }
  } catch (const Interrupted&) {
    // What is finished is in the checkpoint; the table says how far the tuning came.
    if (parallel::Rank() == 0) {
      WriteFileAtomically(*out_path, FormatTuneResult(parts(false)));
      std::cerr << "\ninterrupted: wrote " << *out_path << " (" << controllers.size() << " of "
                << spec.controllers.size() << " controllers tuned, incomplete); continue with "
                << "--resume\n";
    }
    throw;
  }
  if (parallel::Rank() == 0) {
    WriteFileAtomically(*out_path, FormatTuneResult(parts(true)));
    checkpoint->Remove();
  }
  return 0;
}

}  // namespace uvms::cli
