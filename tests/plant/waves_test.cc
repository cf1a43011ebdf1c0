// Irregular waves (plant/waves.h): the spectrum a long record shows against JONSWAP, the Airy
// kinematics against their closed forms and against the equations they must satisfy (continuity,
// irrotationality, the linearised surface conditions), reproducibility, and the input errors.
// docs/waves.md quotes the numbers these tests print.

#include "plant/waves.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace waves_test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGravity = 9.81;  // [m/s^2]

WaveParameters Enabled() {
  WaveParameters p;
  p.enabled = true;
  return p;
}

WaveField MakeField(const WaveParameters& p, std::uint64_t trial = 0, std::uint64_t seed = 2026) {
  return WaveField(p, kGravity, RandomStream(seed, trial, RandomPurpose::kWaves));
}

// Composite Simpson of f on [a, b] with n (even) intervals.
template <typename F>
double Simpson(const F& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

// m0 of the JONSWAP spectrum on [lo, hi] [m^2].
double JonswapMoment0(double hs, double tp, double gamma, double lo, double hi) {
  return Simpson([&](double w) { return JonswapSpectrum(w, hs, tp, gamma); }, lo, hi, 2000000);
}

// In-place radix-2 FFT, X_k = sum_n x_n exp(-2 pi i k n / N); N a power of 2.
void Fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * kPi / static_cast<double>(len);
    for (std::size_t start = 0; start < n; start += len) {
      for (std::size_t m = 0; m < len / 2; ++m) {
        const std::complex<double> w = std::polar(1.0, angle * static_cast<double>(m));
        const std::complex<double> u = x[start + m], v = w * x[start + m + len / 2];
        x[start + m] = u + v;
        x[start + m + len / 2] = u - v;
      }
    }
  }
}

// A record of eta at one point and its one-sided periodogram S(omega_k) [m^2 s/rad] at
// omega_k = k domega, k = 0 .. N/2, normalised so that sum S domega is the record's variance.
struct Record {
  std::vector<double> eta;
  double dt = 0.0, domega = 0.0, mean = 0.0, variance = 0.0;
  std::vector<double> periodogram;
};

Record RecordAt(const WaveField& field, double x, double y, int log2_samples, double dt) {
  Record r;
  const std::size_t n = std::size_t{1} << log2_samples;
  r.dt = dt;
  r.eta.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.eta[i] = field.Elevation(i * dt, x, y);
  for (double e : r.eta) r.mean += e;
  r.mean /= n;
  for (double e : r.eta) r.variance += (e - r.mean) * (e - r.mean);
  r.variance /= n;
  // A Hann window keeps each line's energy within a few DFT bins of it (the rectangular
  // window's sidelobes carry a line's energy across band edges); sum w^2 / n restores the scale.
  std::vector<std::complex<double>> spectrum(n);
  double window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * kPi * double(i) / double(n));
    spectrum[i] = w * (r.eta[i] - r.mean);
    window_power += w * w / double(n);
  }
  Fft(spectrum);
  r.domega = 2.0 * kPi / (n * dt);
  r.periodogram.resize(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const double weight = (k == 0 || k == n / 2) ? 1.0 : 2.0;
    r.periodogram[k] = weight * std::norm(spectrum[k]) / (double(n) * n * r.domega * window_power);
  }
  return r;
}

// The frequency of the highest point of the periodogram averaged over a moving window of
// `width` [rad/s].
double SmoothedPeak(const Record& r, double width) {
  const int half = static_cast<int>(std::lround(0.5 * width / r.domega));
  const int n = static_cast<int>(r.periodogram.size());
  double best = -1.0, best_omega = 0.0;
  double window = 0.0;
  for (int k = 0; k < 2 * half + 1 && k < n; ++k) window += r.periodogram[k];
  for (int centre = half + 1; centre + half < n; ++centre) {
    window += r.periodogram[centre + half] - r.periodogram[centre - half - 1];
    if (window > best) {
      best = window;
      best_omega = centre * r.domega;
    }
  }
  return best_omega;
}

// The standard deviation of sum_b dw S_J(w_b) with w_b uniform in each of `bins` bins of width dw
// from lo: the sampling error of the random frequencies in a band [m^2]. The field draws from the
// central 80 % of each bin, which scatters less; this is an upper bound.
double StratifiedStd(const WaveParameters& p, double lo, double dw, int bins) {
  double variance = 0.0;
  for (int b = 0; b < bins; ++b) {
    constexpr int kPoints = 200;
    double m1 = 0.0, m2 = 0.0;
    for (int i = 0; i < kPoints; ++i) {
      const double w = lo + (b + (i + 0.5) / kPoints) * dw;
      const double e =
          JonswapSpectrum(w, p.significant_height_m, p.peak_period_s, p.peak_enhancement) * dw;
      m1 += e / kPoints;
      m2 += e * e / kPoints;
    }
    variance += m2 - m1 * m1;
  }
  return std::sqrt(variance);
}

