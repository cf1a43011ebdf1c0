// The measurements behind docs/libraries.md: the project's own statistics, FFT and Philox beside
// the libraries that could replace them (Boost.Math, FFTW, Random123), on the sizes a study uses.
// Speed is the benchmarks' time; agreement is reported as counters of one-iteration benchmarks:
//   Statistics/*:  uvms::StudentTQuantile and the sign test of uvms::ComparePaired against
//                  Boost.Math evaluated in 50 significant digits (cpp_bin_float_50);
//   Spectrum/*:    uvms::HighFrequencyFraction against the same Welch estimate with FFTW's
//                  transform (FFTW_ESTIMATE and FFTW_MEASURE plans), and FFTW's plans against
//                  each other and against a long-double DFT;
//   Philox/*:      uvms::Philox4x32_10 against Random123's r123::Philox4x32 (10 rounds).
// Built only when FFTW is found, and never linked into the product.

#include <Random123/philox.h>
#include <benchmark/benchmark.h>
#include <fftw3.h>

#include <algorithm>
#include <bit>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "plant/random.h"
#include "studies/analysis/spectrum.h"
#include "studies/analysis/statistics.h"

namespace uvms {
namespace {

using Reference = boost::multiprecision::cpp_bin_float_50;

// ---- Statistics ------------------------------------------------------------------------------

// Degrees of freedom a study uses: the batch means of one trial (kTrackingBatches - 1 = 4) and
// the Monte Carlo samples of 24, 100 and 200 trials.
constexpr double kStudyDofs[] = {4.0, 23.0, 99.0, 199.0};

void StudentTQuantileUvms(benchmark::State& state) {
  const double dof = static_cast<double>(state.range(0));
  double p = 0.975;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(StudentTQuantile(p, dof));
  }
}

void StudentTQuantileBoostDefaultPolicy(benchmark::State& state) {
  const boost::math::students_t_distribution<double> t(static_cast<double>(state.range(0)));
  double p = 0.975;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(boost::math::quantile(t, p));
  }
}

// The policy statistics.cc uses: no promotion of double to long double inside Boost.
void StudentTQuantileBoostNoPromote(benchmark::State& state) {
  using NoPromote = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  const boost::math::students_t_distribution<double, NoPromote> t(
      static_cast<double>(state.range(0)));
  double p = 0.975;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(boost::math::quantile(t, p));
  }
}

// ComparePaired on n pairs of which a third have a_i < b_i: the sign test's sum runs to n / 3.
void ComparePairedUvms(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> a(n, 0.0), b(n, -1.0);
  for (std::size_t i = 0; i < n / 3; ++i) b[i] = 1.0;
  for (auto _ : state) benchmark::DoNotOptimize(ComparePaired(a, b).sign_test_p);
}

