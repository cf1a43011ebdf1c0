// The second-order ("integrated") Gauss-Markov current of plant/ocean_current.h
// (acceleration_time_constant_s = T_a > 0): its exact discretisation against the integral that
// defines it, the statistics of V and V_dot against their closed forms, an acceleration whose
// statistics do not depend on the grid step, a_c = d(v_c)/dt, the speed clamp, the input
// checks, and the first-order model (T_a = 0) drawing what it always drew.
//
// Standard errors are honest: every statistic is first computed per trial, the trials draw from
// independent streams, and the error of the mean over trials is their spread / sqrt(trials).
// Within a trial the samples are correlated, which the per-trial grouping absorbs. Every check
// allows k = 4 standard errors. Known means (mu for V, 0 for V_dot and a_c) are used in the
// second moments, so that the per-trial estimates are unbiased for any record length.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "plant/ocean_current.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/input_error_message.h"

namespace uvms {
namespace ocean_current_acceleration_test {
namespace {

constexpr double kSigmas = 4.0;

// The mean of independent per-trial values and its standard error [unit of the values].
struct Estimate {
  double mean = 0.0;
  double standard_error = 0.0;
};
class TrialMean {
 public:
  void Add(double x) {
    ++n_;
    sum_ += x;
    sum2_ += x * x;
  }
  Estimate Result() const {
    const double mean = sum_ / n_;
    const double variance = (sum2_ - n_ * mean * mean) / (n_ - 1);
    return {mean, std::sqrt(std::max(variance, 0.0) / n_)};
  }

