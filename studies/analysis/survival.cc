#include "studies/analysis/survival.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "common/json_output.h"
#include "common/numbers.h"
#include "studies/analysis/statistics.h"

namespace uvms {
namespace {

using nlohmann::json;
// Two values of a curve within this are equal when a quantile asks "has C dropped to 1 - p":
// R's quantile.survfit tolerance, sqrt(DBL_EPSILON).
constexpr double kLevelTolerance = 1.4901161193847656e-08;

void RequireConfidence(double confidence, const char* where) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument(std::string(where) + ": confidence " + std::to_string(confidence) +
                                " outside (0, 1)");
  }
}

void RequireTime(double time_s, const char* where, const char* what) {
  if (!std::isfinite(time_s) || time_s < 0.0) {
    throw std::invalid_argument(std::string(where) + ": " + what + " " + std::to_string(time_s) +
                                " s, expected a finite time >= 0 s");
  }
}

// The reached and censored trials of `sample` sorted by time, events before censorings at the
// same time; checks every time.
std::vector<EventTime> SortedObservations(std::span<const EventTime> sample, const char* where) {
  std::vector<EventTime> out;
  out.reserve(sample.size());
  for (std::size_t i = 0; i < sample.size(); ++i) {
    if (sample[i].outcome == EventOutcome::kFailed) continue;
    const std::string what =
        "trial " + std::to_string(i) +
        (sample[i].outcome == EventOutcome::kReached ? " event time" : " censoring time");
    RequireTime(sample[i].time_s, where, what.c_str());
    out.push_back(sample[i]);
  }
  std::stable_sort(out.begin(), out.end(), [](const EventTime& x, const EventTime& y) {
    if (x.time_s != y.time_s) return x.time_s < y.time_s;
    return x.outcome == EventOutcome::kReached && y.outcome != EventOutcome::kReached;
  });
  return out;
}

// Pointwise log-log interval of S with Greenwood sum v at level z (header comment).
void SetInterval(KaplanMeierStep& step, double greenwood_sum, double z) {
  if (step.survival <= 0.0) {
    step.std_error = kNaN;
    step.ci_low = step.ci_high = 0.0;
    return;
  }
  step.std_error = step.survival * std::sqrt(greenwood_sum);
  if (step.survival >= 1.0) {
    step.ci_low = step.ci_high = 1.0;
    return;
  }
  const double w = z * std::sqrt(greenwood_sum) / std::abs(std::log(step.survival));
  step.ci_low = std::pow(step.survival, std::exp(w));
  step.ci_high = std::pow(step.survival, std::exp(-w));
}

// The smallest t with C(t) <= level on the step curve C = `value`(step) (1 before the first
// step), with the midpoint rule where C equals the level until the next step (header comment).
template <typename Value>
TimeEstimate CrossingTime(const KaplanMeierCurve& curve, double level, Value value) {
  const std::vector<KaplanMeierStep>& steps = curve.steps;
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const double c = value(steps[j]);
    if (std::abs(c - level) <= kLevelTolerance) {
      if (j + 1 < steps.size())
        return TimeEstimate::Reached(0.5 * (steps[j].time_s + steps[j + 1].time_s));
      return TimeEstimate::Reached(steps[j].time_s);
    }
    if (c < level) return TimeEstimate::Reached(steps[j].time_s);
  }
  return TimeEstimate::NotReached();
}

// Pooled at-risk and event counts of the two samples at each distinct event time.
struct PooledCounts {
  std::size_t at_risk_a = 0, at_risk_b = 0, events_a = 0, events_b = 0;
};

}  // namespace

EventTime EventTimeFromMetric(double time_s, double window_end_s) {
  RequireTime(window_end_s, "EventTimeFromMetric", "window end");
  if (std::isnan(time_s)) return EventTime::Censored(window_end_s);
  RequireTime(time_s, "EventTimeFromMetric", "event time");
  if (time_s > window_end_s) {
    throw std::invalid_argument("EventTimeFromMetric: event time " + std::to_string(time_s) +
                                " s after the window end " + std::to_string(window_end_s) + " s");
  }
  return EventTime::Reached(time_s);
}

KaplanMeierCurve EstimateKaplanMeier(std::span<const EventTime> sample, double confidence) {
  RequireConfidence(confidence, "EstimateKaplanMeier");
  const std::vector<EventTime> x = SortedObservations(sample, "EstimateKaplanMeier");
  if (x.empty()) {
    throw std::invalid_argument("EstimateKaplanMeier: no trial reached or censored (" +
                                std::to_string(sample.size()) +
                                " trials, all failed or none), expected at least one");
  }
  KaplanMeierCurve curve;
  curve.confidence = confidence;
  curve.observations = x.size();
  curve.failed = sample.size() - x.size();
  curve.last_time_s = x.back().time_s;
  const double z = NormalQuantile(0.5 * (1.0 + confidence));
  double survival = 1.0;
  double greenwood_sum = 0.0;
  std::size_t i = 0;
  while (i < x.size()) {
    KaplanMeierStep step;
    step.time_s = x[i].time_s;
    step.at_risk = x.size() - i;
    while (i < x.size() && x[i].time_s == step.time_s && x[i].outcome == EventOutcome::kReached) {
      ++step.events;
      ++i;
    }
    while (i < x.size() && x[i].time_s == step.time_s) ++i;  // censored at t_j: after the events
    if (step.events == 0) continue;
    const auto n = static_cast<double>(step.at_risk);
    const auto d = static_cast<double>(step.events);
    survival *= 1.0 - d / n;
    greenwood_sum +=
        step.events == step.at_risk ? std::numeric_limits<double>::infinity() : d / (n * (n - d));
    step.survival = survival;
    SetInterval(step, greenwood_sum, z);
    curve.events += step.events;
    curve.steps.push_back(step);
  }
  return curve;
}

