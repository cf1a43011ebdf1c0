#include "studies/analysis/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include "common/numbers.h"

namespace uvms {
namespace statistics_test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(StatisticsTest, SummaryOfKnownData) {
  // n = 8, mean 5, sum of squares 32: s = sqrt(32 / 7). The NaN and the infinity are failed
  // trials and are only counted.
  const std::vector<double> x{4, 2, 5, 4, kNaN, 9, 4, 7, kInf, 5};
  const SampleStatistics s = Summarize(x);
  EXPECT_EQ(s.count, 8u);
  EXPECT_EQ(s.excluded, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std_dev, std::sqrt(32.0 / 7.0));
  // Type 7 on the sorted 2 4 4 4 5 5 7 9: h = 7 p (R: quantile(x, c(.05, .5, .95)) = 2.7 4.5 8.3).
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.p5, 2.7);
  EXPECT_DOUBLE_EQ(s.p95, 8.3);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  // t_{0.975, 7} = 2.364624 (R: qt(0.975, 7)).
  const double half = 2.3646242515927849 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);
  EXPECT_NEAR(s.ci_low, 5.0 - half, 1e-12);
  EXPECT_NEAR(s.ci_high, 5.0 + half, 1e-12);
  EXPECT_EQ(s.confidence, 0.95);
  // A 90 % interval is narrower: t_{0.95, 7} = 1.894579.
  EXPECT_NEAR(Summarize(x, 0.90).ci_high - 5.0, 1.8945786050900073 * std::sqrt(4.0 / 7.0), 1e-12);
}

TEST(StatisticsTest, SmallSamples) {
  const SampleStatistics none = Summarize(std::vector<double>{kNaN, kNaN});
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.excluded, 2u);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.median) && std::isnan(none.ci_low));
  const SampleStatistics one = Summarize(std::vector<double>{3.5});
  EXPECT_EQ(one.mean, 3.5);
  EXPECT_EQ(one.median, 3.5);
  EXPECT_EQ(one.p5, 3.5);
  EXPECT_TRUE(std::isnan(one.std_dev));
  EXPECT_TRUE(std::isnan(one.ci_high));
  const nlohmann::json j = ToJson(one);
  EXPECT_TRUE(j.at("std").is_null());
  EXPECT_EQ(j.at("mean"), 3.5);
  EXPECT_EQ(j.size(), 12u);
  EXPECT_THROW(Summarize(std::vector<double>{1, 2}, 1.0), std::invalid_argument);
}

TEST(StatisticsTest, QuantileType7) {
  const std::vector<double> x{1, 2, 3, 4, 5};
  EXPECT_EQ(Quantile(x, 0.0), 1.0);
  EXPECT_EQ(Quantile(x, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.1), 1.4);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.625), 3.5);
  EXPECT_TRUE(std::isnan(Quantile(std::vector<double>{}, 0.5)));
  EXPECT_THROW(Quantile(x, 1.5), std::invalid_argument);
}

TEST(StatisticsTest, StudentTQuantileMatchesTables) {
  // Two-sided 95 % values of every t table; more digits from R's qt().
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706204736174707, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.302652729749464, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.975, 3), 3.182446305284263, 1e-11);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.228138851986273, 1e-11);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.042272456301238, 1e-11);
  EXPECT_NEAR(StudentTQuantile(0.975, 199), 1.971956544249395, 1e-9);
  EXPECT_NEAR(StudentTQuantile(0.995, 5), 4.032142983557536, 1e-11);
  EXPECT_NEAR(StudentTQuantile(0.95, 20), 1.724718242920787, 1e-11);
  EXPECT_NEAR(StudentTQuantile(0.025, 10), -2.228138851986273, 1e-11);
  EXPECT_EQ(StudentTQuantile(0.5, 7), 0.0);
  // Non-integer dof (an independent Simpson quadrature of the density gave 6.0166629).
  EXPECT_NEAR(StudentTQuantile(0.975, 1.5), 6.0166629, 1e-6);
  // Towards the normal distribution.
  EXPECT_NEAR(StudentTQuantile(0.975, 1e5), 1.959963984540054, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e8), 1.959963984540054, 1e-7);
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.05), -1.6448536269514722, 1e-15);
  EXPECT_THROW(StudentTQuantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(0.9, 0.0), std::invalid_argument);
}