// Max relative error of uvms::StudentTQuantile over dof = 1..300 and 300..1e6 (steps of 5 %), at
// the probabilities of 90, 95 and 99 % intervals and the one-sided 95 %, and of the sign test's
// p for every split of n = 1..250 pairs, against 50-digit references.
void StatisticsAccuracy(benchmark::State& state) {
  double t_error = 0.0, t_error_study = 0.0, sign_error = 0.0;
  for (auto _ : state) {
    std::vector<double> dofs;
    for (int d = 1; d <= 300; ++d) dofs.push_back(d);
    for (double d = 315.0; d < 1e6; d *= 1.05) dofs.push_back(std::round(d));
    dofs.push_back(1e6);
    for (double p : {0.95, 0.975, 0.995, 0.025}) {
      for (double dof : dofs) {
        const double exact = boost::math::quantile(
                                 boost::math::students_t_distribution<Reference>(dof), Reference(p))
                                 .convert_to<double>();
        t_error = std::max(t_error, std::abs(StudentTQuantile(p, dof) - exact) / std::abs(exact));
      }
    }
    for (double dof : kStudyDofs) {
      const double exact =
          boost::math::quantile(boost::math::students_t_distribution<Reference>(dof),
                                Reference(0.975))
              .convert_to<double>();
      t_error_study =
          std::max(t_error_study, std::abs(StudentTQuantile(0.975, dof) - exact) / exact);
    }
    for (std::size_t n = 1; n <= 250; ++n) {
      Reference coefficient = 1, sum = 0;  // sum of binomial(n, j) for j <= k, exactly
      for (std::size_t k = 0; k <= n / 2; ++k) {
        sum += coefficient;
        coefficient = coefficient * Reference(n - k) / Reference(k + 1);
        const double exact = std::min(
            1.0, (2 * sum / boost::multiprecision::pow(Reference(2), n)).convert_to<double>());
        std::vector<double> a(n, 0.0), b(n, -1.0);
        for (std::size_t i = 0; i < k; ++i) b[i] = 1.0;
        sign_error =
            std::max(sign_error, std::abs(ComparePaired(a, b).sign_test_p - exact) / exact);
      }
    }
  }
  state.counters["t_quantile_max_rel_error"] = t_error;
  state.counters["t_quantile_0975_study_dofs_max_rel_error"] = t_error_study;
  state.counters["sign_test_p_max_rel_error"] = sign_error;
}

BENCHMARK(StudentTQuantileUvms)->Name("Statistics/StudentTQuantile/uvms")->Arg(4)->Arg(199);
BENCHMARK(StudentTQuantileBoostDefaultPolicy)
    ->Name("Statistics/StudentTQuantile/boost_default_policy")
    ->Arg(4)
    ->Arg(199);
BENCHMARK(StudentTQuantileBoostNoPromote)
    ->Name("Statistics/StudentTQuantile/boost_no_promote")
    ->Arg(4)
    ->Arg(199);
BENCHMARK(ComparePairedUvms)->Name("Statistics/ComparePaired/uvms")->Arg(200);
BENCHMARK(StatisticsAccuracy)
    ->Name("Statistics/Accuracy")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// ---- Spectrum --------------------------------------------------------------------------------

// The inputs of TrialMetrics::hf_fraction in a published study: the 50 s tracking window of the
// paper's 8-DOF arm at 100 Hz (5001 samples, Welch segments of L = 512) and at 1 kHz (50001
// samples, L = 8192), hf_segment_s = 10 s, hf_cutoff_hz = 5 Hz. A slow feed-forward, a chattering
// square wave and white noise, as a switching law's input has.
struct SpectrumCase {
  double rate_hz;
  std::vector<DofVector> tau;
  double duration_s;
};

SpectrumCase MakeSpectrumCase(double rate_hz) {
  constexpr int kDofs = 8;
  const auto samples = static_cast<std::size_t>(std::llround(50.0 * rate_hz)) + 1;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  SpectrumCase c{rate_hz, std::vector<DofVector>(samples, DofVector::Zero(kDofs)), 50.0};
  for (std::size_t j = 0; j < samples; ++j) {
    const double t = static_cast<double>(j) / rate_hz;
    for (int i = 0; i < kDofs; ++i) {
      c.tau[j][i] = 20.0 * std::sin(2.0 * std::numbers::pi * 0.02 * t + i) +
                    (std::sin(2.0 * std::numbers::pi * (7.0 + i) * t) > 0 ? 1.0 : -1.0) +
                    noise(rng);
    }
  }
  return c;
}

const SpectrumCase& Case(double rate_hz) {
  static const SpectrumCase at_100 = MakeSpectrumCase(100.0), at_1000 = MakeSpectrumCase(1000.0);
  return rate_hz == 100.0 ? at_100 : at_1000;
}

constexpr double kCutoffHz = 5.0, kSegmentS = 10.0;