// The record's energy in [lo, hi) [m^2].
double BandEnergy(const Record& r, double lo, double hi) {
  double sum = 0.0;
  for (std::size_t k = 0; k < r.periodogram.size(); ++k) {
    const double w = k * r.domega;
    if (w >= lo && w < hi) sum += r.periodogram[k] * r.domega;
  }
  return sum;
}

Vector3 VelocityAt(const WaveField& f, double t, const Vector3& p) {
  Vector3 v = Vector3::Zero(), a = Vector3::Zero();
  f.AddAt(t, p, &v, &a);
  return v;
}
Vector3 AccelerationAt(const WaveField& f, double t, const Vector3& p) {
  Vector3 v = Vector3::Zero(), a = Vector3::Zero();
  f.AddAt(t, p, &v, &a);
  return a;
}

// Scales of the field: sum a w [m/s], sum a w^2 [m/s^2], sum a w k [1/s].
struct Scales {
  double velocity = 0.0, acceleration = 0.0, gradient = 0.0;
};
Scales ScalesOf(const WaveField& f) {
  Scales s;
  for (const auto& c : f.components()) {
    s.velocity += c.amplitude * c.omega;
    s.acceleration += c.amplitude * c.omega * c.omega;
    s.gradient += c.amplitude * c.omega * c.k;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// The spectrum and the spreading function.

TEST(JonswapSpectrumTest, PeakValueIsTheClosedForm) {
  // At omega_p the peak factor is gamma and S_PM = 5/16 H_s^2 / omega_p e^-5/4.
  for (double gamma : {1.0, 2.0, 3.3, 7.0}) {
    const double hs = 1.7, tp = 8.0, wp = 2.0 * kPi / tp;
    const double expected =
        (1.0 - 0.287 * std::log(gamma)) * gamma * 5.0 / 16.0 * hs * hs / wp * std::exp(-1.25);
    EXPECT_NEAR(JonswapSpectrum(wp, hs, tp, gamma), expected, 1e-14 * expected) << gamma;
    EXPECT_GT(JonswapSpectrum(wp, hs, tp, gamma), JonswapSpectrum(wp * (1 - 1e-3), hs, tp, gamma));
    EXPECT_GT(JonswapSpectrum(wp, hs, tp, gamma), JonswapSpectrum(wp * (1 + 1e-3), hs, tp, gamma));
  }
  EXPECT_EQ(JonswapSpectrum(0.0, 1.0, 6.0, 3.3), 0.0);
  EXPECT_EQ(JonswapSpectrum(-1.0, 1.0, 6.0, 3.3), 0.0);
}

TEST(JonswapSpectrumTest, ZerothMomentAgainstSignificantHeight) {
  // Pierson-Moskowitz (gamma = 1) integrates to H_s^2 / 16 exactly; with gamma > 1 DNV's
  // A_gamma leaves a residual, pinned here (independently computed with numpy.trapz on 4e6
  // points: +1.2074e-3 at 3.3, -8.806e-3 at 7).
  const double hs = 1.0, tp = 6.0, wp = 2.0 * kPi / tp;
  const auto residual = [&](double gamma) {
    return 4.0 * std::sqrt(JonswapMoment0(hs, tp, gamma, 0.05 * wp, 200.0 * wp)) / hs - 1.0;
  };
  const double r1 = residual(1.0), r33 = residual(3.3), r7 = residual(7.0);
  std::printf("4 sqrt(m0) / H_s - 1: gamma 1: %.3e, 3.3: %.4e, 7: %.4e\n", r1, r33, r7);
  EXPECT_NEAR(r1, 0.0, 1e-9);
  EXPECT_NEAR(r33, 1.2074e-3, 1e-6);
  EXPECT_NEAR(r7, -8.806e-3, 1e-6);
}

TEST(CosTwoSSpreadingTest, IntegratesToOneAndPeaksAtTheMeanDirection) {
  for (double s : {0.0, 0.5, 1.0, 2.0, 10.0, 75.0, 500.0}) {
    const double integral =
        Simpson([&](double x) { return CosTwoSSpreading(x, s); }, -kPi, kPi, 200000);
    EXPECT_NEAR(integral, 1.0, 1e-9) << "s = " << s;
    EXPECT_NEAR(CosTwoSSpreading(0.0, s),
                std::exp(std::lgamma(s + 1.0) - std::lgamma(s + 0.5)) / (2.0 * std::sqrt(kPi)),
                1e-14 * CosTwoSSpreading(0.0, s));
    EXPECT_GE(CosTwoSSpreading(0.0, s), CosTwoSSpreading(0.3, s));
    EXPECT_EQ(CosTwoSSpreading(0.3, s), CosTwoSSpreading(-0.3, s));
    EXPECT_EQ(CosTwoSSpreading(3.2, s), 0.0);
  }
  // s = 0 is the uniform spreading 1 / (2 pi).
  EXPECT_NEAR(CosTwoSSpreading(2.0, 0.0), 1.0 / (2.0 * kPi), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// The record against JONSWAP.

// 2^15 samples at 0.5 s (4.6 h) at one point: H_s = 4 std(eta) of the record, T_p from the
// periodogram smoothed over one component bin. Four trials of the default 32 x 5 sea.
TEST(WaveFieldTest, RecordMatchesJonswapAtTheDefaults) {
  const WaveParameters p = Enabled();
  const double wp = 2.0 * kPi / p.peak_period_s;
  for (std::uint64_t trial = 0; trial < 4; ++trial) {
    const WaveField field = MakeField(p, trial);
    ASSERT_EQ(field.num_components(), 160);
    const Record r = RecordAt(field, 12.0, -7.0, 15, 0.5);
    const double hs = 4.0 * std::sqrt(r.variance);
    const double dw = field.frequency_bin_width();
    const double peak = SmoothedPeak(r, dw);
    std::printf(
        "trial %d: H_s %.5f m (%.3f %%), omega_peak %.4f rad/s vs omega_p %.4f (%.3f bins), "
        "T_p %.3f s, height scale %.4f\n",
        int(trial), hs, 100.0 * (hs / p.significant_height_m - 1.0), peak, wp, (peak - wp) / dw,
        2.0 * kPi / peak, field.height_scale());
    EXPECT_NEAR(hs, p.significant_height_m, 0.02 * p.significant_height_m) << trial;
    EXPECT_NEAR(peak, wp, dw) << trial;
    EXPECT_NEAR(r.mean, 0.0, 0.01 * p.significant_height_m) << trial;
  }
}

// A fine long-crested sea (256 x 1) in finite depth, 2^16 samples at 0.4 s (7.3 h): the record's
// energy in five bands, divided by the height scale squared, against the integral of JONSWAP over
// the band, within 4 standard errors of the random frequencies' sampling (StratifiedStd); the
// scale itself near 1. The shape, not only the total, is JONSWAP's. (Over 30 trials the largest
// error was 2.1 standard errors.)
TEST(WaveFieldTest, RecordHasTheJonswapShape) {
  WaveParameters p = Enabled();
  p.num_frequencies = 256;
  p.num_directions = 1;
  p.water_depth_m = 15.0;
  p.peak_enhancement = 5.0;
  const double wp = 2.0 * kPi / p.peak_period_s;
  const WaveField field = MakeField(p, 3);
  const Record r = RecordAt(field, 0.0, 0.0, 16, 0.4);
  const double scale2 = field.height_scale() * field.height_scale();
  EXPECT_NEAR(field.height_scale(), 1.0, 0.02);
  // Band edges on component-bin edges (near 0.9, 1.0, 1.1, 1.5 omega_p): a band then holds whole
  // bins, whose energies are unbiased samples of the integral over them.
  const double omega_min = p.min_frequency_factor * wp, dw = field.frequency_bin_width();
  const int edges[] = {0, 29, 37, 44, 73, 256};
  for (int b = 0; b + 1 < 6; ++b) {
    const double lo = omega_min + edges[b] * dw, hi = omega_min + edges[b + 1] * dw;
    const double measured = BandEnergy(r, lo, hi) / scale2;
    const double expected =
        JonswapMoment0(p.significant_height_m, p.peak_period_s, p.peak_enhancement, lo, hi);
    const double standard_error = StratifiedStd(p, lo, dw, edges[b + 1] - edges[b]);
    std::printf(
        "band [%.3f, %.3f] omega_p: record / c^2 %.5e m^2, JONSWAP %.5e m^2 (%+.2f %%, %+.2f "
        "standard errors)\n",
        lo / wp, hi / wp, measured, expected, 100.0 * (measured / expected - 1.0),
        (measured - expected) / standard_error);
    EXPECT_NEAR(measured, expected, 4.0 * standard_error) << "band " << b;
  }
  const double hs = 4.0 * std::sqrt(r.variance);
  EXPECT_NEAR(hs, p.significant_height_m, 0.02 * p.significant_height_m);
  EXPECT_NEAR(SmoothedPeak(r, 4.0 * field.frequency_bin_width()), wp,
              field.frequency_bin_width() * 4.0);
}

// ---------------------------------------------------------------------------------------------
// Kinematics of one component.

WaveParameters SingleComponent(double direction, double depth) {
  WaveParameters p = Enabled();
  p.num_frequencies = 1;
  p.num_directions = 1;
  p.mean_direction_rad = direction;
  p.water_depth_m = depth;
  p.significant_height_m = 0.8;
  return p;
}

TEST(WaveFieldTest, SingleComponentDecaysAsExpMinusKzInDeepWater) {
  const WaveField field = MakeField(SingleComponent(0.4, 0.0));
  ASSERT_EQ(field.num_components(), 1);
  const auto& c = field.components()[0];
  EXPECT_EQ(c.k, c.omega * c.omega / kGravity);
  EXPECT_NEAR(c.amplitude, 0.25 * 0.8 * std::sqrt(2.0), 1e-15);  // H_s = 4 sqrt(a^2 / 2)
  for (double t : {0.0, 1.3, 17.9}) {
    const Vector3 surface_v = VelocityAt(field, t, Vector3(3.0, -2.0, 0.0));
    const Vector3 surface_a = AccelerationAt(field, t, Vector3(3.0, -2.0, 0.0));
    // The closed form at the surface.
    const double chi =
        c.k * (3.0 * std::cos(c.direction) - 2.0 * std::sin(c.direction)) - c.omega * t + c.phase;
    const double aw = c.amplitude * c.omega;
    EXPECT_NEAR(surface_v.x(), aw * std::cos(chi) * std::cos(0.4), 1e-13);
    EXPECT_NEAR(surface_v.y(), aw * std::cos(chi) * std::sin(0.4), 1e-13);
    EXPECT_NEAR(surface_v.z(), -aw * std::sin(chi), 1e-13);
    EXPECT_NEAR(surface_a.z(), aw * c.omega * std::cos(chi), 1e-13);
    for (double z : {0.5, 2.0, 7.3, 30.0}) {
      const Vector3 v = VelocityAt(field, t, Vector3(3.0, -2.0, z));
      const Vector3 a = AccelerationAt(field, t, Vector3(3.0, -2.0, z));
      const double decay = std::exp(-c.k * z);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(v[i] / surface_v[i], decay, 1e-12 * decay) << "z " << z << " axis " << i;
        EXPECT_NEAR(a[i] / surface_a[i], decay, 1e-12 * decay) << "z " << z << " axis " << i;
      }
    }
    // Above the mean surface: the surface values (no stretching).
    EXPECT_EQ(VelocityAt(field, t, Vector3(3.0, -2.0, -0.3)), surface_v);
  }
}

TEST(WaveFieldTest, SingleComponentFollowsTheCoshAndSinhRatiosInFiniteDepth) {
  for (double d : {2.0, 6.0, 40.0}) {
    const WaveField field = MakeField(SingleComponent(-1.1, d), 5);
    const auto& c = field.components()[0];
    EXPECT_NEAR(c.omega * c.omega, kGravity * c.k * std::tanh(c.k * d), 1e-14 * c.omega * c.omega);
    const double t = 4.2;
    const Vector3 p0(1.0, 2.0, 0.0);
    const Vector3 v0 = VelocityAt(field, t, p0), a0 = AccelerationAt(field, t, p0);
    // At the surface, horizontal: a w / tanh(k d); vertical: a w.
    const double chi =
        c.k * (std::cos(c.direction) + 2.0 * std::sin(c.direction)) - c.omega * t + c.phase;
    const double aw = c.amplitude * c.omega;
    EXPECT_NEAR(v0.x(), aw / std::tanh(c.k * d) * std::cos(chi) * std::cos(-1.1), 1e-13);
    EXPECT_NEAR(v0.z(), -aw * std::sin(chi), 1e-13);
    for (double z : {0.1 * d, 0.5 * d, 0.9 * d}) {
      const Vector3 p(1.0, 2.0, z);
      const Vector3 v = VelocityAt(field, t, p), a = AccelerationAt(field, t, p);
      const double horizontal = std::cosh(c.k * (d - z)) / std::cosh(c.k * d);
      const double vertical = std::sinh(c.k * (d - z)) / std::sinh(c.k * d);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(v[i] / v0[i], horizontal, 1e-12 * horizontal) << d << " " << z;
        EXPECT_NEAR(a[i] / a0[i], horizontal, 1e-12 * horizontal) << d << " " << z;
      }
      EXPECT_NEAR(v.z() / v0.z(), vertical, 1e-12 * vertical) << d << " " << z;
      EXPECT_NEAR(a.z() / a0.z(), vertical, 1e-12 * vertical) << d << " " << z;
    }
    // At the seabed the flow is horizontal; below it, held.
    const Vector3 bed = VelocityAt(field, t, Vector3(1.0, 2.0, d));
    EXPECT_EQ(bed.z(), 0.0);
    EXPECT_EQ(VelocityAt(field, t, Vector3(1.0, 2.0, d + 3.0)), bed);
  }
}

TEST(WaveNumberTest, SolvesTheDispersionRelation) {
  for (double omega : {0.05, 0.3, 1.0, 2.5, 8.0}) {
    EXPECT_EQ(WaveNumber(omega, kGravity, 0.0), omega * omega / kGravity);
    for (double d : {0.1, 1.0, 3.0, 10.0, 100.0, 1e4}) {
      const double k = WaveNumber(omega, kGravity, d);
      EXPECT_NEAR(kGravity * k * std::tanh(k * d), omega * omega, 1e-14 * omega * omega)
          << omega << " " << d;
      EXPECT_GE(k, omega * omega / kGravity);  // shallower water, shorter waves
    }
  }
}

TEST(WaveFieldTest, WavesTravelTowardsTheMeanDirection) {
  const double theta = 0.7;
  const WaveField field = MakeField(SingleComponent(theta, 0.0), 2);
  const auto& c = field.components()[0];
  const double celerity = c.omega / c.k;
  for (double tau : {0.5, 3.0}) {
    const double x = 1.0 + celerity * tau * std::cos(theta);
    const double y = -4.0 + celerity * tau * std::sin(theta);
    EXPECT_NEAR(field.Elevation(10.0 + tau, x, y), field.Elevation(10.0, 1.0, -4.0), 1e-12);
    // Along the crest (perpendicular to theta) nothing changes.
    EXPECT_NEAR(field.Elevation(10.0, 1.0 - 5.0 * std::sin(theta), -4.0 + 5.0 * std::cos(theta)),
                field.Elevation(10.0, 1.0, -4.0), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// The irregular field against the equations it must satisfy. Central differences with step h
// have truncation error h^2/6 times the third derivative, < 1e-8 of the field's scale at the
// steps below (k_max = 1.8 rad/m, w_max = 4.2 rad/s); the tolerances are 1e-7 of the scale.

struct FieldCase {
  const char* name;
  double depth;
};

class WaveFieldEquationsTest : public ::testing::TestWithParam<FieldCase> {
 protected:
  WaveField Field() const {
    WaveParameters p = Enabled();
    p.water_depth_m = GetParam().depth;
    p.mean_direction_rad = 0.9;
    return MakeField(p, 11);
  }
};

TEST_P(WaveFieldEquationsTest, AccelerationIsTheTimeDerivativeOfVelocity) {
  const WaveField field = Field();
  const Scales s = ScalesOf(field);
  const double h = 1e-4;  // [s]
  for (double t : {0.0, 7.7, 93.1}) {
    for (const Vector3& p : {Vector3(0, 0, 0), Vector3(4, -3, 1.5), Vector3(-20, 8, 3.9)}) {
      const Vector3 fd = (VelocityAt(field, t + h, p) - VelocityAt(field, t - h, p)) / (2 * h);
      const Vector3 a = AccelerationAt(field, t, p);
      EXPECT_LT((fd - a).norm(), 1e-7 * s.acceleration) << "t " << t << " p " << p.transpose();
      EXPECT_GT(a.norm(), 1e3 * 1e-7 * s.acceleration);  // the check is not vacuous
    }
  }
}

TEST_P(WaveFieldEquationsTest, VelocityIsDivergenceFreeAndIrrotational) {
  const WaveField field = Field();
  const Scales s = ScalesOf(field);
  const double h = 1e-4;  // [m]
  for (double t : {2.0, 51.3}) {
    for (const Vector3& p : {Vector3(0.3, 0.2, 0.8), Vector3(5, -9, 2.5), Vector3(-1, 3, 4.0)}) {
      Eigen::Matrix3d grad;  // grad(i, j) = d u_i / d x_j
      for (int j = 0; j < 3; ++j) {
        const Vector3 e = Vector3::Unit(j) * h;
        grad.col(j) = (VelocityAt(field, t, p + e) - VelocityAt(field, t, p - e)) / (2 * h);
      }
      const double tolerance = 1e-7 * s.gradient;
      EXPECT_LT(std::abs(grad.trace()), tolerance) << "div at " << p.transpose();
      EXPECT_LT((grad - grad.transpose()).norm(), tolerance) << "curl at " << p.transpose();
      EXPECT_GT(grad.norm(), 1e3 * tolerance);
    }
  }
}

// The linearised free-surface conditions at z = 0 (DNV-RP-C205 sec. 3.2.2): kinematic,
// d(eta)/dt = -w_D (up is -z); dynamic (zero pressure), du/dt = -g grad(eta).
TEST_P(WaveFieldEquationsTest, SatisfiesTheLinearisedSurfaceConditions) {
  const WaveField field = Field();
  const Scales s = ScalesOf(field);
  const double h = 1e-4;  // [s, m]
  for (double t : {0.0, 33.3}) {
    for (const Vector3& p : {Vector3(0, 0, 0), Vector3(7, -2, 0)}) {
      const double deta_dt =
          (field.Elevation(t + h, p.x(), p.y()) - field.Elevation(t - h, p.x(), p.y())) / (2 * h);
      const double deta_dx =
          (field.Elevation(t, p.x() + h, p.y()) - field.Elevation(t, p.x() - h, p.y())) / (2 * h);
      const double deta_dy =
          (field.Elevation(t, p.x(), p.y() + h) - field.Elevation(t, p.x(), p.y() - h)) / (2 * h);
      const Vector3 v = VelocityAt(field, t, p), a = AccelerationAt(field, t, p);
      EXPECT_LT(std::abs(deta_dt + v.z()), 1e-7 * s.velocity);
      EXPECT_LT(std::abs(a.x() + kGravity * deta_dx), 1e-7 * s.acceleration);
      EXPECT_LT(std::abs(a.y() + kGravity * deta_dy), 1e-7 * s.acceleration);
      EXPECT_GT(std::abs(deta_dt), 1e3 * 1e-7 * s.velocity);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Depths, WaveFieldEquationsTest,
                         ::testing::Values(FieldCase{"deep", 0.0}, FieldCase{"depth_8m", 8.0},
                                           FieldCase{"depth_60m", 60.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// Reproducibility, the disabled field, allocation, cost.

TEST(WaveFieldTest, SameSeedGivesABitwiseIdenticalField) {
  WaveParameters p = Enabled();
  p.water_depth_m = 12.0;
  const WaveField a = MakeField(p, 7), b = MakeField(p, 7);
  EXPECT_TRUE(a.components() == b.components());
  for (double t : {0.0, 12.5, 99.9}) {
    const Vector3 point(3.0, 4.0, 2.0);
    Vector3 va = Vector3::Zero(), aa = Vector3::Zero(), vb = Vector3::Zero(), ab = Vector3::Zero();
    a.AddAt(t, point, &va, &aa);
    b.AddAt(t, point, &vb, &ab);
    EXPECT_TRUE(va == vb && aa == ab);
    EXPECT_EQ(a.Elevation(t, 3.0, 4.0), b.Elevation(t, 3.0, 4.0));
  }
  const WaveField other_trial = MakeField(p, 8), other_seed = MakeField(p, 7, 2027);
  for (const WaveField* other : {&other_trial, &other_seed}) {
    ASSERT_EQ(other->num_components(), a.num_components());
    for (int i = 0; i < a.num_components(); ++i) {
      EXPECT_NE(other->components()[i].phase, a.components()[i].phase) << i;
      EXPECT_NE(other->components()[i].omega, a.components()[i].omega) << i;
    }
  }
}

TEST(WaveFieldTest, DrawsInTheDocumentedOrder) {
  const WaveParameters p = Enabled();
  const WaveField field = MakeField(p, 4);
  RandomStream stream(2026, 4, RandomPurpose::kWaves);
  const double wp = 2.0 * kPi / p.peak_period_s;
  const double dw = (p.max_frequency_factor - p.min_frequency_factor) * wp / p.num_frequencies;
  EXPECT_NEAR(field.frequency_bin_width(), dw, 1e-15);
  for (int i = 0; i < p.num_frequencies; ++i) {
    std::vector<int> sub_bin = {0, 1, 2, 3, 4};
    for (int m = p.num_directions - 1; m >= 1; --m) {
      std::swap(sub_bin[m], sub_bin[static_cast<int>(stream.NextUniform() * (m + 1))]);
    }
    for (int j = 0; j < p.num_directions; ++j) {
      const auto& c = field.components()[i * p.num_directions + j];
      const double offset = stream.NextUniform();
      EXPECT_EQ(c.phase, 2.0 * kPi * stream.NextUniform());
      const double position = sub_bin[j] + 0.1 + 0.8 * offset;
      EXPECT_NEAR(c.omega, p.min_frequency_factor * wp + (i + position / p.num_directions) * dw,
                  1e-14);
      EXPECT_NEAR(c.direction, -kPi + (j + 0.5) * 2.0 * kPi / p.num_directions, 1e-15);
    }
  }
  EXPECT_EQ(stream.position(),
            static_cast<std::uint64_t>(p.num_frequencies * (3 * p.num_directions - 1)));
}

TEST(WaveFieldTest, DisabledFieldAddsNothing) {
  const WaveField field = MakeField(WaveParameters{});
  EXPECT_EQ(field.num_components(), 0);
  Vector3 v(1.0, 2.0, 3.0), a(-1.0, 0.5, 0.25);
  field.AddAt(3.0, Vector3(1, 1, 1), &v, &a);
  EXPECT_EQ(v, Vector3(1.0, 2.0, 3.0));
  EXPECT_EQ(a, Vector3(-1.0, 0.5, 0.25));
  EXPECT_EQ(field.Elevation(3.0, 1.0, 1.0), 0.0);
}

TEST(WaveFieldTest, AddAtAndElevationAllocateNothing) {
  WaveParameters p = Enabled();
  p.water_depth_m = 20.0;
  const WaveField field = MakeField(p);
  Vector3 v = Vector3::Zero(), a = Vector3::Zero();
  double eta = 0.0;
  std::size_t allocations = 0;
  {
    testing::NoAllocationScope scope;
    field.AddAt(1.0, Vector3(1, 2, 3), &v, &a);
    eta = field.Elevation(1.0, 1.0, 2.0);
    allocations = scope.Allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(v.sum() + a.sum() + eta));
}

// Not a timed test: prints the cost of one AddAt for docs/waves.md and the lead.
TEST(WaveFieldTest, PrintsTheCostOfAddAt) {
  struct Case {
    int frequencies, directions;
    double depth;
  };
  for (const Case& k : {Case{32, 5, 0.0}, Case{32, 5, 30.0}, Case{64, 9, 0.0}, Case{64, 9, 30.0}}) {
    WaveParameters p = Enabled();
    p.num_frequencies = k.frequencies;
    p.num_directions = k.directions;
    p.water_depth_m = k.depth;
    const WaveField field = MakeField(p);
    constexpr int kCalls = 20000;
    Vector3 v = Vector3::Zero(), a = Vector3::Zero();
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kCalls; ++i) {
      field.AddAt(1e-3 * i, Vector3(0.01 * i, 0.0, 3.0), &v, &a);
    }
    const double ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
        kCalls;
    std::printf("AddAt, %d x %d components, depth %g m: %.0f ns per call (%.1f ns per component)\n",
                k.frequencies, k.directions, k.depth, ns, ns / field.num_components());
    EXPECT_TRUE(std::isfinite(v.sum() + a.sum()));
  }
}

// ---------------------------------------------------------------------------------------------
// Input.

TEST(WaveParametersTest, JsonRoundTripWritesEveryKey) {
  WaveParameters p = Enabled();
  p.significant_height_m = 1.25;
  p.num_directions = 9;
  p.water_depth_m = 40.0;
  nlohmann::json j = p;
  EXPECT_EQ(j.size(), 11u);
  for (const char* key :
       {"enabled", "significant_height_m", "peak_period_s", "peak_enhancement",
        "mean_direction_rad", "spreading_exponent", "water_depth_m", "num_frequencies",
        "num_directions", "min_frequency_factor", "max_frequency_factor"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(ParseWaveParameters(j, "x.json", "/waves"), p);
  EXPECT_EQ(ParseWaveParameters(nlohmann::json::object(), "x.json", "/waves"), WaveParameters{});
  EXPECT_EQ(j.get<WaveParameters>(), p);
}

// Sets the member named `key`, bypassing the reader.
void SetMember(WaveParameters& p, const std::string& key, const nlohmann::json& value) {
  if (key == "num_frequencies") p.num_frequencies = value.get<int>();
  if (key == "num_directions") p.num_directions = value.get<int>();
  if (key == "significant_height_m") p.significant_height_m = value.get<double>();
  if (key == "peak_period_s") p.peak_period_s = value.get<double>();
  if (key == "peak_enhancement") p.peak_enhancement = value.get<double>();
  if (key == "spreading_exponent") p.spreading_exponent = value.get<double>();
  if (key == "water_depth_m") p.water_depth_m = value.get<double>();
  if (key == "min_frequency_factor") p.min_frequency_factor = value.get<double>();
  if (key == "max_frequency_factor") p.max_frequency_factor = value.get<double>();
}

struct BadInput {
  const char* key;
  nlohmann::json value;
  std::string message;  // the whole one-line InputError
};

TEST(WaveParametersTest, RefusesEachValueOutOfBound) {
  const std::vector<BadInput> cases = {
      {"significant_height_m", 0.0,
       "/waves/significant_height_m: 0: expected a finite number in "
       "(0, 30] [m]"},
      {"significant_height_m", -1.0,
       "/waves/significant_height_m: -1: expected a finite number "
       "in (0, 30] [m]"},
      {"significant_height_m", 31.0,
       "/waves/significant_height_m: 31: expected a finite number "
       "in (0, 30] [m]"},
      {"peak_period_s", 0.0, "/waves/peak_period_s: 0: expected a finite number in (0, 40] [s]"},
      {"peak_period_s", -6.0, "/waves/peak_period_s: -6: expected a finite number in (0, 40] [s]"},
      {"peak_enhancement", 0.9,
       "/waves/peak_enhancement: 0.9: expected a finite number in [1, 7] [-]"},
      {"peak_enhancement", 7.5,
       "/waves/peak_enhancement: 7.5: expected a finite number in [1, 7] [-]"},
      {"spreading_exponent", -0.5,
       "/waves/spreading_exponent: -0.5: expected a finite number in [0, 500] [-]"},
      {"water_depth_m", -2.0, "/waves/water_depth_m: -2: expected a finite number >= 0 [m]"},
      {"min_frequency_factor", 0.0,
       "/waves/min_frequency_factor: 0: expected a finite number in (0, 1] [-]"},
      {"min_frequency_factor", 1.5,
       "/waves/min_frequency_factor: 1.5: expected a finite number in (0, 1] [-]"},
      {"max_frequency_factor", 0.4,
       "/waves/max_frequency_factor: 0.4: expected a finite number in (0.5, 20] [-]"},
      {"max_frequency_factor", 25.0,
       "/waves/max_frequency_factor: 25: expected a finite number in (0.5, 20] [-]"},
      {"num_frequencies", 0, "/waves/num_frequencies: 0: expected an integer in [1, 4096] [-]"},
      {"num_frequencies", 5000,
       "/waves/num_frequencies: 5000: expected an integer in [1, 4096] [-]"},
      {"num_directions", 0, "/waves/num_directions: 0: expected an integer in [1, 360] [-]"},
      {"num_directions", 361, "/waves/num_directions: 361: expected an integer in [1, 360] [-]"},
  };
  for (const BadInput& c : cases) {
    nlohmann::json j = {{"enabled", true}};
    j[c.key] = c.value;
    try {
      ParseWaveParameters(j, "study.json", "/waves");
      ADD_FAILURE() << c.key << " = " << c.value.dump() << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "study.json: " + c.message);
    }
    // The same bound for parameters built in code.
    WaveParameters p = Enabled();
    SetMember(p, c.key, c.value);
    EXPECT_THROW(WaveField(p, kGravity, RandomStream(1, 1, RandomPurpose::kWaves)), InputError)
        << c.key;
  }
}

TEST(WaveParametersTest, RefusesAbsurdCountsWrongTypesAndUnknownKeys) {
  const auto message = [](const nlohmann::json& j) -> std::string {
    try {
      ParseWaveParameters(j, "study.json", "/waves");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(message({{"num_frequencies", 4096}, {"num_directions", 17}}),
            "study.json: /waves/num_directions: 17: expected an integer in [1, 16] [-] "
            "(num_frequencies * num_directions <= 65536)");
  EXPECT_EQ(message({{"num_frequencies", 2.5}})
                .rfind("study.json: /waves/num_frequencies: 2.5: "
                       "expected an integer",
                       0),
            0u);
  EXPECT_EQ(message({{"peak_period_s", "6"}}).rfind("study.json: /waves/peak_period_s: ", 0), 0u);
  const std::string unknown = message({{"significant_height", 1.0}});
  EXPECT_NE(unknown.find("study.json: /waves"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean \"significant_height_m\""), std::string::npos) << unknown;
  WaveParameters empty_band = Enabled();
  empty_band.min_frequency_factor = 0.01;
  empty_band.max_frequency_factor = 0.02;  // S_J underflows to 0 there
  EXPECT_THROW(MakeField(empty_band), InputError);
  EXPECT_THROW(WaveField(Enabled(), 0.0, RandomStream(1, 1, RandomPurpose::kWaves)),
               std::invalid_argument);
  EXPECT_THROW(WaveField(Enabled(), std::nan(""), RandomStream(1, 1, RandomPurpose::kWaves)),
               std::invalid_argument);
}

}  // namespace
}  // namespace waves_test
}  // namespace uvms
