#include "studies/analysis/survival.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/numbers.h"
#include "studies/analysis/statistics.h"

namespace uvms {

// Readable failures of EXPECT_EQ on a TimeEstimate (found by argument-dependent lookup).
void PrintTo(const TimeEstimate& estimate, std::ostream* os) { *os << ToJson(estimate).dump(); }

namespace survival_test {
namespace {

using Status = TimeEstimate::Status;

EventTime R(double t) { return EventTime::Reached(t); }
EventTime C(double t) { return EventTime::Censored(t); }

// Freireich et al. (Blood 21:699, 1963), remission times in weeks, as in Gehan (Biometrika
// 52:203, 1965), R's survival::gehan and Kleinbaum & Klein, Survival Analysis, 3rd ed., Ch. 2.
// 6-MP arm: 9 relapses, 12 censored ("+").
std::vector<EventTime> SixMp() {
  return {R(6),  R(6),  R(6),  C(6),  R(7),  C(9),  R(10), C(10), C(11), R(13), R(16),
          C(17), C(19), C(20), R(22), R(23), C(25), C(32), C(32), C(34), C(35)};
}

// Placebo arm: 21 relapses, none censored.
std::vector<EventTime> Placebo() {
  std::vector<EventTime> out;
  for (double t : {1, 1, 2, 2, 3, 4, 4, 5, 5, 8, 8, 8, 8, 11, 11, 12, 12, 15, 17, 22, 23}) {
    out.push_back(R(t));
  }
  return out;
}

TEST(SurvivalTest, FreireichSixMpKaplanMeierTable) {
  const KaplanMeierCurve km = EstimateKaplanMeier(SixMp());
  EXPECT_EQ(km.observations, 21u);
  EXPECT_EQ(km.events, 9u);
  EXPECT_EQ(km.failed, 0u);
  EXPECT_EQ(km.last_time_s, 35.0);
  // The table of Kleinbaum & Klein (Ch. 2) and R's summary(survfit(..., conf.type =
  // "log-log")): t, n.risk, n.event, survival (exact rationals), std.err, lower and upper 95 %.
  struct Row {
    double t;
    std::size_t n, d;
    double s, se_printed, low_printed, high_printed;
  };
  const std::vector<Row> table{{6, 21, 3, 18.0 / 21.0, 0.0764, 0.620, 0.952},
                               {7, 17, 1, 96.0 / 119.0, 0.0869, 0.563, 0.923},
                               {10, 15, 1, 64.0 / 85.0, 0.0963, 0.503, 0.889},
                               {13, 12, 1, 176.0 / 255.0, 0.1068, 0.432, 0.849},
                               {16, 11, 1, 32.0 / 51.0, 0.1141, 0.368, 0.805},
                               {22, 7, 1, 64.0 / 119.0, 0.1282, 0.268, 0.747},
                               {23, 6, 1, 160.0 / 357.0, 0.1346, 0.188, 0.680}};
  ASSERT_EQ(km.steps.size(), table.size());
  double v = 0.0;  // Greenwood's sum, by hand
  for (std::size_t j = 0; j < table.size(); ++j) {
    const Row& r = table[j];
    const KaplanMeierStep& s = km.steps[j];
    EXPECT_EQ(s.time_s, r.t);
    EXPECT_EQ(s.at_risk, r.n);
    EXPECT_EQ(s.events, r.d);
    EXPECT_NEAR(s.survival, r.s, 1e-12) << r.t;
    v += static_cast<double>(r.d) / static_cast<double>(r.n * (r.n - r.d));
    EXPECT_NEAR(s.std_error, r.s * std::sqrt(v), 1e-12) << r.t;
    EXPECT_NEAR(s.std_error, r.se_printed, 5e-5) << r.t;
    EXPECT_NEAR(s.ci_low, r.low_printed, 5e-4) << r.t;
    EXPECT_NEAR(s.ci_high, r.high_printed, 5e-4) << r.t;
  }
  // More digits of the first interval, by hand: S = 6/7, v = 3 / (21 x 18) = 1/126,
  // w = 1.959963984540054 sqrt(1/126) / ln(7/6), [S^exp(w), S^exp(-w)].
  const double w = 1.959963984540054 * std::sqrt(1.0 / 126.0) / std::log(7.0 / 6.0);
  EXPECT_NEAR(km.steps[0].ci_low, std::pow(6.0 / 7.0, std::exp(w)), 1e-12);
  EXPECT_NEAR(km.steps[0].ci_high, std::pow(6.0 / 7.0, std::exp(-w)), 1e-12);
  EXPECT_NEAR(km.steps[0].ci_low, 0.6197179552659839, 1e-12);

  // R: median 23, 0.95LCL 13 (the lower curve is 0.432 at 13, 0.503 at 10), UCL NA (the upper
  // curve ends at 0.680).
  const MedianTime m = EstimateMedian(km);
  EXPECT_EQ(m.median, TimeEstimate::Reached(23.0));
  EXPECT_EQ(m.ci_low, TimeEstimate::Reached(13.0));
  EXPECT_EQ(m.ci_high, TimeEstimate::NotReached());
  EXPECT_EQ(m.confidence, 0.95);
}

TEST(SurvivalTest, WithoutCensoringKaplanMeierIsTheEmpiricalComplement) {
  const std::vector<EventTime> placebo = Placebo();
  const KaplanMeierCurve km = EstimateKaplanMeier(placebo);
  EXPECT_EQ(km.events, 21u);
  ASSERT_EQ(km.steps.size(), 12u);  // 12 distinct times
  for (double t = 0.0; t <= 25.0; t += 0.5) {
    const auto below = std::count_if(placebo.begin(), placebo.end(),
                                     [t](const EventTime& e) { return e.time_s <= t; });
    const SurvivalAt s = EvaluateSurvival(km, t);
    EXPECT_NEAR(s.survival, 1.0 - static_cast<double>(below) / 21.0, 1e-12) << t;
  }
  // Greenwood without censoring is the binomial sqrt(S (1 - S) / n): at 8, S = 8/21.
  EXPECT_NEAR(km.steps[5].std_error, std::sqrt(8.0 / 21.0 * 13.0 / 21.0 / 21.0), 1e-12);
  // The last trial reached at 23: S = 0, Greenwood's 0 x inf is undefined, the interval [0, 0].
  EXPECT_EQ(km.steps.back().survival, 0.0);
  EXPECT_TRUE(std::isnan(km.steps.back().std_error));
  EXPECT_EQ(km.steps.back().ci_low, 0.0);
  EXPECT_EQ(km.steps.back().ci_high, 0.0);
  // Past the last time S stays 0 (everyone reached), so it is known.
  EXPECT_EQ(EvaluateSurvival(km, 100.0).survival, 0.0);

  // The median is the sample median, the 11th of 21 (type 7 at p = 0.5); the interval from the
  // lower curve (0.425 at 4) and the upper curve (0.482 at 11, 0.578 at 8), by hand.
  std::vector<double> sorted;
  for (const EventTime& e : placebo) sorted.push_back(e.time_s);
  const MedianTime m = EstimateMedian(km);
  EXPECT_EQ(m.median, TimeEstimate::Reached(Quantile(sorted, 0.5)));
  EXPECT_EQ(m.median, TimeEstimate::Reached(8.0));
  EXPECT_EQ(m.ci_low, TimeEstimate::Reached(4.0));
  EXPECT_EQ(m.ci_high, TimeEstimate::Reached(11.0));
}

TEST(SurvivalTest, MedianWithoutCensoringIsTheSampleMedian) {
  // Distinct times, odd and even n: for even n, S = 1/2 between the two middle order statistics
  // and the median is their midpoint, as type 7's.
  std::mt19937_64 rng(29);
  std::exponential_distribution<double> time(1.0 / 30.0);
  for (std::size_t n : {1u, 2u, 3u, 10u, 11u, 200u, 201u}) {
    std::vector<EventTime> sample;
    std::vector<double> sorted;
    for (std::size_t i = 0; i < n; ++i) {
      sorted.push_back(time(rng));
      sample.push_back(R(sorted.back()));
    }
    std::sort(sorted.begin(), sorted.end());
    const MedianTime m = EstimateMedian(EstimateKaplanMeier(sample));
    ASSERT_EQ(m.median.status, Status::kReached) << n;
    EXPECT_NEAR(m.median.time_s, Quantile(sorted, 0.5), 1e-12 * sorted.back()) << n;
  }
  // 1 2 2 3: S = 1/4 after 2, so the median is 2, as the sample median (2 + 2) / 2.
  const MedianTime tied = EstimateMedian(EstimateKaplanMeier(std::vector{R(1), R(2), R(2), R(3)}));
  EXPECT_EQ(tied.median, TimeEstimate::Reached(2.0));
}

TEST(SurvivalTest, AllCensoredIsNotReached) {
  const std::vector<EventTime> sample(20, C(60.0));
  const KaplanMeierCurve km = EstimateKaplanMeier(sample);
  EXPECT_TRUE(km.steps.empty());
  const MedianTime m = EstimateMedian(km);
  EXPECT_EQ(m.median, TimeEstimate::NotReached());
  EXPECT_EQ(m.ci_low, TimeEstimate::NotReached());
  EXPECT_EQ(m.ci_high, TimeEstimate::NotReached());
  const nlohmann::json j = ToJson(m);
  EXPECT_EQ(j.at("median_s"), "not reached");
  EXPECT_EQ(j.at("ci_high_s"), "not reached");
  const TimeToEventSummary s = SummarizeTimeToEvent(sample, 30.0);
  EXPECT_EQ(s.reached, 0u);
  EXPECT_EQ(s.censored, 20u);
  EXPECT_EQ(s.fraction_reached, 0.0);
  // 0 of 20 reached by 30 s: the log-log interval would be [0, 0]; Clopper-Pearson's upper end
  // is 1 - 0.025^(1/20) = 0.16843 (R: binom.test(0, 20)$conf.int = 0.0000000 0.1684335).
  EXPECT_EQ(s.fraction_ci_low, 0.0);
  EXPECT_NEAR(s.fraction_ci_high, 1.0 - std::pow(0.025, 1.0 / 20.0), 1e-15);
  EXPECT_NEAR(s.fraction_ci_high, 0.1684335, 5e-8);
  // A trial censored before t* was not followed to it: 0 of 2.
  const TimeToEventSummary early = SummarizeTimeToEvent(std::vector{C(1), C(10), C(10)}, 5.0);
  EXPECT_EQ(early.fraction_reached, 0.0);
  EXPECT_NEAR(early.fraction_ci_high, 1.0 - std::sqrt(0.025), 1e-15);
}

TEST(SurvivalTest, EventsComeBeforeCensoringsAtTheSameTime) {
  // At t = 2: two events and a censoring. Events first: n = 5 at risk, S = 3/5; then at 3 the
  // censored trial has left: n = 2, S = 3/10. (Censorings first would give 2/4, then 1/4.)
  std::vector<EventTime> sample{C(2), R(2), R(3), R(2), C(4)};
  for (int permutation = 0; permutation < 2; ++permutation) {
    const KaplanMeierCurve km = EstimateKaplanMeier(sample);
    ASSERT_EQ(km.steps.size(), 2u);
    EXPECT_EQ(km.steps[0].at_risk, 5u);
    EXPECT_EQ(km.steps[0].events, 2u);
    EXPECT_NEAR(km.steps[0].survival, 3.0 / 5.0, 1e-12);
    EXPECT_EQ(km.steps[1].at_risk, 2u);
    EXPECT_NEAR(km.steps[1].survival, 3.0 / 10.0, 1e-12);
    // Greenwood: 2 / (5 x 3) + 1 / (2 x 1).
    EXPECT_NEAR(km.steps[1].std_error, 0.3 * std::sqrt(2.0 / 15.0 + 0.5), 1e-12);
    EXPECT_EQ(EstimateMedian(km).median, TimeEstimate::Reached(3.0));
    std::reverse(sample.begin(), sample.end());
  }
}

TEST(SurvivalTest, FractionReachedByAStatedTime) {
  const KaplanMeierCurve km = EstimateKaplanMeier(SixMp());
  const std::vector<EventTime> six_mp = SixMp();
  // By t* = 10 (an event time, S right-continuous): 1 - 64/85 = 21/85, and the interval of S
  // at 10 (0.503, 0.889) mirrored.
  const TimeToEventSummary s = SummarizeTimeToEvent(six_mp, 10.0);
  EXPECT_EQ(s.trials, 21u);
  EXPECT_EQ(s.reached, 9u);
  EXPECT_EQ(s.censored, 12u);
  EXPECT_EQ(s.failed, 0u);
  EXPECT_NEAR(s.fraction_reached, 21.0 / 85.0, 1e-12);
  EXPECT_NEAR(s.fraction_ci_low, 1.0 - km.steps[2].ci_high, 1e-15);
  EXPECT_NEAR(s.fraction_ci_high, 1.0 - km.steps[2].ci_low, 1e-15);
  EXPECT_NEAR(s.fraction_ci_low, 1.0 - 0.889, 5e-4);
  // Just before 10: still 1 - 96/119.
  EXPECT_NEAR(SummarizeTimeToEvent(six_mp, 9.999).fraction_reached, 23.0 / 119.0, 1e-12);
  const TimeToEventSummary before = SummarizeTimeToEvent(six_mp, 5.0);
  EXPECT_EQ(before.fraction_reached, 0.0);
  EXPECT_EQ(before.fraction_ci_low, 0.0);
  EXPECT_NEAR(before.fraction_ci_high, 1.0 - std::pow(0.025, 1.0 / 21.0), 1e-15);
  // Every placebo trial reached by 100: [0.025^(1/21), 1] = [0.8389, 1] (R: binom.test(21, 21)).
  const TimeToEventSummary all = SummarizeTimeToEvent(Placebo(), 100.0);
  EXPECT_EQ(all.fraction_reached, 1.0);
  EXPECT_NEAR(all.fraction_ci_low, std::pow(0.025, 1.0 / 21.0), 1e-15);
  EXPECT_NEAR(all.fraction_ci_low, 0.8389, 5e-5);
  EXPECT_EQ(all.fraction_ci_high, 1.0);
  // At the last censoring (35) it is known; past it, it is not.
  EXPECT_NEAR(SummarizeTimeToEvent(six_mp, 35.0).fraction_reached, 1.0 - 160.0 / 357.0, 1e-12);
  EXPECT_TRUE(std::isnan(SummarizeTimeToEvent(six_mp, 35.5).fraction_reached));
  EXPECT_TRUE(std::isnan(EvaluateSurvival(km, 35.5).ci_low));
  EXPECT_EQ(s.median.median, TimeEstimate::Reached(23.0));
}

TEST(SurvivalTest, FailedTrialsAreCountedNotCensored) {
  std::vector<EventTime> with_failed = SixMp();
  with_failed.insert(with_failed.begin() + 3, EventTime::Failed());
  with_failed.push_back(EventTime::Failed());
  const KaplanMeierCurve km = EstimateKaplanMeier(with_failed);
  EXPECT_EQ(km.failed, 2u);
  EXPECT_EQ(km.observations, 21u);
  EXPECT_EQ(ToJson(km).at("steps"), ToJson(EstimateKaplanMeier(SixMp())).at("steps"));
  const TimeToEventSummary s = SummarizeTimeToEvent(with_failed, 10.0);
  EXPECT_EQ(s.trials, 23u);
  EXPECT_EQ(s.failed, 2u);
  EXPECT_EQ(s.censored, 12u);
  EXPECT_NEAR(s.fraction_reached, 21.0 / 85.0, 1e-12);

  // Every trial failed: a result, not an error, and no number.
  const std::vector<EventTime> all_failed(5, EventTime::Failed());
  const TimeToEventSummary none = SummarizeTimeToEvent(all_failed, 10.0);
  EXPECT_EQ(none.failed, 5u);
  EXPECT_EQ(none.median.median.status, Status::kNoData);
  EXPECT_TRUE(std::isnan(none.fraction_reached));
  const nlohmann::json j = ToJson(none);
  EXPECT_TRUE(j.at("median").at("median_s").is_null());
  EXPECT_TRUE(j.at("fraction_reached").is_null());
  EXPECT_EQ(j.at("trials"), 5);
  EXPECT_EQ(j.size(), 9u);
}

TEST(SurvivalTest, EventTimeFromMetric) {
  EXPECT_EQ(EventTimeFromMetric(12.5, 60.0), R(12.5));
  EXPECT_EQ(EventTimeFromMetric(kNaN, 60.0), C(60.0));
  EXPECT_EQ(EventTimeFromMetric(60.0, 60.0), R(60.0));
  EXPECT_THROW(EventTimeFromMetric(61.0, 60.0), std::invalid_argument);
  EXPECT_THROW(EventTimeFromMetric(-1.0, 60.0), std::invalid_argument);
  EXPECT_THROW(EventTimeFromMetric(kNaN, -1.0), std::invalid_argument);
  EXPECT_THROW(EventTimeFromMetric(std::numeric_limits<double>::infinity(), 60.0),
               std::invalid_argument);
}

TEST(SurvivalTest, PairedComparisonUnderCensoring) {
  // Trial by trial (A, B), window end 60:
  const std::vector<EventTime> a{
      R(10), R(20), R(30), R(30), C(60), R(40), C(30), C(60), R(5), EventTime::Failed(), R(7)};
  const std::vector<EventTime> b{
      R(12), R(15), R(30), C(60), R(50), C(35), R(40), C(60), C(5), R(1), EventTime::Failed()};
  // 0: A faster. 1: B faster. 2: tie. 3: A reached, B censored later: A. 4: B likewise: B.
  // 5: A reached at 40, B censored at 35 < 40: undetermined. 6: B reached at 40, A censored at
  // 30: undetermined. 7: both censored. 8: A at 5, B censored at 5 (not reached by 5): A.
  // 9, 10: a failed member, excluded.
  const PairedTimeComparison c = CompareTimesPaired(a, b);
  EXPECT_EQ(c.pairs, 9u);
  EXPECT_EQ(c.excluded, 2u);
  EXPECT_EQ(c.a_faster, 3u);
  EXPECT_EQ(c.b_faster, 2u);
  EXPECT_EQ(c.ties, 1u);
  EXPECT_EQ(c.undetermined, 3u);
  // 3 against 2: 2 P[Bin(5, 1/2) <= 2] = 2 x 16/32 = 1 (capped).
  EXPECT_EQ(c.sign_test_p, 1.0);
  // Swapping A and B swaps wins and losses only.
  const PairedTimeComparison swapped = CompareTimesPaired(b, a);
  EXPECT_EQ(swapped.a_faster, 2u);
  EXPECT_EQ(swapped.b_faster, 3u);
  EXPECT_EQ(swapped.undetermined, 3u);
  const nlohmann::json j = ToJson(c);
  EXPECT_EQ(j.at("undetermined"), 3);
  EXPECT_EQ(j.size(), 7u);
}

TEST(SurvivalTest, PairedSignTestByHand) {
  // 7 decided for A (3 of them against a censored B), 1 for B, 2 undetermined:
  // p = 2 (C(8,0) + C(8,1)) / 2^8 = 18/256.
  std::vector<EventTime> a{R(1), R(1), R(1), R(1), R(2), R(2), R(2), R(9), C(60), C(60)};
  std::vector<EventTime> b{R(2), R(2), R(2), R(2), C(60), C(60), C(60), R(3), C(60), C(60)};
  const PairedTimeComparison c = CompareTimesPaired(a, b);
  EXPECT_EQ(c.a_faster, 7u);
  EXPECT_EQ(c.b_faster, 1u);
  EXPECT_EQ(c.undetermined, 2u);
  EXPECT_DOUBLE_EQ(c.sign_test_p, 18.0 / 256.0);
  // 5 for A, none for B: 2 / 2^5.
  const std::vector<EventTime> fast(5, R(1));
  const std::vector<EventTime> never(5, C(60));
  EXPECT_DOUBLE_EQ(CompareTimesPaired(fast, never).sign_test_p, 2.0 / 32.0);
  // Nothing decided: p = 1.
  EXPECT_EQ(CompareTimesPaired(never, never).sign_test_p, 1.0);
  EXPECT_EQ(CompareTimesPaired(never, never).undetermined, 5u);
  // SignTestP is statistics.h's, the same as ComparePaired's: 12 against 3 is
  // 2 (1 + 15 + 105 + 455) / 2^15 = 1152 / 32768.
  EXPECT_DOUBLE_EQ(SignTestP(12, 3), 1152.0 / 32768.0);
  EXPECT_DOUBLE_EQ(SignTestP(3, 12), 1152.0 / 32768.0);
}

TEST(SurvivalTest, LogRankFreireich) {
  // O_A = 9, E_A = 19.25 (R's survdiff(Surv(time, cens) ~ treat, gehan): expected 19.25 and
  // 10.75, "Chisq= 16.8 on 1 degrees of freedom, p= 4e-05"); E_A, V and chi^2 as exact
  // rationals (fractions): E_A = 406602257588 / 21121645545, V = 6.2569605736755,
  // chi^2 = 16.792940989216532.
  const LogRankTest t = CompareLogRank(SixMp(), Placebo());
  EXPECT_EQ(t.observed_a, 9u);
  EXPECT_EQ(t.observed_b, 21u);
  EXPECT_NEAR(t.expected_a, 406602257588.0 / 21121645545.0, 1e-12);
  EXPECT_NEAR(t.expected_b, 30.0 - 406602257588.0 / 21121645545.0, 1e-12);
  EXPECT_NEAR(t.expected_b, 10.75, 5e-3);
  EXPECT_NEAR(t.variance, 6.2569605736755, 1e-12);
  EXPECT_NEAR(t.chi_square, 16.792940989216532, 1e-11);
  EXPECT_NEAR(t.p_value, std::erfc(std::sqrt(16.792940989216532 / 2.0)), 1e-15);
  EXPECT_NEAR(t.p_value, 4.17e-5, 5e-8);
  // Symmetric in A and B.
  const LogRankTest swapped = CompareLogRank(Placebo(), SixMp());
  EXPECT_NEAR(swapped.chi_square, t.chi_square, 1e-12);
  // Identical samples: O = E, chi^2 = 0, p = 1.
  const LogRankTest same = CompareLogRank(SixMp(), SixMp());
  EXPECT_NEAR(same.chi_square, 0.0, 1e-24);
  EXPECT_NEAR(same.p_value, 1.0, 1e-12);
  // No events at all: nothing to test.
  const std::vector<EventTime> never(4, C(60));
  EXPECT_TRUE(std::isnan(CompareLogRank(never, never).p_value));
  EXPECT_TRUE(ToJson(CompareLogRank(never, never)).at("p_value").is_null());
}

TEST(SurvivalTest, BadInputIsRejected) {
  auto message = [](auto call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const std::vector<EventTime> negative{R(1), R(-2)};
  EXPECT_EQ(message([&] { EstimateKaplanMeier(negative); }),
            "EstimateKaplanMeier: trial 1 event time -2.000000 s, expected a finite time >= 0 s");
  const std::vector<EventTime> censored_negative{R(1), C(-0.5)};
  EXPECT_EQ(
      message([&] { EstimateKaplanMeier(censored_negative); }),
      "EstimateKaplanMeier: trial 1 censoring time -0.500000 s, expected a finite time >= 0 s");
  const std::vector<EventTime> nan_time{C(kNaN)};
  EXPECT_THROW(EstimateKaplanMeier(nan_time), std::invalid_argument);
  const std::vector<EventTime> ok{R(1), C(2)};
  for (double c : {0.0, 1.0, -0.1, 1.5, kNaN}) {
    EXPECT_THROW(EstimateKaplanMeier(ok, c), std::invalid_argument) << c;
    EXPECT_THROW(SummarizeTimeToEvent(ok, 1.0, c), std::invalid_argument) << c;
  }
  EXPECT_EQ(message([&] { EstimateKaplanMeier(ok, 1.0); }),
            "EstimateKaplanMeier: confidence 1.000000 outside (0, 1)");
  const std::vector<EventTime> empty;
  EXPECT_EQ(message([&] { EstimateKaplanMeier(empty); }),
            "EstimateKaplanMeier: no trial reached or censored (0 trials, all failed or none), "
            "expected at least one");
  EXPECT_THROW(EstimateKaplanMeier(std::vector<EventTime>(3, EventTime::Failed())),
               std::invalid_argument);
  EXPECT_EQ(message([&] { SummarizeTimeToEvent(empty, 1.0); }),
            "SummarizeTimeToEvent: empty sample");
  EXPECT_THROW(SummarizeTimeToEvent(ok, -1.0), std::invalid_argument);
  EXPECT_THROW(SummarizeTimeToEvent(negative, 1.0), std::invalid_argument);
  EXPECT_THROW(EvaluateSurvival(EstimateKaplanMeier(ok), -1.0), std::invalid_argument);
  EXPECT_EQ(
      message([&] { CompareTimesPaired(ok, negative); }),
      "CompareTimesPaired (B): trial 1 event time -2.000000 s, expected a finite time >= 0 s");
  const std::vector<EventTime> three{R(1), R(2), R(3)};
  EXPECT_EQ(message([&] { CompareTimesPaired(ok, three); }),
            "CompareTimesPaired: samples of 2 and 3 trials, expected equal, non-zero lengths");
  EXPECT_THROW(CompareTimesPaired(empty, empty), std::invalid_argument);
  EXPECT_THROW(CompareLogRank(ok, empty), std::invalid_argument);
  EXPECT_THROW(CompareLogRank(negative, ok), std::invalid_argument);
}

TEST(SurvivalTest, JsonShapes) {
  const KaplanMeierCurve km = EstimateKaplanMeier(Placebo());
  const nlohmann::json j = ToJson(km);
  EXPECT_EQ(j.size(), 6u);
  EXPECT_EQ(j.at("steps").size(), 12u);
  EXPECT_EQ(j.at("steps")[0].size(), 7u);
  EXPECT_TRUE(j.at("steps").back().at("std_error").is_null());
  EXPECT_EQ(j.at("steps")[0].at("at_risk"), 21);
  const nlohmann::json s = ToJson(SummarizeTimeToEvent(SixMp(), 10.0));
  EXPECT_EQ(s.at("median").at("median_s"), 23.0);
  EXPECT_EQ(s.at("median").at("ci_low_s"), 13.0);
  EXPECT_EQ(s.at("median").at("ci_high_s"), "not reached");
  EXPECT_EQ(s.at("median").at("ci_level"), 0.95);
  EXPECT_EQ(s.at("reached"), 9);
  EXPECT_EQ(s.at("by_time_s"), 10.0);
  EXPECT_TRUE(ToJson(TimeEstimate{}).is_null());
}

}  // namespace
}  // namespace survival_test
}  // namespace uvms