// spectrum.cc's Welch estimate with FFTW as the transform, on the same split arrays (FFTW's guru
// split interface) and with everything else as there: periodic Hann segments, the same starts,
// two DOFs per complex transform. The fraction then differs from HighFrequencyFraction's by the
// transforms' rounding alone. Finite, non-constant input assumed.
class FftwWelch {
 public:
  FftwWelch(std::size_t samples, double duration_s, unsigned flags) : n_(samples) {
    const double h = duration_s / static_cast<double>(n_ - 1);
    L_ = std::bit_floor(static_cast<std::size_t>(
        std::min(static_cast<double>(n_), std::floor(kSegmentS / h + 1e-9))));
    segments_ = n_ == L_ ? 1 : (2 * (n_ - L_) + L_ - 1) / L_ + 1;
    first_hf_ = static_cast<std::size_t>(std::ceil(kCutoffHz * static_cast<double>(L_) * h - 1e-9));
    re_ = fftw_alloc_real(L_);
    im_ = fftw_alloc_real(L_);
    hann_.resize(L_);
    for (std::size_t j = 0; j < L_; ++j) {
      hann_[j] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * j / static_cast<double>(L_));
    }
    // In place on the split arrays; (re, im) in this order is the forward transform.
    fftw_iodim dim{static_cast<int>(L_), 1, 1};
    plan_ = fftw_plan_guru_split_dft(1, &dim, 0, nullptr, re_, im_, re_, im_, flags);
  }
  ~FftwWelch() {
    fftw_destroy_plan(plan_);
    fftw_free(re_);
    fftw_free(im_);
  }
  FftwWelch(const FftwWelch&) = delete;
  FftwWelch& operator=(const FftwWelch&) = delete;

  std::size_t segment_length() const { return L_; }
  // The raw transform of the arrays, for the plan comparisons.
  void Transform(std::vector<std::complex<double>>* data) {
    for (std::size_t j = 0; j < L_; ++j) {
      re_[j] = (*data)[j].real();
      im_[j] = (*data)[j].imag();
    }
    fftw_execute(plan_);
    for (std::size_t j = 0; j < L_; ++j) (*data)[j] = {re_[j], im_[j]};
  }

  DofVector Fraction(std::span<const DofVector> tau) {
    const int dofs = static_cast<int>(tau.front().size());
    DofVector mean = DofVector::Zero(dofs);
    for (const DofVector& sample : tau) mean += sample;
    mean /= static_cast<double>(n_);
    std::vector<std::vector<double>> power(dofs + dofs % 2, std::vector<double>(L_ / 2 + 1, 0.0));
    for (std::size_t s = 0; s < segments_; ++s) {
      const std::size_t start =
          segments_ == 1
              ? 0
              : static_cast<std::size_t>(std::llround(static_cast<double>(s * (n_ - L_)) /
                                                      static_cast<double>(segments_ - 1)));
      for (int i = 0; i < dofs; i += 2) {
        const bool has_partner = i + 1 < dofs;
        for (std::size_t j = 0; j < L_; ++j) {
          const DofVector& sample = tau[start + j];
          re_[j] = (sample[i] - mean[i]) * hann_[j];
          im_[j] = has_partner ? (sample[i + 1] - mean[i + 1]) * hann_[j] : 0.0;
        }
        fftw_execute(plan_);
        for (std::size_t m = 0; m <= L_ / 2; ++m) {
          const std::size_t r = (L_ - m) % L_;
          const double weight = m == 0 || m == L_ / 2 ? 0.25 : 0.5;
          const double sum_re = re_[m] + re_[r], diff_re = re_[m] - re_[r];
          const double sum_im = im_[m] + im_[r], diff_im = im_[m] - im_[r];
          power[i][m] += weight * (sum_re * sum_re + diff_im * diff_im);
          power[i + 1][m] += weight * (diff_re * diff_re + sum_im * sum_im);
        }
      }
    }
    DofVector fraction(dofs);
    for (int i = 0; i < dofs; ++i) {
      double total = 0.0, high = 0.0;
      for (std::size_t m = 0; m <= L_ / 2; ++m) {
        total += power[i][m];
        if (m >= first_hf_) high += power[i][m];
      }
      fraction[i] = high / total;
    }
    return fraction;
  }

 private:
  std::size_t n_, L_, segments_, first_hf_;
  double* re_;
  double* im_;
  std::vector<double> hann_;
  fftw_plan plan_;
};