 private:
  double n_ = 0.0, sum_ = 0.0, sum2_ = 0.0;
};

// R_x(tau) and R_xdot(tau) of the class comment [x^2, x^2/s^2].
double SpeedAutocovariance(double sigma, double t, double ta, double tau) {
  if (t == ta) return sigma * sigma * (1.0 + tau / t) * std::exp(-tau / t);
  return sigma * sigma * (t * std::exp(-tau / t) - ta * std::exp(-tau / ta)) / (t - ta);
}
double RateAutocovariance(double sigma, double t, double ta, double tau) {
  if (t == ta) return sigma * sigma * (1.0 - tau / t) * std::exp(-tau / t) / (t * t);
  return sigma * sigma * (t * std::exp(-tau / ta) - ta * std::exp(-tau / t)) / (t * ta * (t - ta));
}

// The current of the brief: only the speed varies, so a_c = V_dot u with u fixed.
OceanCurrentParameters SpeedOnly(double grid_step_s, double acceleration_time_constant_s) {
  OceanCurrentParameters p;
  p.enabled = true;
  p.mean_speed_mps = 0.3;
  p.speed_sigma_mps = 0.05;
  p.speed_time_constant_s = 60.0;
  p.mean_direction_rad = 0.7;
  p.direction_sigma_rad = 0.0;
  p.mean_vertical_angle_rad = 0.1;
  p.vertical_angle_sigma_rad = 0.0;
  p.grid_step_s = grid_step_s;
  p.acceleration_time_constant_s = acceleration_time_constant_s;
  return p;
}

// Every process varying, fast enough to make a_c large; T_alpha = T_a exercises T = T_a.
OceanCurrentParameters AllVarying() {
  OceanCurrentParameters p;
  p.enabled = true;
  p.mean_speed_mps = 0.5;
  p.speed_sigma_mps = 0.1;
  p.speed_time_constant_s = 5.0;
  p.mean_direction_rad = 1.0;
  p.direction_sigma_rad = 0.3;
  p.direction_time_constant_s = 20.0;
  p.mean_vertical_angle_rad = -0.1;
  p.vertical_angle_sigma_rad = 0.05;
  p.vertical_angle_time_constant_s = 2.0;
  p.grid_step_s = 0.1;
  p.max_speed_mps = 10.0;  // far above the process: no clamping
  p.acceleration_time_constant_s = 2.0;
  return p;
}

// --- The exact discretisation.

// Q(h) = int_0^h exp(A u) G G^T exp(A^T u) du by composite 3-point Gauss-Legendre quadrature,
// with exp from Eigen's Pade approximant: independent of the closed form and its series. The
// integrand is entire with exponents at most 2 h max(1/T, 1/T_a) <= 20 here, so 400 panels
// leave a quadrature error below 1e-16 relative.
Eigen::Matrix2d QuadratureNoiseCovariance(double sigma, double t, double ta, double h) {
  const double a = 1.0 / t, b = 1.0 / ta;
  Eigen::Matrix2d A;
  A << -a, 1.0, 0.0, -b;
  const double s2 = sigma * sigma * a * (a + b);
  Eigen::Matrix2d GGt = Eigen::Matrix2d::Zero();
  GGt(1, 1) = 2.0 * b * s2;
  constexpr int kPanels = 400;
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const double width = h / kPanels;
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  for (int i = 0; i < kPanels; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double u = (i + 0.5 + 0.5 * nodes[j]) * width;
      const Eigen::Matrix2d e = (A * u).exp();
      q += (0.5 * width * weights[j]) * (e * GGt * e.transpose());
    }
  }
  return q;
}

struct DiscretisationCase {
  double t, ta, h;
  const char* what;
};

TEST(SecondOrderGaussMarkovTest, DiscretisationMatchesItsDefinition) {
  const DiscretisationCase kCases[] = {
      {60.0, 2.0, 0.1, "the brief's case, h = T_a / 20"},
      {60.0, 2.0, 0.01, "the brief's case, h = T_a / 200"},
      {2.0, 2.0, 0.2, "T = T_a: the removable singularity"},
      {2.0 * (1.0 + 1e-9), 2.0, 0.2, "T = T_a (1 + 1e-9)"},
      {2.0 * (1.0 - 1e-6), 2.0, 0.2, "T = T_a (1 - 1e-6)"},
      {0.5, 2.0, 0.2, "T < T_a"},
      {0.1, 1.0, 0.1, "series branch at its edge, D = -0.9"},
      {0.09, 1.0, 0.1, "closed-form branch at its edge, D = -1.01"},
      {0.02, 2.0, 0.2, "T << h: closed form, D = -9.9"},
      {1000.0, 2.0, 0.2, "T >> T_a"},
      {5.0, 5.0, 5.0, "h = T_a = T"},
      {2.5, 5.0, 5.0, "h = T_a, D = -1"},
  };
  const double sigma = 0.05;
  for (const DiscretisationCase& c : kCases) {
    SCOPED_TRACE(c.what);
    const SecondOrderGaussMarkovStep step = DiscretiseSecondOrderGaussMarkov(sigma, c.t, c.ta, c.h);
    Eigen::Matrix2d A;
    A << -1.0 / c.t, 1.0, 0.0, -1.0 / c.ta;
    const Eigen::Matrix2d phi = (A * c.h).exp();
    const Eigen::Matrix2d q = QuadratureNoiseCovariance(sigma, c.t, c.ta, c.h);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(step.transition(i, j), phi(i, j), 1e-14 * std::abs(phi(i, j)))
            << "Phi(" << i << ", " << j << ")";
        EXPECT_NEAR(step.noise_covariance(i, j), q(i, j), 3e-14 * std::abs(q(i, j)))
            << "Q(" << i << ", " << j << ")";
      }
    }
    const Eigen::Matrix2d& l = step.noise_factor;
    EXPECT_EQ(l(0, 1), 0.0);
    EXPECT_LT((l * l.transpose() - step.noise_covariance).cwiseAbs().maxCoeff(),
              1e-14 * step.noise_covariance.cwiseAbs().maxCoeff());
    // The stationary law is invariant under the step: P = Phi P Phi^T + Q.
    const Eigen::Matrix2d p = SecondOrderGaussMarkovStationaryCovariance(sigma, c.t, c.ta);
    const Eigen::Matrix2d residual =
        p - step.transition * p * step.transition.transpose() - step.noise_covariance;
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) EXPECT_LT(std::abs(residual(i, j)), 1e-14 * p(i, j));
    }
    // And P solves the Lyapunov equation A P + P A^T + G G^T = 0.
    Eigen::Matrix2d GGt = Eigen::Matrix2d::Zero();
    GGt(1, 1) = 2.0 / c.ta * p(1, 1);  // 2 b s^2 with s^2 = Var(y) = P_yy
    EXPECT_LT((A * p + p * A.transpose() + GGt).cwiseAbs().maxCoeff(), 1e-15 * p(1, 1) / c.ta);
  }
}

