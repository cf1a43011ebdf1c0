#include "studies/scaleout/monte_carlo.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "plant/input_error.h"
#include "studies/analysis/json_input.h"
#include "studies/scaleout/parallel.h"
#include "studies/analysis/statistics.h"

namespace uvms {
namespace {

double RowMetric(const nlohmann::json& row, const std::string& name) {
  const nlohmann::json& metrics = row.at("metrics");
  const auto it = metrics.find(name);
  if (it == metrics.end() || !it->is_number()) return std::nan("");
  return it->get<double>();
}

}  // namespace

nlohmann::json TrialRow(const Study& study, const TrialResult& result) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [name, value] : ScalarMetrics(result.metrics)) {
    metrics[name] = FiniteOrNull(value);
  }
  return {
      {"controller", study.controllers[result.controller].label},
      {"trial", result.trial},
      {"status", result.ok ? "ok" : "failed"},
      {"failure_time_s", result.ok ? nlohmann::json() : FiniteOrNull(result.failure_time_s)},
      {"failure_reason", result.failure_reason},
      {"metrics", metrics},
      {"solver", nlohmann::json(result.solver)},
  };
}

std::vector<nlohmann::json> RunTrials(const Study& study, const ControllerRegistry& registry,
                                      int threads, bool show_progress,
                                      std::vector<double>* wall_times_s) {
  const TrialRunner runner(study, registry);
  const std::int64_t trials = study.trials;
  const std::int64_t total = static_cast<std::int64_t>(study.controllers.size()) * trials;
  const auto start = std::chrono::steady_clock::now();
  const auto progress = [&](std::int64_t done, std::int64_t n) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = done / std::max(elapsed, 1e-9);
    std::fprintf(stderr, "\r%s: %lld/%lld trials, %.1f trials/s, ETA %.0f s   ", study.name.c_str(),
                 static_cast<long long>(std::min(done, n)), static_cast<long long>(n), rate,
                 std::max(0.0, (n - done) / rate));
    if (done >= n) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
  const std::vector<std::string> texts = parallel::DistributedMap(
      total, threads,
      [&](std::int64_t w) {
        const TrialResult result = runner.Run(static_cast<std::size_t>(w / trials),
                                              study.first_trial + w % trials, nullptr);
        // The wall time travels with the row but is split off before the row is published.
        nlohmann::json row = TrialRow(study, result);
        row["wall_time_s"] = result.wall_time_s;
        return row.dump();
      },
      show_progress ? std::function<void(std::int64_t, std::int64_t)>(progress) : nullptr);
  std::vector<nlohmann::json> rows;
  rows.reserve(texts.size());
  for (const std::string& text : texts) {
    nlohmann::json row = nlohmann::json::parse(text);
    if (wall_times_s != nullptr) wall_times_s->push_back(row.at("wall_time_s").get<double>());
    row.erase("wall_time_s");
    rows.push_back(std::move(row));
  }
  return rows;
}

const std::vector<std::string>& HeadlineMetrics() {
  // The tracking phase's headline columns, the chattering share above 5 Hz, and the transient's
  // reaching time (NaN, hence left out of the pairs, for laws without a sliding surface).
  static const std::vector<std::string> names = {
      "rms_position_error_m", "rms_attitude_error_deg", "rms_joint_error_deg", "tv_tau_per_s",
      "mean_square_input_N2", "hf_fraction_mean",       "reaching_time_s"};
  return names;
}

nlohmann::json SummarizeControllers(const Study& study, const std::vector<nlohmann::json>& rows) {
  nlohmann::json out = nlohmann::json::array();
  const std::size_t trials = static_cast<std::size_t>(study.trials);
  for (std::size_t c = 0; c < study.controllers.size(); ++c) {
    const ControllerSpec& spec = study.controllers[c];
    nlohmann::json failures = nlohmann::json::array();
    std::map<std::string, std::vector<double>> samples;
    std::vector<std::string> order;
    for (std::size_t i = 0; i < trials; ++i) {
      const nlohmann::json& row = rows[c * trials + i];
      if (row.at("status") != "ok") {
        failures.push_back({{"trial", row.at("trial")},
                            {"time_s", row.at("failure_time_s")},
                            {"reason", row.at("failure_reason")}});
      }
      for (auto it = row.at("metrics").begin(); it != row.at("metrics").end(); ++it) {
        if (!samples.count(it.key())) order.push_back(it.key());
        samples[it.key()].push_back(it->is_number() ? it->get<double>() : std::nan(""));
      }
    }
    nlohmann::json statistics = nlohmann::json::object();
    for (const std::string& name : order) statistics[name] = ToJson(Summarize(samples[name]));
    out.push_back({{"label", spec.label},
                   {"name", spec.name},
                   {"params", spec.params},
                   {"trials", trials},
                   {"failed", failures.size()},
                   {"failures", failures},
                   {"statistics", statistics}});
  }
  return out;
}

nlohmann::json PairedDifferences(const Study& study, const std::vector<nlohmann::json>& rows) {
  nlohmann::json out = nlohmann::json::array();
  const std::size_t trials = static_cast<std::size_t>(study.trials);
  const std::size_t n = study.controllers.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      for (const std::string& metric : HeadlineMetrics()) {
        std::vector<double> x(trials), y(trials);
        for (std::size_t i = 0; i < trials; ++i) {
          x[i] = RowMetric(rows[a * trials + i], metric);
          y[i] = RowMetric(rows[b * trials + i], metric);
        }
        nlohmann::json entry = ToJson(ComparePaired(x, y));
        entry["a"] = study.controllers[a].label;
        entry["b"] = study.controllers[b].label;
        entry["metric"] = metric;
        out.push_back(std::move(entry));
      }
    }
  }
  return out;
}

std::string FormatResultTable(const nlohmann::json& head, const std::vector<nlohmann::json>& rows,
                              const nlohmann::json& timing, const nlohmann::json& provenance) {
  std::string text = "{\n";
  for (auto it = head.begin(); it != head.end(); ++it) {
    text += "  " + nlohmann::json(it.key()).dump() + ": " + it->dump(2) + ",\n";
  }
  text += "  \"trials\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    text += "    " + rows[i].dump() + (i + 1 < rows.size() ? ",\n" : "\n");
  }
  text += "  ],\n";
  text += "  \"timing\": " + timing.dump() + ",\n";
  text += "  \"provenance\": " + provenance.dump() + "\n}\n";
  return text;
}

}  // namespace uvms
