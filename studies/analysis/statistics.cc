#include "studies/analysis/statistics.h"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/json_output.h"
#include "common/numbers.h"

namespace uvms {
namespace {

using nlohmann::json;

// Boost.Math's t distribution in double throughout, without its default promotion to long
// double: as accurate here (within 1e-14 of 50-digit values either way) and 6 times faster at 199
// dof. The sign test keeps the default policy: promoted, its binomial tail is within 1 ulp of the
// exact sum, 2e-14 without (docs/libraries.md).
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using StudentT = boost::math::students_t_distribution<double, DoublePolicy>;

void RequireProbability(double p, const char* what, bool closed) {
  const bool ok = closed ? (p >= 0.0 && p <= 1.0) : (p > 0.0 && p < 1.0);
  if (!ok) {
    throw std::invalid_argument(std::string(what) + ": probability " + std::to_string(p) +
                                (closed ? " outside [0, 1]" : " outside (0, 1)"));
  }
}

}  // namespace

double NormalQuantile(double p) {
  RequireProbability(p, "NormalQuantile", false);
  return boost::math::quantile(boost::math::normal_distribution<double, DoublePolicy>(), p);
}

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("StudentTCdf: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  return boost::math::cdf(StudentT(dof), t);
}

double StudentTQuantile(double p, double dof) {
  RequireProbability(p, "StudentTQuantile", false);
  if (!(dof > 0.0) || std::isinf(dof)) {
    throw std::invalid_argument("StudentTQuantile: dof must be finite and > 0");
  }
  return boost::math::quantile(StudentT(dof), p);
}

double Quantile(std::span<const double> sorted, double p) {
  RequireProbability(p, "Quantile", true);
  if (sorted.empty()) return kNaN;
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= sorted.size()) return sorted.back();
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

SampleStatistics Summarize(std::span<const double> values, double confidence) {
  RequireProbability(confidence, "Summarize: confidence", false);
  SampleStatistics out;
  out.confidence = confidence;
  std::vector<double> x;
  x.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) x.push_back(v);
  }
  out.count = x.size();
  out.excluded = values.size() - x.size();
  if (x.empty()) return out;

  // Summed in trial order, so that the result is the same however the trials were scheduled.
  double sum = 0.0;
  for (double v : x) sum += v;
  const double n = static_cast<double>(x.size());
  out.mean = sum / n;
  if (x.size() >= 2) {
    double squares = 0.0;  // two-pass, for accuracy when the spread is small against the mean
    for (double v : x) squares += (v - out.mean) * (v - out.mean);
    out.std_dev = std::sqrt(squares / (n - 1.0));
    const double half_width =
        StudentTQuantile(0.5 * (1.0 + confidence), n - 1.0) * out.std_dev / std::sqrt(n);
    out.ci_low = out.mean - half_width;
    out.ci_high = out.mean + half_width;
  }
  std::sort(x.begin(), x.end());
  out.median = Quantile(x, 0.5);
  out.p5 = Quantile(x, 0.05);
  out.p95 = Quantile(x, 0.95);
  out.min = x.front();
  out.max = x.back();
  return out;
}

PairedComparison ComparePaired(std::span<const double> a, std::span<const double> b,
                               double confidence) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("ComparePaired: samples differ in length (" +
                                std::to_string(a.size()) + " against " + std::to_string(b.size()) +
                                ")");
  }
  PairedComparison out;
  std::vector<double> d;
  d.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
    d.push_back(a[i] - b[i]);
    if (a[i] < b[i]) {
      ++out.a_less;
    } else if (b[i] < a[i]) {
      ++out.b_less;
    } else {
      ++out.ties;
    }
  }
  out.pairs = d.size();
  out.excluded = a.size() - d.size();
  out.difference = Summarize(d, confidence);
  if (out.pairs == 0) return out;
  out.fraction_a_less = (static_cast<double>(out.a_less) + 0.5 * static_cast<double>(out.ties)) /
                        static_cast<double>(out.pairs);
  out.sign_test_p = SignTestP(out.a_less, out.b_less);
  return out;
}

double SignTestP(std::size_t a_wins, std::size_t b_wins) {
  const std::size_t trials = a_wins + b_wins;
  if (trials == 0) return 1.0;
  const boost::math::binomial_distribution<double> ties_dropped(static_cast<double>(trials), 0.5);
  return std::min(
      1.0, 2.0 * boost::math::cdf(ties_dropped, static_cast<double>(std::min(a_wins, b_wins))));
}

json ToJson(const SampleStatistics& s) {
  return {{"count", s.count},
          {"excluded", s.excluded},
          {"mean", FiniteOrNull(s.mean)},
          {"std", FiniteOrNull(s.std_dev)},
          {"median", FiniteOrNull(s.median)},
          {"p5", FiniteOrNull(s.p5)},
          {"p95", FiniteOrNull(s.p95)},
          {"min", FiniteOrNull(s.min)},
          {"max", FiniteOrNull(s.max)},
          {"ci_level", s.confidence},
          {"ci_low", FiniteOrNull(s.ci_low)},
          {"ci_high", FiniteOrNull(s.ci_high)}};
}

json ToJson(const PairedComparison& c) {
  return {{"pairs", c.pairs},
          {"excluded", c.excluded},
          {"mean_difference", FiniteOrNull(c.difference.mean)},
          {"ci_low", FiniteOrNull(c.difference.ci_low)},
          {"ci_high", FiniteOrNull(c.difference.ci_high)},
          {"ci_level", c.difference.confidence},
          {"difference", ToJson(c.difference)},
          {"a_less", c.a_less},
          {"b_less", c.b_less},
          {"ties", c.ties},
          {"fraction_a_less", FiniteOrNull(c.fraction_a_less)},
          {"sign_test_p", FiniteOrNull(c.sign_test_p)}};
}

}  // namespace uvms