TEST(StatisticsTest, QuantileInvertsTheCdf) {
  // The quantile and the CDF are separate Boost.Math evaluations; the tolerance is relative to
  // the smaller tail. (Kept from the hand-written code, whose incomplete beta lost digits with
  // dof, hence dof <= 1000.)
  for (double dof : {0.7, 1.0, 2.0, 2.5, 4.0, 9.0, 57.0, 1000.0}) {
    for (double p : {1e-8, 0.001, 0.025, 0.2, 0.5, 0.7, 0.95, 0.975, 0.999, 1 - 1e-8}) {
      const double t = StudentTQuantile(p, dof);
      const double tail = std::min(p, 1.0 - p);
      EXPECT_NEAR(StudentTCdf(t, dof), p, 1e-11 * tail) << "p " << p << " dof " << dof;
    }
  }
  // Either side of 1e4 dof (where the hand-written code switched to Cornish-Fisher) no jump.
  for (double p : {0.001, 0.975}) {
    EXPECT_NEAR(StudentTQuantile(p, 9999.0), StudentTQuantile(p, 10001.0), 1e-6);
  }
  // dof = 1 is the Cauchy distribution: F(t) = 1/2 + atan(t) / pi.
  EXPECT_NEAR(StudentTCdf(3.0, 1.0), 0.5 + std::atan(3.0) / std::numbers::pi, 1e-15);
  for (double p : {1e-10, 0.3, 0.9, 1 - 1e-10}) {
    EXPECT_NEAR(0.5 * std::erfc(-NormalQuantile(p) / std::numbers::sqrt2), p, 1e-14 * p);
  }
}

TEST(StatisticsTest, ConfidenceIntervalCoversTheMean) {
  // 4000 samples of 5 normal draws: the 95 % interval holds the true mean 95 +- 1.1 % of the
  // time (3 standard errors of a binomial proportion).
  std::mt19937_64 rng(20240917);
  std::normal_distribution<double> draw(10.0, 2.0);
  int covered = 0;
  const int runs = 4000;
  for (int r = 0; r < runs; ++r) {
    std::vector<double> x(5);
    for (double& v : x) v = draw(rng);
    const SampleStatistics s = Summarize(x);
    covered += s.ci_low <= 10.0 && 10.0 <= s.ci_high;
  }
  EXPECT_NEAR(covered / static_cast<double>(runs), 0.95, 3 * std::sqrt(0.95 * 0.05 / runs));
}

TEST(StatisticsTest, PairedComparison) {
  const std::vector<double> a{1, 2, 3, 4, kNaN, 7};
  const std::vector<double> b{2, 2, 5, 3, 1, kInf};
  const PairedComparison c = ComparePaired(a, b);
  EXPECT_EQ(c.pairs, 4u);
  EXPECT_EQ(c.excluded, 2u);
  EXPECT_DOUBLE_EQ(c.difference.mean, -0.5);  // d = -1 0 -2 1
  EXPECT_EQ(c.a_less, 2u);
  EXPECT_EQ(c.b_less, 1u);
  EXPECT_EQ(c.ties, 1u);
  EXPECT_DOUBLE_EQ(c.fraction_a_less, 2.5 / 4.0);
  EXPECT_DOUBLE_EQ(c.sign_test_p, 1.0);  // 2 P[Bin(3, 1/2) <= 1] = 2 x 4/8
  // Common random numbers: a constant offset is detected exactly, whatever the spread of the
  // trials themselves.
  const std::vector<double> base{3, 9, 1, 12, 7, 5, 8, 2, 6, 10};
  std::vector<double> shifted = base;
  for (double& v : shifted) v -= 0.25;
  const PairedComparison d = ComparePaired(shifted, base);
  EXPECT_DOUBLE_EQ(d.difference.mean, -0.25);
  EXPECT_NEAR(d.difference.ci_low, -0.25, 1e-15);
  EXPECT_NEAR(d.difference.ci_high, -0.25, 1e-15);
  EXPECT_EQ(d.fraction_a_less, 1.0);
  EXPECT_DOUBLE_EQ(d.sign_test_p, 2.0 / 1024.0);  // 10 of 10: 2 x 2^-10
  // Each sample's own interval is about 5 wide: unpaired, the offset would be lost in it.
  EXPECT_GT(Summarize(shifted).ci_high - Summarize(shifted).ci_low, 4.0);
  // Larger samples, against the exact sums 2 sum_{j <= k} binomial(n, j) / 2^n in rationals
  // (Python's fractions): n = 200 pairs, 80 of them a < b, and n = 1000, 450.
  for (const auto& [n, k, exact] :
       {std::tuple{200, 80, 0.0056851559967503055}, std::tuple{1000, 450, 0.0017305360849763176}}) {
    std::vector<double> lower(n, 0.0), upper(n, -1.0);
    for (int i = 0; i < k; ++i) upper[i] = 1.0;
    EXPECT_NEAR(ComparePaired(lower, upper).sign_test_p, exact, 1e-14 * exact) << n << " " << k;
  }
  // Every pair tied: no evidence either way.
  EXPECT_EQ(ComparePaired(base, base).sign_test_p, 1.0);
  EXPECT_THROW(ComparePaired(a, base), std::invalid_argument);
  const nlohmann::json j = ToJson(c);
  EXPECT_EQ(j.at("mean_difference"), -0.5);
  EXPECT_EQ(j.at("difference").at("count"), 4);
  EXPECT_EQ(j.at("pairs"), 4);
}

}  // namespace
}  // namespace statistics_test
}  // namespace uvms
