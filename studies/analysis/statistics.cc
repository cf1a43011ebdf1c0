#include "studies/analysis/statistics.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "studies/analysis/json_output.h"

namespace uvms {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction of the incomplete beta function by the modified Lentz method (Press et al.
// 2007, Numerical Recipes 3rd ed., Secs. 6.4 and 5.2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;  // keeps a denominator from vanishing
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  auto guard = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
  double c = 1.0;
  double d = 1.0 / guard(1.0 - qab * x / qap);
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    // Even step d_2m, then odd step d_2m+1 of the fraction.
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 / guard(1.0 + aa * d);
    c = guard(1.0 + aa / c);
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 / guard(1.0 + aa * d);
    c = guard(1.0 + aa / c);
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < kEps) break;
  }
  return h;
}

// I_x(a, b), with 1 - x passed separately so that x near 1 loses nothing to cancellation.
double RegularisedIncompleteBeta(double a, double b, double x, double one_minus_x) {
  if (x <= 0.0) return 0.0;
  if (one_minus_x <= 0.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log(one_minus_x));
  // The fraction converges fast below the mean (a + 1) / (a + b + 2); above it, use symmetry.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, one_minus_x) / b;
}

// P(T > t) for t >= 0, without the cancellation of 1 - CDF.
double StudentUpperTail(double t, double dof) {
  const double t2 = t * t;
  return 0.5 * RegularisedIncompleteBeta(0.5 * dof, 0.5, dof / (dof + t2), t2 / (dof + t2));
}

double StudentDensity(double t, double dof) {
  return std::exp(std::lgamma(0.5 * (dof + 1.0)) - std::lgamma(0.5 * dof) -
                  0.5 * std::log(dof * std::numbers::pi) -
                  0.5 * (dof + 1.0) * std::log1p(t * t / dof));
}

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
  if (p == 0.5) return 0.0;
  // Work in the smaller tail q, so that p near 1 keeps its digits.
  const double q = std::min(p, 1.0 - p);
  const double s = std::sqrt(-2.0 * std::log(q));
  // A&S 26.2.23: |error| < 4.5e-4.
  double x = s - (2.515517 + s * (0.802853 + s * 0.010328)) /
                     (1.0 + s * (1.432788 + s * (0.189269 + s * 0.001308)));
  // Halley's method on Q(x) = erfc(x / sqrt 2) / 2 = q (Q' = -phi, Q'' = x phi): cubic
  // convergence, so three steps reach rounding from 4.5e-4.
  for (int i = 0; i < 3; ++i) {
    const double phi = std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
    const double u = (0.5 * std::erfc(x / std::numbers::sqrt2) - q) / phi;
    x += u / (1.0 - 0.5 * x * u);
  }
  return p < 0.5 ? -x : x;
}

namespace {

// t > 0 with P(T > t) = alpha < 1/2.
double StudentUpperQuantile(double alpha, double dof) {
  // Closed forms: dof = 1 is the Cauchy distribution, tan(pi (1/2 - alpha)), written as
  // cot(pi alpha) to keep a small alpha's digits; dof = 2 has F(t) = 1/2 + t / (2 sqrt(2 + t^2)).
  if (dof == 1.0) return 1.0 / std::tan(std::numbers::pi * alpha);
  if (dof == 2.0) return (1.0 - 2.0 * alpha) / std::sqrt(2.0 * alpha * (1.0 - alpha));

  // Cornish-Fisher expansion about the normal quantile (A&S 26.7.5). Beyond 1e4 dof its next
  // term, O(z^11 / dof^5), is below 1e-15 for alpha > 1e-8, and it beats the incomplete beta,
  // whose prefactor exp(lgamma(a + b) - lgamma(a) - ...) cancels terms of size dof ln dof.
  const double z = -NormalQuantile(alpha);
  const double z2 = z * z;
  const double g1 = z * (z2 + 1.0) / 4.0;
  const double g2 = z * ((5.0 * z2 + 16.0) * z2 + 3.0) / 96.0;
  const double g3 = z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / 384.0;
  const double g4 =
      z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) / 92160.0;
  const double guess = z + (g1 + (g2 + (g3 + g4 / dof) / dof) / dof) / dof;
  if (dof > 1e4) return guess;

  // Newton on the upper tail Q(t) = alpha, kept inside a bracket [lo, hi] where Q(lo) > alpha
  // > Q(hi); a step leaving the bracket is replaced by bisection. The expansion can be far off
  // for dof < 3 in the far tail, hence the bracket.
  double lo = 0.0, hi = std::max(guess, 1.0);
  while (StudentUpperTail(hi, dof) > alpha) {
    lo = hi;
    hi *= 2.0;
  }
  double t = std::clamp(guess, lo, hi);
  for (int i = 0; i < 200; ++i) {
    const double excess = StudentUpperTail(t, dof) - alpha;  // > 0: t too small
    if (excess == 0.0) return t;
    if (excess > 0.0) {
      lo = t;
    } else {
      hi = t;
    }
    double next = t + excess / StudentDensity(t, dof);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 * t) return next;
    t = next;
  }
  return t;
}

}  // namespace

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("StudentTCdf: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  if (t == 0.0) return 0.5;
  const double upper = StudentUpperTail(std::abs(t), dof);
  return t > 0.0 ? 1.0 - upper : upper;
}

double StudentTQuantile(double p, double dof) {
  RequireProbability(p, "StudentTQuantile", false);
  if (!(dof > 0.0) || std::isinf(dof)) {
    throw std::invalid_argument("StudentTQuantile: dof must be finite and > 0");
  }
  if (p == 0.5) return 0.0;
  // By symmetry, solve for the upper tail alpha = min(p, 1 - p), which is exact for p >= 1/2;
  // mirroring p < 1/2 through 1 - p would round a tail of 1e-8 by 1e-8 relative.
  return p < 0.5 ? -StudentUpperQuantile(p, dof) : StudentUpperQuantile(1.0 - p, dof);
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
  const std::size_t trials = out.a_less + out.b_less;
  const std::size_t fewer = std::min(out.a_less, out.b_less);
  double tail = 0.0;  // P[X <= fewer], X ~ Binomial(trials, 1/2), summed in logs
  for (std::size_t j = 0; j <= fewer && trials > 0; ++j) {
    tail += std::exp(std::lgamma(trials + 1.0) - std::lgamma(j + 1.0) -
                     std::lgamma(static_cast<double>(trials - j) + 1.0) -
                     static_cast<double>(trials) * std::numbers::ln2);
  }
  out.sign_test_p = trials == 0 ? 1.0 : std::min(1.0, 2.0 * tail);
  return out;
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