void HighFrequencyFractionUvms(benchmark::State& state, double rate_hz) {
  const SpectrumCase& c = Case(rate_hz);
  for (auto _ : state) {
    benchmark::DoNotOptimize(HighFrequencyFraction(c.tau, c.duration_s, kCutoffHz, kSegmentS));
  }
}

void HighFrequencyFractionFftw(benchmark::State& state, double rate_hz, unsigned flags) {
  const SpectrumCase& c = Case(rate_hz);
  fftw_forget_wisdom();
  const auto planning_start = std::chrono::steady_clock::now();
  FftwWelch welch(c.tau.size(), c.duration_s, flags);
  const double planning_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count();
  DofVector fraction;
  for (auto _ : state) {
    fraction = welch.Fraction(c.tau);
    benchmark::DoNotOptimize(fraction);
  }
  const DofVector ours = HighFrequencyFraction(c.tau, c.duration_s, kCutoffHz, kSegmentS);
  state.counters["planning_us"] = planning_s * 1e6;
  state.counters["segment_length"] = static_cast<double>(welch.segment_length());
  state.counters["max_abs_diff_to_uvms"] = (fraction - ours).cwiseAbs().maxCoeff();
  state.counters["bit_identical_to_uvms"] = fraction == ours ? 1.0 : 0.0;
}

// FFTW's plans on one input of L = 512 and 8192: the ESTIMATE plan, and five MEASURE plans each
// from forgotten wisdom, against each other and against a DFT summed in long double.
void FftwPlanReproducibility(benchmark::State& state) {
  const std::size_t samples = static_cast<std::size_t>(state.range(0));
  const double rate_hz = samples == 512 ? 100.0 : 1000.0;
  const SpectrumCase& c = Case(rate_hz);
  double estimate_vs_measure = 0.0, measure_vs_measure = 0.0, error_estimate = 0.0,
         error_measure = 0.0;
  for (auto _ : state) {
    std::vector<std::complex<double>> input(samples);
    for (std::size_t j = 0; j < samples; ++j) input[j] = {c.tau[j][0], c.tau[j][1]};
    std::vector<std::complex<long double>> exact(samples);
    for (std::size_t m = 0; m < samples; ++m) {
      std::complex<long double> sum = 0;
      for (std::size_t j = 0; j < samples; ++j) {
        const long double angle = -2.0L * std::numbers::pi_v<long double> *
                                  static_cast<long double>((j * m) % samples) / samples;
        sum += std::complex<long double>(input[j]) * std::polar(1.0L, angle);
      }
      exact[m] = sum;
    }
    auto transform = [&](unsigned flags) {
      fftw_forget_wisdom();
      FftwWelch plan(samples, (samples - 1) / rate_hz, flags);  // a window of exactly L samples
      std::vector<std::complex<double>> out = input;
      plan.Transform(&out);
      return out;
    };
    auto max_diff = [](const auto& x, const auto& y) {
      double worst = 0.0;
      for (std::size_t m = 0; m < x.size(); ++m) {
        worst = std::max(worst, static_cast<double>(std::abs(std::complex<long double>(x[m]) -
                                                             std::complex<long double>(y[m]))));
      }
      return worst;
    };
    const auto estimated = transform(FFTW_ESTIMATE);
    const auto measured = transform(FFTW_MEASURE);
    error_estimate = max_diff(estimated, exact);
    error_measure = max_diff(measured, exact);
    estimate_vs_measure = max_diff(estimated, measured);
    for (int run = 0; run < 5; ++run) {
      measure_vs_measure =
          std::max(measure_vs_measure, max_diff(transform(FFTW_MEASURE), measured));
    }
  }
  state.counters["estimate_vs_measure_max_abs"] = estimate_vs_measure;
  state.counters["measure_runs_max_abs"] = measure_vs_measure;
  state.counters["estimate_vs_exact_max_abs"] = error_estimate;
  state.counters["measure_vs_exact_max_abs"] = error_measure;
}

