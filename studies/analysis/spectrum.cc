#include "studies/analysis/spectrum.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "common/numbers.h"

namespace uvms {
namespace {

// In-place iterative radix-2 decimation-in-time FFT, X_m = sum_j x_j exp(-2 pi i j m / L)
// (Cooley & Tukey 1965; Press et al. 2007, Numerical Recipes 3rd ed., Sec. 12.2), L a power of
// two, on split real and imaginary arrays; (cos_table, sin_table) hold exp(-2 pi i j / L) for
// j < L/2. Split arrays, not std::complex: its interleaved pairs made GCC spill every butterfly
// through the stack, six times slower (measured: 225 against 38 us for L = 1024).
struct FftWorkspace {
  explicit FftWorkspace(std::size_t L) : re(L), im(L), cos_table(L / 2), sin_table(L / 2) {
    for (std::size_t j = 0; j < L / 2; ++j) {
      const double angle =
          -2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(L);
      cos_table[j] = std::cos(angle);
      sin_table[j] = std::sin(angle);
    }
  }
  std::vector<double> re, im, cos_table, sin_table;
};

void Fft(FftWorkspace& f) {
  std::vector<double>& re = f.re;
  std::vector<double>& im = f.im;
  const std::size_t L = re.size();
  for (std::size_t i = 1, j = 0; i < L; ++i) {
    std::size_t bit = L >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  for (std::size_t len = 2; len <= L; len <<= 1) {
    const std::size_t half = len / 2, stride = L / len;
    for (std::size_t i = 0; i < L; i += len) {
      for (std::size_t j = 0; j < half; ++j) {
        const std::size_t a = i + j, b = a + half;
        const double c = f.cos_table[j * stride], s = f.sin_table[j * stride];
        const double vr = re[b] * c - im[b] * s, vi = re[b] * s + im[b] * c;
        re[b] = re[a] - vr;
        im[b] = im[a] - vi;
        re[a] += vr;
        im[a] += vi;
      }
    }
  }
}

// The one-sided power spectra, bins 0 .. L/2, of each DOF of tau, summed over the Welch segments:
// `segments` windows of L samples with a periodic Hann window, starting at
// round(s (n - L) / (segments - 1)). `mean` is removed first; a DOF that is not `finite` is fed
// as zeros, so that it cannot spoil its FFT partner. Two DOFs share one complex FFT, z = a + i b,
// separated by A_m = (Z_m + conj Z_{L-m}) / 2, B_m = (Z_m - conj Z_{L-m}) / 2i (Press et al.
// 2007, Sec. 12.3); with an odd number of DOFs the last one's partner is zero.
std::vector<std::vector<double>> WelchPower(std::span<const DofVector> tau, std::size_t L,
                                            std::size_t segments, const DofVector& mean,
                                            const std::vector<bool>& finite) {
  const std::size_t n = tau.size();
  const int dofs = static_cast<int>(mean.size());
  FftWorkspace fft(L);
  std::vector<double> hann(L);
  // Rounded up to a whole pair: the partner of an odd last DOF is computed and dropped.
  std::vector<std::vector<double>> power(dofs + dofs % 2, std::vector<double>(L / 2 + 1, 0.0));
  for (std::size_t j = 0; j < L; ++j) {
    hann[j] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * j / static_cast<double>(L));
  }
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t start =
        segments == 1 ? 0
                      : static_cast<std::size_t>(std::llround(static_cast<double>(s * (n - L)) /
                                                              static_cast<double>(segments - 1)));
    for (int i = 0; i < dofs; i += 2) {
      const bool has_partner = i + 1 < dofs;
      for (std::size_t j = 0; j < L; ++j) {
        const DofVector& sample = tau[start + j];
        fft.re[j] = finite[i] ? (sample[i] - mean[i]) * hann[j] : 0.0;
        fft.im[j] = has_partner && finite[i + 1] ? (sample[i + 1] - mean[i + 1]) * hann[j] : 0.0;
      }
      Fft(fft);
      // One-sided: a real signal's bins m and L - m carry equal power. With r = L - m,
      // |A_m|^2 = ((re_m + re_r)^2 + (im_m - im_r)^2) / 4, |B_m|^2 = ((re_m - re_r)^2 +
      // (im_m + im_r)^2) / 4.
      for (std::size_t m = 0; m <= L / 2; ++m) {
        const std::size_t r = (L - m) % L;
        const double weight = m == 0 || m == L / 2 ? 0.25 : 0.5;
        const double sum_re = fft.re[m] + fft.re[r], diff_re = fft.re[m] - fft.re[r];
        const double sum_im = fft.im[m] + fft.im[r], diff_im = fft.im[m] - fft.im[r];
        power[i][m] += weight * (sum_re * sum_re + diff_im * diff_im);
        power[i + 1][m] += weight * (diff_re * diff_re + sum_im * sum_im);
      }
    }
  }
  power.resize(dofs);
  return power;
}

}  // namespace

