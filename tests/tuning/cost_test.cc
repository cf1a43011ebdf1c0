// CostModel (studies/tuning/cost.h): the cost J and the normalised constraint values g_j of a
// parameter set's trials, absolute and relative bounds, and trials that cannot produce a
// constrained metric.

#include "common/numbers.h"
#include "studies/tuning/cost.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace uvms::tuning {
namespace cost_test {
namespace {

// Metrics in TrialOutcome::metrics order.
const std::vector<std::string> kMetrics = {"rms", "late_rms", "settling_s"};

TrialOutcome Trial(std::int64_t index, double rms, double late_rms, double settling_s) {
  return {index, true, "", {rms, late_rms, settling_s}};
}

TrialOutcome Failed(std::int64_t index) { return {index, false, "diverged", {kNaN, kNaN, kNaN}}; }

CostModel Model(std::vector<MetricConstraint> constraints) {
  CostSettings settings;
  settings.weights = {{"rms", 1.0}};
  settings.constraints = std::move(constraints);
  settings.failure_penalty = 1000.0;
  return CostModel(settings, kMetrics, {{"rms", 2.0}});
}

TEST(CostModel, CostIsTheMeanOfTrialCostsWithFailuresAtThePenalty) {
  const CostModel model = Model({});
  const PointValue v = model.Value({Trial(0, 1.0, 1.0, 5.0), Trial(1, 3.0, 3.0, 5.0), Failed(2)});
  // J_t = rms / 2: 0.5, 1.5 and 1000 for the failed trial.
  EXPECT_DOUBLE_EQ(v.cost, (0.5 + 1.5 + 1000.0) / 3.0);
  EXPECT_TRUE(v.excess.empty());
}

TEST(CostModel, AbsoluteBoundIsNormalisedOverTheTrialsThatDidNotFail) {
  const CostModel model = Model({{"settling_s", 10.0, ""}});
  const PointValue v = model.Value({Trial(0, 1, 1, 8.0), Trial(1, 1, 1, 11.0), Failed(2)});
  ASSERT_EQ(v.excess.size(), 1u);
  EXPECT_DOUBLE_EQ(v.excess[0], (9.5 - 10.0) / 10.0);  // mean 9.5, the failed trial not in it
  EXPECT_TRUE(v.Feasible());
}

TEST(CostModel, ATrialWithoutTheMetricViolatesTheBound) {
  // Two trials settle at 5 s, well inside 10 s; the third never settles (NaN). Skipping it would
  // make the point feasible (mean 5 s); it is infeasible by the missing fraction 1/3.
  const CostModel model = Model({{"settling_s", 10.0, ""}});
  const PointValue v =
      model.Value({Trial(0, 1, 1, 5.0), Trial(1, 1, 1, kNaN), Trial(2, 1, 1, 5.0)});
  ASSERT_EQ(v.excess.size(), 1u);
  EXPECT_DOUBLE_EQ(v.excess[0], 1.0 / 3.0);
  EXPECT_FALSE(v.Feasible());
  // Above the bound as well: the measured excess and the missing fraction add up.
  const PointValue w =
      model.Value({Trial(0, 1, 1, 12.0), Trial(1, 1, 1, kNaN), Trial(2, 1, 1, 12.0)});
  EXPECT_DOUBLE_EQ(w.excess[0], 0.2 + 1.0 / 3.0);
}

TEST(CostModel, NoTrialWithTheMetricIsAFullViolation) {
  const CostModel model = Model({{"settling_s", 10.0, ""}});
  EXPECT_DOUBLE_EQ(model.Value({Trial(0, 1, 1, kNaN), Failed(1)}).excess[0], 1.0);
  EXPECT_DOUBLE_EQ(model.Value({Failed(0)}).excess[0], 1.0);
}

TEST(CostModel, RelativeBoundIsOnTheRatioOfMeans) {
  // mean rms = 1.05 over mean late_rms = 1.0: 5 % above the late window, against 2 % allowed.
  const CostModel model = Model({{"rms", 1.02, "late_rms"}});
  const PointValue v = model.Value({Trial(0, 1.0, 1.0, 1), Trial(1, 1.1, 1.0, 1)});
  ASSERT_EQ(v.excess.size(), 1u);
  EXPECT_DOUBLE_EQ(v.excess[0], (2.1 / 2.0 - 1.02) / 1.02);
  EXPECT_FALSE(v.Feasible());
  // The ratio of means, not the mean of ratios: 0.2 / 0.1 in one trial does not dominate.
  const PointValue w = model.Value({Trial(0, 0.2, 0.1, 1), Trial(1, 9.7, 9.9, 1)});
  EXPECT_DOUBLE_EQ(w.excess[0], ((0.2 + 9.7) / (0.1 + 9.9) - 1.02) / 1.02);
  EXPECT_TRUE(w.Feasible());
}

TEST(CostModel, RelativeBoundCountsATrialMissingEitherMetric) {
  const CostModel model = Model({{"rms", 1.02, "late_rms"}});
  const PointValue v = model.Value({Trial(0, 1.0, 1.0, 1), Trial(1, 1.0, kNaN, 1),
                                    Trial(2, kNaN, 1.0, 1), Trial(3, 1.0, 1.0, 1)});
  EXPECT_DOUBLE_EQ(v.excess[0], 0.5);  // the measured ratio 1 is inside; 2 of 4 trials lack one
}

TEST(CostModel, RelativeBoundOnAZeroReference) {
  const CostModel model = Model({{"rms", 1.02, "late_rms"}});
  // Both zero: equal, a ratio of 1, inside the bound.
  EXPECT_DOUBLE_EQ(model.Value({Trial(0, 0.0, 0.0, 1)}).excess[0], (1.0 - 1.02) / 1.02);
  // A positive mean over a zero reference: a full violation.
  EXPECT_DOUBLE_EQ(model.Value({Trial(0, 0.1, 0.0, 1)}).excess[0], 1.0);
}

TEST(CostModel, MaximumBoundMustHoldInEveryTrial) {
  // Settling at 5, 5 and 14 s: the mean 8 s meets 10 s, the slowest trial does not.
  MetricConstraint every{"settling_s", 10.0, ""};
  every.statistic = MetricConstraint::Statistic::kMax;
  const std::vector<TrialOutcome> trials = {Trial(0, 1, 1, 5.0), Trial(1, 1, 1, 14.0),
                                            Trial(2, 1, 1, 5.0), Failed(3)};
  EXPECT_DOUBLE_EQ(Model({{"settling_s", 10.0, ""}}).Value(trials).excess[0], -0.2);
  EXPECT_DOUBLE_EQ(Model({every}).Value(trials).excess[0], 0.4);
  // A relative maximum is the largest per-trial ratio: 1.5 / 1.0 in trial 1.
  MetricConstraint ratio{"rms", 1.02, "late_rms"};
  ratio.statistic = MetricConstraint::Statistic::kMax;
  const PointValue v = Model({ratio}).Value({Trial(0, 1.0, 1.0, 1), Trial(1, 1.5, 1.0, 1)});
  EXPECT_DOUBLE_EQ(v.excess[0], (1.5 - 1.02) / 1.02);
  // A missing trial still adds its fraction.
  const PointValue w = Model({every}).Value({Trial(0, 1, 1, 5.0), Trial(1, 1, 1, kNaN)});
  EXPECT_DOUBLE_EQ(w.excess[0], 0.5);
  EXPECT_EQ(every.Name(), "settling_s (max)");
  EXPECT_EQ(ratio.Name(), "rms/late_rms (max)");
}

TEST(CostModel, ConstraintOnAnUntrackedMetricIsRefused) {
  EXPECT_THROW(Model({{"rms", 1.02, "not_tracked"}}), std::invalid_argument);
  EXPECT_THROW(Model({{"not_tracked", 1.0, ""}}), std::invalid_argument);
}

}  // namespace
}  // namespace cost_test
}  // namespace uvms::tuning