SurvivalAt EvaluateSurvival(const KaplanMeierCurve& curve, double time_s) {
  RequireTime(time_s, "EvaluateSurvival", "time");
  SurvivalAt out{1.0, 1.0, 1.0};
  for (const KaplanMeierStep& step : curve.steps) {
    if (step.time_s > time_s) break;
    out = {step.survival, step.ci_low, step.ci_high};
  }
  if (time_s > curve.last_time_s && out.survival > 0.0) return {};
  return out;
}

MedianTime EstimateMedian(const KaplanMeierCurve& curve) {
  MedianTime out;
  out.confidence = curve.confidence;
  out.median = CrossingTime(curve, 0.5, [](const KaplanMeierStep& s) { return s.survival; });
  out.ci_low = CrossingTime(curve, 0.5, [](const KaplanMeierStep& s) { return s.ci_low; });
  out.ci_high = CrossingTime(curve, 0.5, [](const KaplanMeierStep& s) { return s.ci_high; });
  return out;
}

TimeToEventSummary SummarizeTimeToEvent(std::span<const EventTime> sample, double by_time_s,
                                        double confidence) {
  RequireConfidence(confidence, "SummarizeTimeToEvent");
  RequireTime(by_time_s, "SummarizeTimeToEvent", "stated time t*");
  if (sample.empty()) throw std::invalid_argument("SummarizeTimeToEvent: empty sample");
  TimeToEventSummary out;
  out.trials = sample.size();
  out.by_time_s = by_time_s;
  out.median.confidence = confidence;
  for (const EventTime& e : sample) {
    if (e.outcome == EventOutcome::kFailed) ++out.failed;
    if (e.outcome == EventOutcome::kReached) ++out.reached;
    if (e.outcome == EventOutcome::kCensored) ++out.censored;
  }
  if (out.failed == out.trials) return out;
  const KaplanMeierCurve curve = EstimateKaplanMeier(sample, confidence);
  out.median = EstimateMedian(curve);
  const SurvivalAt s = EvaluateSurvival(curve, by_time_s);
  out.fraction_reached = 1.0 - s.survival;
  out.fraction_ci_low = 1.0 - s.ci_high;
  out.fraction_ci_high = 1.0 - s.ci_low;
  // Where S(t*) is 1 or 0 the log-log interval has zero width: the Clopper-Pearson bound of
  // 0 of m or m of m instead (header comment).
  if (s.survival == 1.0 || s.survival == 0.0) {
    std::size_t followed = 0;  // observations with time >= t*, none of them reached by t*
    std::size_t reached = 0;   // events by t*
    for (const EventTime& e : sample) {
      if (e.outcome == EventOutcome::kFailed) continue;
      if (e.time_s >= by_time_s) ++followed;
      if (e.outcome == EventOutcome::kReached && e.time_s <= by_time_s) ++reached;
    }
    const double half = 0.5 * (1.0 - confidence);
    if (s.survival == 1.0 && followed > 0) {
      out.fraction_ci_high = 1.0 - std::pow(half, 1.0 / static_cast<double>(followed));
    }
    if (s.survival == 0.0 && reached > 0) {
      out.fraction_ci_low = std::pow(half, 1.0 / static_cast<double>(reached));
    }
  }
  return out;
}

PairedTimeComparison CompareTimesPaired(std::span<const EventTime> a,
                                        std::span<const EventTime> b) {
  if (a.size() != b.size() || a.empty()) {
    throw std::invalid_argument("CompareTimesPaired: samples of " + std::to_string(a.size()) +
                                " and " + std::to_string(b.size()) +
                                " trials, expected equal, non-zero lengths");
  }
  SortedObservations(a, "CompareTimesPaired (A)");  // only to check every time
  SortedObservations(b, "CompareTimesPaired (B)");
  PairedTimeComparison out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].outcome == EventOutcome::kFailed || b[i].outcome == EventOutcome::kFailed) {
      ++out.excluded;
      continue;
    }
    ++out.pairs;
    const bool a_reached = a[i].outcome == EventOutcome::kReached;
    const bool b_reached = b[i].outcome == EventOutcome::kReached;
    const double ta = a[i].time_s;
    const double tb = b[i].time_s;
    if (a_reached && b_reached) {
      if (ta < tb) ++out.a_faster;
      if (tb < ta) ++out.b_faster;
      if (ta == tb) ++out.ties;
    } else if (a_reached && ta <= tb) {
      ++out.a_faster;  // B not reached by tb >= ta
    } else if (b_reached && tb <= ta) {
      ++out.b_faster;
    } else {
      ++out.undetermined;
    }
  }
  out.sign_test_p = SignTestP(out.a_faster, out.b_faster);
  return out;
}

