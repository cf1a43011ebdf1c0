#pragma once
// Censored time-to-event statistics over trials (issue 29, rule 5): the reaching and settling
// times of studies/analysis/metrics.h, where a trial in which the event never happened is not a
// missing value but "not reached by c_i", c_i the end of the window in which the event was looked
// for. A mean over the trials that reached is biased toward fast; these estimators use every
// trial.
//
// - Kaplan-Meier estimator (Kaplan & Meier, "Nonparametric estimation from incomplete
//   observations", JASA 53:457, 1958), at the distinct event times t_1 < t_2 < ...:
//     S(t) = prod_{t_j <= t} (1 - d_j / n_j),
//   d_j the events at t_j, n_j the observations at risk (time >= t_j). Ties between an event and
//   a censoring at the same time are resolved the standard way: the events come first, so a
//   trial censored at t_j is still at risk at t_j.
// - Greenwood's variance (Greenwood, "The natural duration of cancer", Rep. Public Health Med.
//   Subj. 33, HMSO, 1926): Var S(t) = S(t)^2 v(t), v(t) = sum_{t_j <= t} d_j / (n_j (n_j - d_j)).
// - Pointwise interval of S(t), log-log transformed (Kalbfleisch & Prentice, The Statistical
//   Analysis of Failure Time Data, 1980, Sec. 1.3; R survival's conf.type = "log-log"): with
//   z = Phi^-1((1 + c) / 2) and w = z sqrt(v(t)) / |ln S(t)|,
//     [S(t)^exp(w), S(t)^exp(-w)],
//   which stays inside [0, 1]. Where S = 1 (before the first event) it is [1, 1]; where S = 0 (the
//   last trial at risk reached) it is [0, 0] (R reports NA at both).
// - A time quantile (here the median, p = 0.5) of a decreasing step curve C (S or one of its
//   interval's ends) is the smallest t with C(t) <= 1 - p; where C equals 1 - p (within
//   sqrt(eps) = 1.5e-8, R's tolerance) from t_j until the next event time t_{j+1}, it is the
//   midpoint (t_j + t_{j+1}) / 2 (R's quantile.survfit). Without censoring the median is thereby
//   the sample median (Hyndman & Fan type 7 at p = 0.5, statistics.h). When C never drops to
//   1 - p the quantile is "not reached": an explicit state, not a number.
// - Interval of the median (Brookmeyer & Crowley, "A confidence interval for the median survival
//   time", Biometrics 38:29, 1982): the times t whose pointwise interval of S(t) contains 0.5,
//   i.e. from the median of the interval's lower curve to the median of its upper curve; the
//   upper end is "not reached" when the upper curve stays above 0.5.
//
// Failed trials (the simulation itself failed, so no time exists) are not censored observations:
// they are counted separately and left out, never treated as "not reached by c".

#include <cstddef>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <vector>

namespace uvms {

/// How one trial ended with respect to one event.
enum class EventOutcome {
  kReached,   ///< the event happened at time_s
  kCensored,  ///< not reached by time_s, the end of the window it was looked for in
  kFailed,    ///< the trial failed: no time, counted apart and never used as censored
};

/// One trial's time to an event. Build it with Reached, Censored or Failed.
struct EventTime {
  EventOutcome outcome = EventOutcome::kFailed;
  double time_s = std::numeric_limits<double>::quiet_NaN();  ///< event or censoring time [s]