TEST(SecondOrderGaussMarkovTest, TimeConstantsEqualIsTheLimitOfNearlyEqual) {
  // Continuity through T = T_a from both sides, to the first order of the perturbation.
  const double ta = 2.0, h = 0.1;
  const SecondOrderGaussMarkovStep equal = DiscretiseSecondOrderGaussMarkov(1.0, ta, ta, h);
  for (double relative : {1e-12, -1e-12, 1e-8, -1e-8}) {
    const SecondOrderGaussMarkovStep near =
        DiscretiseSecondOrderGaussMarkov(1.0, ta * (1.0 + relative), ta, h);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(near.noise_covariance(i, j), equal.noise_covariance(i, j),
                    (4.0 * std::abs(relative) + 1e-15) * std::abs(equal.noise_covariance(i, j)))
            << relative;
        EXPECT_NEAR(near.transition(i, j), equal.transition(i, j),
                    (4.0 * std::abs(relative) + 1e-15) * std::abs(equal.transition(i, j)))
            << relative;
      }
    }
  }
}

TEST(SecondOrderGaussMarkovTest, RejectsArgumentsOutsideItsDomain) {
  EXPECT_THROW(DiscretiseSecondOrderGaussMarkov(1.0, 1.0, 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(DiscretiseSecondOrderGaussMarkov(1.0, 0.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(DiscretiseSecondOrderGaussMarkov(1.0, 1.0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(DiscretiseSecondOrderGaussMarkov(-1.0, 1.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(DiscretiseSecondOrderGaussMarkov(1.0, 1.0, 1.0, std::nan("")),
               std::invalid_argument);
  const SecondOrderGaussMarkovStep still = DiscretiseSecondOrderGaussMarkov(0.0, 1.0, 1.0, 0.1);
  EXPECT_EQ(still.noise_factor, Eigen::Matrix2d::Zero());
}

// --- V and V_dot against their closed forms.

struct ProcessCase {
  double t, ta, h, duration_s;
  int trials;
  const char* what;
};

void ExpectSpeedAndRateMatchTheory(const ProcessCase& c) {
  SCOPED_TRACE(c.what);
  OceanCurrentParameters p = SpeedOnly(c.h, c.ta);
  p.speed_time_constant_s = c.t;
  const double sigma = p.speed_sigma_mps, mu = p.mean_speed_mps;
  // Lags [s]: V on its own time scale, V_dot on T_a's and through its negative lobe.
  const std::vector<double> speed_lags = {0.0, 0.25 * c.t, c.t, 2.0 * c.t};
  const std::vector<double> rate_lags = {0.0, 0.5 * c.ta, c.ta, 3.0 * c.ta, c.t + c.ta};
  std::vector<TrialMean> speed_cov(speed_lags.size()), rate_cov(rate_lags.size());
  TrialMean speed_mean, rate_mean;
  for (int trial = 0; trial < c.trials; ++trial) {
    const OceanCurrent current(p, c.duration_s,
                               RandomStream(1313, trial, RandomPurpose::kOceanCurrent));
    const std::vector<double>& v = current.node_speed_mps();
    const std::vector<double>& r = current.node_speed_rate_mps2();
    const int n = current.num_nodes();
    double sv = 0.0, sr = 0.0;
    for (int k = 0; k < n; ++k) {
      sv += v[k];
      sr += r[k];
    }
    speed_mean.Add(sv / n);
    rate_mean.Add(sr / n);
    auto add_lagged = [&](const std::vector<double>& x, double mean,
                          const std::vector<double>& lags, std::vector<TrialMean>& out) {
      for (std::size_t i = 0; i < lags.size(); ++i) {
        const int lag = static_cast<int>(std::lround(lags[i] / c.h));
        double s = 0.0;
        for (int k = 0; k + lag < n; ++k) s += (x[k] - mean) * (x[k + lag] - mean);
        out[i].Add(s / (n - lag));
      }
    };
    add_lagged(v, mu, speed_lags, speed_cov);
    add_lagged(r, 0.0, rate_lags, rate_cov);
  }
  const Estimate vm = speed_mean.Result(), rm = rate_mean.Result();
  EXPECT_NEAR(vm.mean, mu, kSigmas * vm.standard_error) << "mean of V";
  EXPECT_NEAR(rm.mean, 0.0, kSigmas * rm.standard_error) << "mean of V_dot";
  for (std::size_t i = 0; i < speed_lags.size(); ++i) {
    const double tau = std::lround(speed_lags[i] / c.h) * c.h;
    const Estimate e = speed_cov[i].Result();
    const double expected = SpeedAutocovariance(sigma, c.t, c.ta, tau);
    EXPECT_NEAR(e.mean, expected, kSigmas * e.standard_error) << "R_V(" << tau << " s)";
    std::printf("[ measured ] %s: R_V(%g s) = %.5g +- %.2g, closed form %.5g [m^2/s^2]\n", c.what,
                tau, e.mean, e.standard_error, expected);
  }
  for (std::size_t i = 0; i < rate_lags.size(); ++i) {
    const double tau = std::lround(rate_lags[i] / c.h) * c.h;
    const Estimate e = rate_cov[i].Result();
    const double expected = RateAutocovariance(sigma, c.t, c.ta, tau);
    EXPECT_NEAR(e.mean, expected, kSigmas * e.standard_error) << "R_Vdot(" << tau << " s)";
    std::printf("[ measured ] %s: R_Vdot(%g s) = %.5g +- %.2g, closed form %.5g [m^2/s^4]\n",
                c.what, tau, e.mean, e.standard_error, expected);
  }
  // The checks are sharp enough to matter: 4 SE on the variance of V_dot is below 4 %.
  EXPECT_LT(rate_cov[0].Result().standard_error, 0.01 * RateAutocovariance(sigma, c.t, c.ta, 0.0));
}

TEST(OceanCurrentAccelerationTest, SpeedAndItsRateMatchTheirClosedForms) {
  // h = T_a / 10: the nodes' statistics do not depend on h (the discretisation is exact), and
  // the coarsest allowed grid halves the cost.
  ExpectSpeedAndRateMatchTheory({60.0, 2.0, 0.2, 1500.0, 300, "T = 60 s, T_a = 2 s"});
}

TEST(OceanCurrentAccelerationTest, SpeedAndItsRateMatchTheirClosedFormsAtEqualTimeConstants) {
  ExpectSpeedAndRateMatchTheory({5.0, 5.0, 0.5, 500.0, 300, "T = T_a = 5 s"});
}

// --- a_c does not depend on the grid.

// a_c along the current's direction u, at kSamples times per trial off the grid (uniform in
// kSpacing-second slots, from a stream of their own), over independent trials: per-trial mean
// and mean square, then their means over trials.
struct AccelerationStatistics {
  Estimate mean, mean_square;
};
AccelerationStatistics MeasureAcceleration(const OceanCurrentParameters& p, int trials,
                                           std::uint64_t seed) {
  constexpr int kSamples = 20;
  constexpr double kSpacing = 2.0;  // [s]
  const Vector3 u =
      CurrentVelocityFromSpeedAndAngles(1.0, p.mean_direction_rad, p.mean_vertical_angle_rad);
  TrialMean mean, mean_square;
  for (int trial = 0; trial < trials; ++trial) {
    const OceanCurrent current(p, kSamples * kSpacing,
                               RandomStream(seed, trial, RandomPurpose::kOceanCurrent));
    RandomStream times(seed, trial, RandomPurpose::kTuning);
    double s1 = 0.0, s2 = 0.0;
    for (int j = 0; j < kSamples; ++j) {
      const double t = (j + times.NextUniform()) * kSpacing;
      const double a = current.Sample(t).acceleration_E.dot(u);
      s1 += a;
      s2 += a * a;
    }
    mean.Add(s1 / kSamples);
    mean_square.Add(s2 / kSamples);
  }
  return {mean.Result(), mean_square.Result()};
}

// (x - y) / SE of the difference of two independent estimates [-].
double ZScore(const Estimate& x, const Estimate& y) {
  return (x.mean - y.mean) / std::hypot(x.standard_error, y.standard_error);
}

TEST(OceanCurrentAccelerationTest, AccelerationStatisticsDoNotDependOnTheGrid) {
  // Different seeds: the two grids see independent realisations, so the SEs add in quadrature.
  // Fewer trials on the fine grid, which costs 10 times more per trial.
  const double ta = 2.0;
  const AccelerationStatistics coarse = MeasureAcceleration(SpeedOnly(0.1, ta), 3000, 101);
  const AccelerationStatistics fine = MeasureAcceleration(SpeedOnly(0.01, ta), 1200, 102);
  const OceanCurrentParameters p = SpeedOnly(0.1, ta);
  const double variance = RateAutocovariance(p.speed_sigma_mps, p.speed_time_constant_s, ta, 0.0);
  std::printf(
      "[ measured ] second order, T_a = 2 s: RMS a_c = %.5f m/s^2 (h = 0.1 s), "
      "%.5f m/s^2 (h = 0.01 s); closed form sigma / sqrt(T T_a) = %.5f m/s^2\n",
      std::sqrt(coarse.mean_square.mean), std::sqrt(fine.mean_square.mean), std::sqrt(variance));
  std::printf(
      "[ measured ] second order: mean a_c = %.3g +- %.2g (h = 0.1 s), %.3g +- %.2g "
      "(h = 0.01 s); variance %.5g +- %.2g (h = 0.1 s), %.5g +- %.2g (h = 0.01 s)\n",
      coarse.mean.mean, coarse.mean.standard_error, fine.mean.mean, fine.mean.standard_error,
      coarse.mean_square.mean, coarse.mean_square.standard_error, fine.mean_square.mean,
      fine.mean_square.standard_error);
  std::printf("[ measured ] second order: z(h = 0.1 s vs 0.01 s) = %.2f (mean), %.2f (variance)\n",
              ZScore(coarse.mean, fine.mean), ZScore(coarse.mean_square, fine.mean_square));
  EXPECT_LT(std::abs(ZScore(coarse.mean, fine.mean)), kSigmas) << "mean of a_c";
  EXPECT_LT(std::abs(ZScore(coarse.mean_square, fine.mean_square)), kSigmas) << "variance of a_c";
  // Both against the closed forms: mean 0, variance sigma^2 / (T T_a).
  for (const AccelerationStatistics* s : {&coarse, &fine}) {
    EXPECT_NEAR(s->mean.mean, 0.0, kSigmas * s->mean.standard_error);
    EXPECT_NEAR(s->mean_square.mean, variance, kSigmas * s->mean_square.standard_error);
    // Sharp enough to see a 10 % change, let alone the first-order model's factor of 10.
    EXPECT_LT(kSigmas * s->mean_square.standard_error, 0.1 * variance);
  }
}

TEST(OceanCurrentAccelerationTest, FirstOrderAccelerationDependsOnTheGrid) {
  // The defect the second-order model removes, measured by the same procedure: the comparison
  // above fails for T_a = 0, so that test can fail.
  constexpr int kTrials = 300;
  const AccelerationStatistics coarse = MeasureAcceleration(SpeedOnly(0.1, 0.0), kTrials, 103);
  const AccelerationStatistics fine = MeasureAcceleration(SpeedOnly(0.01, 0.0), kTrials, 104);
  const OceanCurrentParameters p = SpeedOnly(0.1, 0.0);
  const double sigma = p.speed_sigma_mps, t = p.speed_time_constant_s;
  std::printf(
      "[ measured ] first order: RMS a_c = %.5f m/s^2 (h = 0.1 s), %.5f m/s^2 (h = "
      "0.01 s); sigma / sqrt(T h) = %.5f, %.5f m/s^2\n",
      std::sqrt(coarse.mean_square.mean), std::sqrt(fine.mean_square.mean),
      sigma / std::sqrt(t * 0.1), sigma / std::sqrt(t * 0.01));
  std::printf("[ measured ] first order: z(h = 0.1 s vs 0.01 s) = %.1f (variance)\n",
              ZScore(coarse.mean_square, fine.mean_square));
  EXPECT_GT(std::abs(ZScore(coarse.mean_square, fine.mean_square)), kSigmas);
  EXPECT_GT(fine.mean_square.mean / coarse.mean_square.mean, 5.0);  // about 10 in theory
}

// --- a_c = d(v_c)/dt.

TEST(OceanCurrentAccelerationTest, AccelerationIsTheDerivativeOfVelocity) {
  const OceanCurrentParameters p = AllVarying();
  const OceanCurrent current(p, 30.0, RandomStream(4, 0, RandomPurpose::kOceanCurrent));
  RandomStream times(4, 1, RandomPurpose::kTuning);
  double largest = 0.0;
  for (int i = 0; i < 500; ++i) {
    // Inside an interval, at least 2 ms from its nodes: there the spline is one cubic and the
    // fourth-order central difference (step eps^(1/5)) is exact up to rounding, about 1e-12 of
    // |v| / step; across a node the second derivative of a C1 spline jumps, which no stencil
    // resolves, and the continuity check below covers the nodes.
    const int interval = static_cast<int>(300 * times.NextUniform());
    const double t = (interval + 0.02 + 0.96 * times.NextUniform()) * p.grid_step_s;
    const double d = 7.4e-4;
    const Vector3 derivative =
        (8.0 * (current.Sample(t + d).velocity_E - current.Sample(t - d).velocity_E) -
         (current.Sample(t + 2 * d).velocity_E - current.Sample(t - 2 * d).velocity_E)) /
        (12.0 * d);
    const Vector3 a = current.Sample(t).acceleration_E;
    largest = std::max(largest, a.norm());
    EXPECT_LT((derivative - a).norm(), 1e-9 * (1.0 + a.norm())) << "t = " << t;
  }
  ASSERT_GT(largest, 0.02);  // the check is not vacuous
  // Across every node inside [0, duration], v and a are continuous (C1).
  const double delta = 1e-9;
  for (int k = 3; k < current.num_nodes() - 3; ++k) {
    const double t = current.first_node_time_s() + k * p.grid_step_s;
    const CurrentSample left = current.Sample(t - delta), right = current.Sample(t + delta);
    EXPECT_LT((left.velocity_E - right.velocity_E).norm(), 1e-8) << "node " << k;
    EXPECT_LT((left.acceleration_E - right.acceleration_E).norm(), 1e-6) << "node " << k;
  }
}

TEST(OceanCurrentAccelerationTest, NodeSlopesAreTheChainRuleOfTheStates) {
  // d/dt v(V(t), beta(t), alpha(t)) at a node, by a central difference along the states' own
  // rates, against the slopes the spline uses: the chain rule checked independently of its
  // formula. Error of the difference: eps_d^2 |v'''| / 6, about 1e-11 here.
  const OceanCurrentParameters p = AllVarying();
  const OceanCurrent current(p, 20.0, RandomStream(8, 0, RandomPurpose::kOceanCurrent));
  const double eps_d = 1e-5;  // [s]
  for (int k = 0; k < current.num_nodes(); ++k) {
    const double v = current.node_speed_mps()[k], vd = current.node_speed_rate_mps2()[k];
    const double b = current.node_direction_rad()[k], bd = current.node_direction_rate_radps()[k];
    const double al = current.node_vertical_angle_rad()[k];
    const double ald = current.node_vertical_angle_rate_radps()[k];
    const Vector3 difference =
        (CurrentVelocityFromSpeedAndAngles(v + eps_d * vd, b + eps_d * bd, al + eps_d * ald) -
         CurrentVelocityFromSpeedAndAngles(v - eps_d * vd, b - eps_d * bd, al - eps_d * ald)) /
        (2.0 * eps_d);
    EXPECT_LT((difference - current.node_acceleration_E()[k]).norm(), 1e-10) << "node " << k;
    // The spline passes through the node with that slope (the first and last nodes are where
    // the hold with zero acceleration begins).
    const double t = current.first_node_time_s() + k * p.grid_step_s;
    if (k > 0 && k < current.num_nodes() - 1) {
      EXPECT_LT((current.Sample(t).acceleration_E - current.node_acceleration_E()[k]).norm(), 1e-13)
          << "node " << k;
    }
  }
}

TEST(OceanCurrentAccelerationTest, ClampedSpeedHasZeroRate) {
  OceanCurrentParameters p = SpeedOnly(0.1, 1.0);
  p.mean_speed_mps = 0.05;
  p.speed_sigma_mps = 0.2;  // often negative, often above the bound
  p.speed_time_constant_s = 5.0;
  p.max_speed_mps = 0.2;
  const OceanCurrent current(p, 2000.0, RandomStream(6, 0, RandomPurpose::kOceanCurrent));
  const Vector3 u =
      CurrentVelocityFromSpeedAndAngles(1.0, p.mean_direction_rad, p.mean_vertical_angle_rad);
  int low = 0, high = 0;
  for (int k = 0; k < current.num_nodes(); ++k) {
    const double v = current.node_speed_mps()[k];
    const Vector3& a = current.node_acceleration_E()[k];
    if (v < 0.0 || v > p.max_speed_mps) {
      low += v < 0.0;
      high += v > p.max_speed_mps;
      EXPECT_EQ(a, Vector3::Zero()) << "node " << k;
    } else {
      // u is a unit vector to rounding: a.u = V_dot to a few ulp.
      EXPECT_NEAR(a.dot(u), current.node_speed_rate_mps2()[k], 1e-15) << "node " << k;
    }
  }
  EXPECT_GT(low, 100);
  EXPECT_GT(high, 100);
}

// --- Streams and allocation.

TEST(OceanCurrentAccelerationTest, SameKeyGivesTheSameCurrent) {
  const OceanCurrentParameters p = AllVarying();
  const OceanCurrent a(p, 50.0, RandomStream(5, 2, RandomPurpose::kOceanCurrent));
  const OceanCurrent b(p, 50.0, RandomStream(5, 2, RandomPurpose::kOceanCurrent));
  const OceanCurrent shorter(p, 20.0, RandomStream(5, 2, RandomPurpose::kOceanCurrent));
  EXPECT_EQ(a.node_speed_mps(), b.node_speed_mps());
  EXPECT_EQ(a.node_acceleration_E(), b.node_acceleration_E());
  for (double t : {0.0, 3.3, 12.34, 19.9}) {
    EXPECT_EQ(shorter.Sample(t).velocity_E, a.Sample(t).velocity_E) << t;
    EXPECT_EQ(shorter.Sample(t).acceleration_E, a.Sample(t).acceleration_E) << t;
  }
}

TEST(OceanCurrentAccelerationTest, FirstNodeUsesTwoDrawsPerProcess) {
  // Node 0 of the speed is mu + sigma w1 with w1 the stream's first normal; its rate is
  // sigma sqrt(a b) w2 with w2 the second (the documented draw order).
  const OceanCurrentParameters p = AllVarying();
  RandomStream stream(9, 4, RandomPurpose::kOceanCurrent);
  const OceanCurrent current(p, 1.0, stream);
  const double w1 = stream.NextNormal(), w2 = stream.NextNormal();
  const double a = 1.0 / p.speed_time_constant_s, b = 1.0 / p.acceleration_time_constant_s;
  EXPECT_EQ(current.node_speed_mps()[0], p.mean_speed_mps + p.speed_sigma_mps * w1);
  EXPECT_NEAR(current.node_speed_rate_mps2()[0], p.speed_sigma_mps * std::sqrt(a * b) * w2, 1e-17);
  const double w3 = stream.NextNormal();
  EXPECT_EQ(current.node_direction_rad()[0], p.mean_direction_rad + p.direction_sigma_rad * w3);
}

TEST(OceanCurrentAccelerationTest, SampleAllocatesNothing) {
  const OceanCurrent current(AllVarying(), 100.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  double sink = 0.0;
  testing::NoAllocationScope scope;
  for (double t = -5.0; t < 105.0; t += 0.01) sink += current.Sample(t).acceleration_E.x();
  EXPECT_EQ(scope.Allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

// --- The first-order model is unchanged.

TEST(OceanCurrentAccelerationTest, FirstOrderDrawsWhatItAlwaysDrew) {
  // Values printed by the library of commit fc693df, before acceleration_time_constant_s
  // existed, as exact hexadecimal doubles.
  OceanCurrentParameters p = AllVarying();
  p.acceleration_time_constant_s = 0.0;
  const OceanCurrent current(p, 20.0, RandomStream(2026, 13, RandomPurpose::kOceanCurrent));
  ASSERT_EQ(current.num_nodes(), 205);
  EXPECT_TRUE(current.node_speed_rate_mps2().empty());
  EXPECT_EQ(current.node_speed_mps()[0], 0x1.935e168aeaebbp-2);
  EXPECT_EQ(current.node_direction_rad()[0], 0x1.527f2436b78e4p-1);
  EXPECT_EQ(current.node_vertical_angle_rad()[0], -0x1.099cb5abee513p-4);
  EXPECT_EQ(current.node_speed_mps()[7], 0x1.3edff265161d8p-2);
  EXPECT_EQ(current.node_direction_rad()[7], 0x1.2b124d5ec003fp-1);
  EXPECT_EQ(current.node_vertical_angle_rad()[7], -0x1.4a9eabb741b47p-5);
  EXPECT_EQ(current.node_speed_mps()[150], 0x1.031fb98f8ddbbp-1);
  EXPECT_EQ(current.node_direction_rad()[150], 0x1.9b44c7fd6cdfp-1);
  EXPECT_EQ(current.node_vertical_angle_rad()[150], -0x1.4ac1b768c2e2dp-4);
  const CurrentSample s = current.Sample(3.14159);
  EXPECT_EQ(s.velocity_E,
            Vector3(0x1.18294448e873cp-2, 0x1.2e072d3842a67p-2, -0x1.3267c2ac88e72p-6));
  EXPECT_EQ(s.acceleration_E,
            Vector3(-0x1.14fdb1f35f79dp-4, 0x1.29e98b9183b5ap-2, -0x1.ca4a011ce2a04p-10));
}

// --- The parameter.

std::string ParseError(const std::string& text) {
  return InputErrorMessage(
      [&] { ParseOceanCurrentParameters(nlohmann::json::parse(text), "study.json", "/current"); },
      "no error");
}

TEST(OceanCurrentAccelerationParametersTest, RejectsBadInputNamingTheKey) {
  const std::pair<const char*, const char*> kCases[] = {
      {R"({"acceleration_time_constant_s": -1})",
       "study.json: /current/acceleration_time_constant_s: -1: expected a finite number >= 0 "
       "[s]"},
      {R"({"acceleration_time_constant_s": "slow"})",
       "study.json: /current/acceleration_time_constant_s: \"slow\": expected a finite number "
       ">= 0 [s]"},
      {R"({"acceleration_time_constant_s": 0.5})",
       "study.json: /current/grid_step_s: 0.1: expected a finite number in (0, 0.05] [s], at "
       "most acceleration_time_constant_s / 10 with acceleration_time_constant_s = 0.5 s"},
      {R"({"acceleration_time_constant_s": 2, "grid_step_s": 0.25})",
       "study.json: /current/grid_step_s: 0.25: expected a finite number in (0, 0.2] [s], at "
       "most acceleration_time_constant_s / 10 with acceleration_time_constant_s = 2 s"},
      // The process's own time constant bounds the step too, in the second-order model only.
      {R"({"acceleration_time_constant_s": 2, "speed_time_constant_s": 0.5})",
       "study.json: /current/grid_step_s: 0.1: expected a finite number in (0, 0.05] [s], at "
       "most speed_time_constant_s / 10 with speed_time_constant_s = 0.5 s "
       "(acceleration_time_constant_s = 2 s > 0)"},
      {R"({"speed_time_constant_s": 0.5})", "no error"},
  };
  for (const auto& [input, message] : kCases) EXPECT_EQ(ParseError(input), message) << input;
  // A near miss of the new key is corrected.
  const std::string near_miss = ParseError(R"({"acceleration_time_constant": 2})");
  EXPECT_NE(near_miss.find("study.json: /current/acceleration_time_constant: 2: expected one of "
                           "the keys: "),
            std::string::npos)
      << near_miss;
  EXPECT_NE(near_miss.find("; did you mean \"acceleration_time_constant_s\"?"), std::string::npos)
      << near_miss;
}

TEST(OceanCurrentAccelerationParametersTest, RejectsNonFiniteValuesBuiltInCode) {
  for (double bad : {std::numeric_limits<double>::infinity(), std::nan(""), -0.5}) {
    OceanCurrentParameters p = AllVarying();
    p.acceleration_time_constant_s = bad;
    try {
      OceanCurrent(p, 1.0, RandomStream(1, 0, {}));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "ocean current: /acceleration_time_constant_s: " + FormatNumber(bad) +
                    ": expected a finite number >= 0 [s]");
    }
  }
}

TEST(OceanCurrentAccelerationParametersTest, GridRuleIsInclusive) {
  OceanCurrentParameters p = AllVarying();
  p.acceleration_time_constant_s = 1.0;
  p.grid_step_s = 0.1;  // exactly T_a / 10
  EXPECT_NO_THROW(ValidateOceanCurrentParameters(p, "x", ""));
  p.grid_step_s = std::nextafter(0.1, 1.0);
  EXPECT_THROW(ValidateOceanCurrentParameters(p, "x", ""), InputError);
  p.grid_step_s = 0.1;
  p.vertical_angle_time_constant_s = 0.999;  // a process faster than 10 steps
  EXPECT_THROW(ValidateOceanCurrentParameters(p, "x", ""), InputError);
  p.acceleration_time_constant_s = 0.0;  // no rule for the first-order model
  p.grid_step_s = 5.0;
  EXPECT_NO_THROW(ValidateOceanCurrentParameters(p, "x", ""));
}

TEST(OceanCurrentAccelerationParametersTest, JsonRoundTripsAndDefaultsOmitTheKey) {
  const OceanCurrentParameters p = AllVarying();
  const nlohmann::json j = p;
  EXPECT_EQ(j.at("acceleration_time_constant_s"), 2.0);
  EXPECT_EQ(j.get<OceanCurrentParameters>(), p);
  // T_a = 0 writes no key, so that first-order tables echo as before; it reads back as 0.
  const nlohmann::json defaults = OceanCurrentParameters{};
  EXPECT_FALSE(defaults.contains("acceleration_time_constant_s"));
  EXPECT_EQ(defaults.get<OceanCurrentParameters>(), OceanCurrentParameters{});
  const auto read =
      nlohmann::json::parse(R"({"acceleration_time_constant_s": 3})").get<OceanCurrentParameters>();
  EXPECT_EQ(read.acceleration_time_constant_s, 3.0);
}

}  // namespace
}  // namespace ocean_current_acceleration_test
}  // namespace uvms