LogRankTest CompareLogRank(std::span<const EventTime> a, std::span<const EventTime> b) {
  const std::vector<EventTime> xa = SortedObservations(a, "CompareLogRank (A)");
  const std::vector<EventTime> xb = SortedObservations(b, "CompareLogRank (B)");
  if (xa.empty() || xb.empty()) {
    throw std::invalid_argument("CompareLogRank: a sample with no trial reached or censored (" +
                                std::to_string(xa.size()) + " and " + std::to_string(xb.size()) +
                                "), expected at least one in each");
  }
  LogRankTest out;
  std::size_t ia = 0;
  std::size_t ib = 0;
  while (ia < xa.size() || ib < xb.size()) {
    const double t = std::min(ia < xa.size() ? xa[ia].time_s : xb[ib].time_s,
                              ib < xb.size() ? xb[ib].time_s : xa[ia].time_s);
    PooledCounts c{xa.size() - ia, xb.size() - ib, 0, 0};
    for (; ia < xa.size() && xa[ia].time_s == t; ++ia) {
      c.events_a += xa[ia].outcome == EventOutcome::kReached ? 1 : 0;
    }
    for (; ib < xb.size() && xb[ib].time_s == t; ++ib) {
      c.events_b += xb[ib].outcome == EventOutcome::kReached ? 1 : 0;
    }
    const auto d = static_cast<double>(c.events_a + c.events_b);
    if (d == 0.0) continue;
    const auto n = static_cast<double>(c.at_risk_a + c.at_risk_b);
    const double share_a = static_cast<double>(c.at_risk_a) / n;
    out.observed_a += c.events_a;
    out.observed_b += c.events_b;
    out.expected_a += d * share_a;
    if (n > 1.0) out.variance += d * share_a * (1.0 - share_a) * (n - d) / (n - 1.0);
  }
  out.expected_b = static_cast<double>(out.observed_a + out.observed_b) - out.expected_a;
  if (out.variance > 0.0) {
    const double diff = static_cast<double>(out.observed_a) - out.expected_a;
    out.chi_square = diff * diff / out.variance;
    out.p_value = std::erfc(std::sqrt(0.5 * out.chi_square));
  }
  return out;
}

json ToJson(const TimeEstimate& e) {
  switch (e.status) {
    case TimeEstimate::Status::kReached:
      return FiniteOrNull(e.time_s);
    case TimeEstimate::Status::kNotReached:
      return "not reached";
    case TimeEstimate::Status::kNoData:
      break;
  }
  return nullptr;
}

json ToJson(const KaplanMeierCurve& curve) {
  json steps = json::array();
  for (const KaplanMeierStep& s : curve.steps) {
    steps.push_back({{"time_s", s.time_s},
                     {"at_risk", s.at_risk},
                     {"events", s.events},
                     {"survival", s.survival},
                     {"std_error", FiniteOrNull(s.std_error)},
                     {"ci_low", FiniteOrNull(s.ci_low)},
                     {"ci_high", FiniteOrNull(s.ci_high)}});
  }
  return {{"observations", curve.observations},
          {"events", curve.events},
          {"failed", curve.failed},
          {"ci_level", curve.confidence},
          {"last_time_s", curve.last_time_s},
          {"steps", std::move(steps)}};
}

json ToJson(const MedianTime& m) {
  return {{"median_s", ToJson(m.median)},
          {"ci_low_s", ToJson(m.ci_low)},
          {"ci_high_s", ToJson(m.ci_high)},
          {"ci_level", m.confidence}};
}

json ToJson(const TimeToEventSummary& s) {
  return {{"trials", s.trials},
          {"failed", s.failed},
          {"reached", s.reached},
          {"censored", s.censored},
          {"median", ToJson(s.median)},
          {"by_time_s", FiniteOrNull(s.by_time_s)},
          {"fraction_reached", FiniteOrNull(s.fraction_reached)},
          {"fraction_ci_low", FiniteOrNull(s.fraction_ci_low)},
          {"fraction_ci_high", FiniteOrNull(s.fraction_ci_high)}};
}

json ToJson(const PairedTimeComparison& c) {
  return {{"pairs", c.pairs},
          {"excluded", c.excluded},
          {"a_faster", c.a_faster},
          {"b_faster", c.b_faster},
          {"ties", c.ties},
          {"undetermined", c.undetermined},
          {"sign_test_p", FiniteOrNull(c.sign_test_p)}};
}

json ToJson(const LogRankTest& t) {
  return {{"observed_a", t.observed_a},
          {"observed_b", t.observed_b},
          {"expected_a", t.expected_a},
          {"expected_b", t.expected_b},
          {"variance", t.variance},
          {"chi_square", FiniteOrNull(t.chi_square)},
          {"p_value", FiniteOrNull(t.p_value)}};
}

}  // namespace uvms