  static EventTime Reached(double time_s) { return {EventOutcome::kReached, time_s}; }
  static EventTime Censored(double time_s) { return {EventOutcome::kCensored, time_s}; }
  static EventTime Failed() { return {}; }
  /// Equal outcomes, and equal times unless failed (a failed trial's NaN time is no value).
  bool operator==(const EventTime& other) const {
    return outcome == other.outcome && (outcome == EventOutcome::kFailed || time_s == other.time_s);
  }
};

/// A time metric as metrics.h writes it (NaN when the event did not happen in the window) made
/// into an EventTime: finite -> reached at time_s, NaN -> censored at window_end_s [s]. A failed
/// trial has to be passed as EventTime::Failed() by the caller: the metric alone cannot tell.
/// std::invalid_argument if window_end_s is not finite and >= 0, or time_s is infinite, < 0 or
/// after window_end_s.
EventTime EventTimeFromMetric(double time_s, double window_end_s);

/// S(t) and its pointwise log-log interval on one step of the curve.
struct KaplanMeierStep {
  double time_s = 0.0;      ///< t_j, a distinct event time [s]
  std::size_t at_risk = 0;  ///< n_j, observations with time >= t_j
  std::size_t events = 0;   ///< d_j, events at t_j
  double survival = 1.0;    ///< S(t_j), the fraction not yet reached just after t_j [-]
  /// Greenwood's sqrt(S^2 v); NaN where S = 0 (v is infinite there, 0 * inf) [-].
  double std_error = 0.0;
  double ci_low = 1.0;   ///< of S(t_j), log-log [-]
  double ci_high = 1.0;  ///< of S(t_j), log-log [-]
};

/// The Kaplan-Meier curve of one sample; S(t) = 1 before the first step and is known up to
/// last_time_s, the largest observed time.
struct KaplanMeierCurve {
  std::size_t observations = 0;        ///< reached + censored
  std::size_t events = 0;              ///< reached
  std::size_t failed = 0;              ///< failed trials, left out
  double confidence = 0.95;            ///< level c of the intervals [-]
  double last_time_s = 0.0;            ///< largest event or censoring time [s]
  std::vector<KaplanMeierStep> steps;  ///< one per distinct event time, ascending
};

/// The Kaplan-Meier curve of `sample` (failed trials counted and left out). std::invalid_argument
/// if confidence is outside (0, 1), a time is not finite or is < 0, or no trial was reached or
/// censored (an empty sample, or every trial failed).
KaplanMeierCurve EstimateKaplanMeier(std::span<const EventTime> sample, double confidence = 0.95);

/// S(t) and its interval at one time t.
struct SurvivalAt {
  double survival = std::numeric_limits<double>::quiet_NaN();  ///< [-]
  double ci_low = std::numeric_limits<double>::quiet_NaN();    ///< [-]
  double ci_high = std::numeric_limits<double>::quiet_NaN();   ///< [-]
};

/// S(t) of `curve` at time_s >= 0 (else std::invalid_argument): right-continuous, NaN beyond
/// last_time_s unless S has reached 0 (nothing is known past the last trial).
SurvivalAt EvaluateSurvival(const KaplanMeierCurve& curve, double time_s);

/// A time that a curve may never reach.
struct TimeEstimate {
  enum class Status {
    kReached,     ///< time_s holds the value
    kNotReached,  ///< the curve never dropped to the level within the observed times
    kNoData,      ///< no trial was reached or censored (every trial failed)
  };
  Status status = Status::kNoData;
  double time_s = std::numeric_limits<double>::quiet_NaN();  ///< [s], only when kReached

