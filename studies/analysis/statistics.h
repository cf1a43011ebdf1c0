#pragma once
// Monte Carlo statistics of one metric over trials, and paired comparisons between two
// controllers run on the same trials (common random numbers).
//
// Non-finite values are failed trials (or metrics a trial could not produce): they are left out
// and counted, never averaged in. Quantiles use Hyndman & Fan (1996) type 7 (linear
// interpolation between order statistics; R's and NumPy's default). The confidence interval of
// the mean is Student's: mean -+ t_{(1+c)/2, n-1} s / sqrt(n).

#include <cstddef>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <span>

namespace uvms {

/// Summary of a sample x_1..x_n (the finite values). Fields are NaN where n is too small: the
/// standard deviation and the interval need n >= 2, everything else n >= 1. Units are the
/// metric's.
struct SampleStatistics {
  std::size_t count = 0;     ///< n, the finite values used
  std::size_t excluded = 0;  ///< non-finite values left out
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std_dev = std::numeric_limits<double>::quiet_NaN();  ///< with n - 1 (Bessel)
  double median = std::numeric_limits<double>::quiet_NaN();
  double p5 = std::numeric_limits<double>::quiet_NaN();   ///< 5th percentile, type 7
  double p95 = std::numeric_limits<double>::quiet_NaN();  ///< 95th percentile, type 7
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double confidence = 0.95;                                   ///< level c of the interval [-]
  double ci_low = std::numeric_limits<double>::quiet_NaN();   ///< of the mean
  double ci_high = std::numeric_limits<double>::quiet_NaN();  ///< of the mean
};

/// Summarises the finite values of `values`. `confidence` in (0, 1), else
/// std::invalid_argument.
SampleStatistics Summarize(std::span<const double> values, double confidence = 0.95);

/// Paired comparison of a_i and b_i, the same trial i under two controllers. Pairs where either
/// value is non-finite are left out and counted.
struct PairedComparison {
  std::size_t pairs = 0;     ///< pairs with both values finite
  std::size_t excluded = 0;  ///< pairs left out
  /// Statistics of d_i = a_i - b_i; its interval is the paired t interval (Student 1908), which
  /// is narrower than comparing two independent means because common random numbers make a_i
  /// and b_i correlated.
  SampleStatistics difference;
  std::size_t a_less = 0;  ///< pairs with a_i < b_i
  std::size_t b_less = 0;  ///< pairs with b_i < a_i
  std::size_t ties = 0;    ///< pairs with a_i == b_i
  /// (a_less + ties / 2) / pairs: how often A beats B on a lower-is-better metric [-].
  double fraction_a_less = std::numeric_limits<double>::quiet_NaN();
  /// Two-sided exact sign test of "a_i < b_i as often as b_i < a_i", ties dropped (Conover 1999,
  /// Practical Nonparametric Statistics, Sec. 3.4): SignTestP(a_less, b_less); 1 when every
  /// pair ties [-].
  double sign_test_p = std::numeric_limits<double>::quiet_NaN();
};

/// Compares two equal-length samples pairwise; std::invalid_argument if the lengths differ.
PairedComparison ComparePaired(std::span<const double> a, std::span<const double> b,
                               double confidence = 0.95);

/// Two-sided exact sign test of "A wins as often as B": p = min(1, 2 P[X <= min(a_wins, b_wins)]),
/// X ~ Binomial(a_wins + b_wins, 1/2) (Conover 1999, Sec. 3.4; ties are dropped before the call),
/// the binomial CDF by Boost.Math; 1 when a_wins + b_wins = 0 [-].
double SignTestP(std::size_t a_wins, std::size_t b_wins);

/// Quantile of a sorted, finite sample, Hyndman & Fan type 7: with h = (n - 1) p,
/// Q(p) = x_(floor h) + (h - floor h)(x_(floor h + 1) - x_(floor h)), 0-based order statistics.
/// NaN for an empty sample; p in [0, 1], else std::invalid_argument.
double Quantile(std::span<const double> sorted, double p);

/// The CDF of Student's t distribution with `dof` > 0 degrees of freedom (real-valued), by
/// Boost.Math (boost::math::students_t_distribution). NaN for a NaN t.
double StudentTCdf(double t, double dof);

/// The p-quantile of Student's t, p in (0, 1), finite `dof` > 0, by Boost.Math; within 1e-14
/// relative of a 50-digit evaluation for dof 1 .. 1e6 (docs/libraries.md).
/// t_{0.975,1} = 12.706, t_{0.975,10} = 2.228, t_{0.975,199} = 1.972.
double StudentTQuantile(double p, double dof);

/// The p-quantile of the standard normal distribution, p in (0, 1), by Boost.Math.
double NormalQuantile(double p);

/// {"count", "excluded", "mean", "std", "median", "p5", "p95", "min", "max", "ci_level",
/// "ci_low", "ci_high"}; NaN as null. Units are those of the metric it summarises.
nlohmann::json ToJson(const SampleStatistics& statistics);

/// {"pairs", "excluded", "mean_difference", "ci_low", "ci_high", "ci_level", "difference" (the
/// full SampleStatistics of a - b), "a_less", "b_less", "ties", "fraction_a_less",
/// "sign_test_p"}; NaN as null.
nlohmann::json ToJson(const PairedComparison& comparison);

}  // namespace uvms