BENCHMARK_CAPTURE(HighFrequencyFractionUvms, 100Hz, 100.0)
    ->Name("Spectrum/HighFrequencyFraction/uvms/100Hz")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HighFrequencyFractionFftw, 100Hz_estimate, 100.0, FFTW_ESTIMATE)
    ->Name("Spectrum/HighFrequencyFraction/fftw_estimate/100Hz")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HighFrequencyFractionFftw, 100Hz_measure, 100.0, FFTW_MEASURE)
    ->Name("Spectrum/HighFrequencyFraction/fftw_measure/100Hz")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HighFrequencyFractionUvms, 1kHz, 1000.0)
    ->Name("Spectrum/HighFrequencyFraction/uvms/1kHz")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HighFrequencyFractionFftw, 1kHz_estimate, 1000.0, FFTW_ESTIMATE)
    ->Name("Spectrum/HighFrequencyFraction/fftw_estimate/1kHz")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HighFrequencyFractionFftw, 1kHz_measure, 1000.0, FFTW_MEASURE)
    ->Name("Spectrum/HighFrequencyFraction/fftw_measure/1kHz")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(FftwPlanReproducibility)
    ->Name("Spectrum/FftwPlans")
    ->Arg(512)
    ->Arg(8192)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// ---- Philox ----------------------------------------------------------------------------------

// One block per iteration, the counter advancing as RandomStream's block index does.
void PhiloxUvms(benchmark::State& state) {
  PhiloxBlock counter{{0, 1, 7, 0}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(Philox4x32_10(counter, 0x12345678u, 0x9abcdef0u));
    ++counter.word[0];
  }
}

// Random123 inline, and behind a call as uvms::Philox4x32_10 is from here (another file).
void PhiloxRandom123(benchmark::State& state) {
  const r123::Philox4x32 philox;
  r123::Philox4x32::ctr_type counter = {{0, 1, 7, 0}};
  const r123::Philox4x32::key_type key = {{0x12345678u, 0x9abcdef0u}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(philox(counter, key));
    ++counter[0];
  }
}

[[gnu::noinline]] r123::Philox4x32::ctr_type CallRandom123(r123::Philox4x32::ctr_type counter,
                                                           r123::Philox4x32::key_type key) {
  return r123::Philox4x32()(counter, key);
}

void PhiloxRandom123Call(benchmark::State& state) {
  r123::Philox4x32::ctr_type counter = {{0, 1, 7, 0}};
  const r123::Philox4x32::key_type key = {{0x12345678u, 0x9abcdef0u}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(CallRandom123(counter, key));
    ++counter[0];
  }
}

// The product's use: a normal deviate (two words, one block) from a stream.
void RandomStreamNextNormal(benchmark::State& state) {
  RandomStream stream(20240917, 3, RandomPurpose::kMeasurementNoise);
  for (auto _ : state) benchmark::DoNotOptimize(stream.NextNormal());
}

BENCHMARK(PhiloxUvms)->Name("Philox/Philox4x32_10/uvms");
BENCHMARK(PhiloxRandom123)->Name("Philox/Philox4x32_10/random123");
BENCHMARK(PhiloxRandom123Call)->Name("Philox/Philox4x32_10/random123_call");
BENCHMARK(RandomStreamNextNormal)->Name("Philox/RandomStream/NextNormal");

}  // namespace
}  // namespace uvms

BENCHMARK_MAIN();