// Welch's averaged periodogram (Welch 1967, IEEE Trans. Audio Electroacoust. 15(2):70): the
// global mean is removed, and K, the number of segments of L = 2^p samples, is the fewest that
// cover the window with at least 50 % overlap. The Hann window's side lobes fall by 18 dB per
// octave, so a strong low-frequency input (the tracking feed-forward) leaks almost nothing above
// the cut-off.
DofVector HighFrequencyFraction(std::span<const DofVector> tau, double duration_s, double cutoff_hz,
                                double segment_s) {
  const int dofs = static_cast<int>(tau.front().size());
  DofVector fraction = DofVector::Constant(dofs, kNaN);
  const std::size_t n = tau.size();
  const double h = duration_s / static_cast<double>(n - 1);  // mean sample interval [s]
  if (cutoff_hz >= 0.5 / h) return fraction;                 // nothing measurable above Nyquist
  const double wanted = std::min(static_cast<double>(n), std::floor(segment_s / h + 1e-9));
  const std::size_t L = std::bit_floor(static_cast<std::size_t>(std::max(1.0, wanted)));
  if (L < 8) return fraction;
  const std::size_t segments = n == L ? 1 : (2 * (n - L) + L - 1) / L + 1;
  // First bin at or above the cut-off: f_m = m / (L h).
  const std::size_t first_hf =
      static_cast<std::size_t>(std::ceil(cutoff_hz * static_cast<double>(L) * h - 1e-9));

  DofVector mean = DofVector::Zero(dofs);
  for (const DofVector& sample : tau) mean += sample;
  mean /= static_cast<double>(n);
  // A DOF whose input is constant to rounding (a steady weight compensation, say) has no
  // spectrum to speak of: its fraction is 0, not a ratio of rounding noises. Rounding noise of
  // the FFT partner leaks at about 1e-16 of its size, so "constant" is judged against both. A
  // non-finite DOF is reported NaN.
  DofVector peak = DofVector::Zero(dofs), deviation = DofVector::Zero(dofs);
  for (const DofVector& sample : tau) {
    peak = peak.cwiseMax(sample.cwiseAbs());
    deviation = deviation.cwiseMax((sample - mean).cwiseAbs());
  }
  std::vector<bool> finite(dofs);
  for (int i = 0; i < dofs; ++i) {
    finite[i] = std::isfinite(mean[i]);
    if (!finite[i]) mean[i] = 0.0;  // cwiseMax drops NaN, so judge finiteness by the mean
  }

  const std::vector<std::vector<double>> power = WelchPower(tau, L, segments, mean, finite);
  for (int i = 0; i < dofs; ++i) {
    double total = 0.0, high = 0.0;
    for (std::size_t m = 0; m <= L / 2; ++m) {
      total += power[i][m];
      if (m >= first_hf) high += power[i][m];
    }
    const double scale = (i ^ 1) < dofs ? std::max(peak[i], peak[i ^ 1]) : peak[i];
    if (!finite[i]) {
      fraction[i] = kNaN;
    } else if (deviation[i] <= 1e-12 * scale || total <= 0.0) {
      fraction[i] = 0.0;
    } else {
      fraction[i] = high / total;
    }
  }
  return fraction;
}

}  // namespace uvms