  static TimeEstimate Reached(double time_s) { return {Status::kReached, time_s}; }
  static TimeEstimate NotReached() { return {Status::kNotReached}; }
  /// Equal states, and equal times when reached (time_s is NaN otherwise).
  bool operator==(const TimeEstimate& other) const {
    return status == other.status && (status != Status::kReached || time_s == other.time_s);
  }
};

/// The Kaplan-Meier median and its Brookmeyer-Crowley interval (header comment).
struct MedianTime {
  TimeEstimate median;
  TimeEstimate ci_low;
  TimeEstimate ci_high;
  double confidence = 0.95;  ///< [-]
};

/// The median time of `curve`, and its interval at the curve's level.
MedianTime EstimateMedian(const KaplanMeierCurve& curve);

/// What issue 29's rule 5 reports for one time metric of one controller.
struct TimeToEventSummary {
  std::size_t trials = 0;    ///< every trial, failed ones included
  std::size_t failed = 0;    ///< failed trials (not censored; left out of everything below)
  std::size_t reached = 0;   ///< k of "k / (trials - failed) reached by the end of the window"
  std::size_t censored = 0;  ///< not reached by the end of their window
  MedianTime median;
  double by_time_s = std::numeric_limits<double>::quiet_NaN();  ///< the stated time t* [s]
  /// 1 - S(t*), the fraction reached by t*, with the interval [1 - high, 1 - low] of S's;
  /// NaN when every trial failed or t* is past the last observed time. Where that interval has
  /// zero width, the exact binomial (Clopper & Pearson, Biometrika 26:404, 1934) bound for
  /// 0 of m or m of m replaces its open end: S(t*) = 1 with m trials followed to t* gives
  /// [0, 1 - ((1 - c)/2)^(1/m)]; S(t*) = 0 with m reached by t* gives [((1 - c)/2)^(1/m), 1].
  /// Without censoring before t* that is the exact interval of the binomial proportion [-].
  double fraction_reached = std::numeric_limits<double>::quiet_NaN();
  double fraction_ci_low = std::numeric_limits<double>::quiet_NaN();   ///< [-]
  double fraction_ci_high = std::numeric_limits<double>::quiet_NaN();  ///< [-]
};

/// Summarises `sample` (one EventTime per trial). Every trial failed is a result (median
/// kNoData, fractions NaN), not an error; std::invalid_argument for an empty sample, by_time_s
/// not finite or < 0, confidence outside (0, 1), or a bad time (EstimateKaplanMeier).
TimeToEventSummary SummarizeTimeToEvent(std::span<const EventTime> sample, double by_time_s,
                                        double confidence = 0.95);

/// Paired comparison of the same trials under laws A and B (common random numbers: trial i has
/// the same seed under both). Pair i is decided when
///   - both reached: A is faster if t_A < t_B, B if t_B < t_A, a tie if equal;
///   - one reached at t and the other was censored at c >= t: the one that reached is faster;
/// and undetermined otherwise (both censored, or censored at c < t: the other might have reached
/// between c and t). Pairs with a failed member are excluded, not undetermined.
struct PairedTimeComparison {
  std::size_t pairs = 0;         ///< pairs with neither trial failed
  std::size_t excluded = 0;      ///< pairs with a failed trial
  std::size_t a_faster = 0;      ///< decided for A (wins)
  std::size_t b_faster = 0;      ///< decided for B (losses)
  std::size_t ties = 0;          ///< both reached at the same time
  std::size_t undetermined = 0;  ///< not decidable under censoring
  /// Exact two-sided sign test on the decided, untied pairs: SignTestP(a_faster, b_faster)
  /// (statistics.h); 1 when none is decided [-].
  double sign_test_p = std::numeric_limits<double>::quiet_NaN();
};

/// Compares two equal-length samples pairwise; std::invalid_argument if the lengths differ, the
/// samples are empty, or a time is bad.
PairedTimeComparison CompareTimesPaired(std::span<const EventTime> a, std::span<const EventTime> b);

/// Unpaired log-rank test of S_A = S_B (Mantel, "Evaluation of survival data and two new rank
/// order statistics", Cancer Chemother. Rep. 50:163, 1966; Mantel & Haenszel 1959). At each
/// distinct event time t_j of the pooled sample, with n_j = n_Aj + n_Bj at risk and
/// d_j = d_Aj + d_Bj events:
///   E_A = sum d_j n_Aj / n_j,  V = sum d_j (n_Aj / n_j)(n_Bj / n_j)(n_j - d_j) / (n_j - 1),
///   chi^2 = (O_A - E_A)^2 / V, p = P[chi^2_1 > chi^2] = erfc(sqrt(chi^2 / 2)).
/// It ignores the pairing, so it is the test to use when trials are not common.
struct LogRankTest {
  std::size_t observed_a = 0;  ///< O_A, events of A
  std::size_t observed_b = 0;  ///< O_B
  double expected_a = 0.0;     ///< E_A [-]
  double expected_b = 0.0;     ///< E_B = O_A + O_B - E_A [-]
  double variance = 0.0;       ///< V [-]
  /// NaN when V = 0 (no events, or nothing to compare) [-].
  double chi_square = std::numeric_limits<double>::quiet_NaN();
  double p_value = std::numeric_limits<double>::quiet_NaN();  ///< [-]
};

/// Log-rank test of A against B, failed trials left out; std::invalid_argument for a bad time or
/// a sample with no observation.
LogRankTest CompareLogRank(std::span<const EventTime> a, std::span<const EventTime> b);

/// A TimeEstimate as JSON: the time [s], the string "not reached", or null (no data).
nlohmann::json ToJson(const TimeEstimate& estimate);

/// {"observations", "events", "failed", "ci_level", "last_time_s", "steps": [{"time_s",
/// "at_risk", "events", "survival", "std_error", "ci_low", "ci_high"}]}; NaN as null.
nlohmann::json ToJson(const KaplanMeierCurve& curve);

/// {"median_s", "ci_low_s", "ci_high_s" (each as ToJson(TimeEstimate)), "ci_level"}.
nlohmann::json ToJson(const MedianTime& median);

/// {"trials", "failed", "reached", "censored", "median" (ToJson(MedianTime)), "by_time_s",
/// "fraction_reached", "fraction_ci_low", "fraction_ci_high"}; NaN as null.
nlohmann::json ToJson(const TimeToEventSummary& summary);

/// {"pairs", "excluded", "a_faster", "b_faster", "ties", "undetermined", "sign_test_p"}.
nlohmann::json ToJson(const PairedTimeComparison& comparison);

/// {"observed_a", "observed_b", "expected_a", "expected_b", "variance", "chi_square",
/// "p_value"}; NaN as null.
nlohmann::json ToJson(const LogRankTest& test);

}  // namespace uvms
