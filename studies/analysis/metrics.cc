#include "studies/analysis/metrics.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "plant/input_error.h"
#include "studies/analysis/json_input.h"
#include "studies/analysis/statistics.h"

namespace uvms {
namespace {

using nlohmann::json;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Names and units of the DOFs, in the order of xi (errors, s) and of tau (inputs).
constexpr std::array<std::string_view, kNumDof> kXiNames{"x",     "y",   "z",  "phi",
                                                         "theta", "psi", "q1", "q2"};
constexpr std::array<std::string_view, kNumDof> kXiUnits{"m",   "m",   "m",   "deg",
                                                         "deg", "deg", "deg", "deg"};
constexpr std::array<std::string_view, kNumDof> kTauNames{"Fx", "Fy", "Fz",   "Wx",
                                                          "Wy", "Wz", "tau1", "tau2"};
constexpr std::array<std::string_view, kNumDof> kTauUnits{"N",   "N",   "N",   "N_m",
                                                          "N_m", "N_m", "N_m", "N_m"};

// Wraps an angle to [-pi, pi).
double WrapAngle(double a) {
  return a - 2.0 * std::numbers::pi * std::floor((a + std::numbers::pi) / (2.0 * std::numbers::pi));
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ComputeMetrics: " + what);
}

void ValidateTrace(const Trace& trace) {
  const std::size_t n = trace.size();
  Require(n >= 2, "the trace needs at least 2 samples, has " + std::to_string(n));
  auto same = [n](std::size_t m) { return m == n; };
  Require(same(trace.xi.size()) && same(trace.xi_d.size()) && same(trace.tau.size()) &&
              same(trace.zeta.size()),
          "columns xi, xi_d, tau, zeta must have " + std::to_string(n) + " samples like t");
  Require(trace.s.empty() || same(trace.s.size()), "column s must be empty or as long as t");
  Require(trace.boundary_layer.empty() || same(trace.boundary_layer.size()),
          "column boundary_layer must be empty or as long as t");
  Require(trace.boundary_layer.empty() || !trace.s.empty(),
          "a boundary layer needs the sliding variable s");
  Require(!trace.sliding_band || !trace.s.empty(),
          "a quasi-sliding band needs the sliding variable s");
  for (std::size_t k = 1; k < n; ++k) {
    if (!(trace.t[k] > trace.t[k - 1])) {
      Require(false, "t must increase strictly (sample " + std::to_string(k) + ")");
    }
  }
}

void ValidateOptions(const MetricsOptions& o) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  Require(std::isfinite(o.transient_s) && o.transient_s >= 0.0, "transient_s must be >= 0");
  Require(std::isfinite(o.robustness_shift_s) && o.robustness_shift_s >= 0.0,
          "robustness_shift_s must be >= 0");
  Require(std::isfinite(o.tracking_duration_s) && o.tracking_duration_s >= 0.0,
          "tracking_duration_s must be >= 0");
  Require(positive(o.settling_band_position_m) && positive(o.settling_band_attitude_deg) &&
              positive(o.settling_band_joint_deg),
          "settling bands must be > 0");
  Require(positive(o.hf_cutoff_hz) && positive(o.hf_segment_s),
          "hf_cutoff_hz and hf_segment_s must be > 0");
}

// The tracking window [first, end) of a trace of n samples, and its time base.
struct Window {
  std::size_t first = 0;
  std::size_t end = 0;  // one past the window's last sample
  std::size_t n = 0;    // samples in the trace
  double t0 = 0.0;      // trace start [s]
  double start = 0.0;
  double duration = 0.0;
};

// Tracking metrics of a non-negative error magnitude m(k): RMS, IAE, ITAE (trapezoidal) and max
// over the window, settling over the whole trace (Ogata 2010, Modern Control Engineering,
// Sec. 5-3, with the band as an absolute tolerance).
template <typename Magnitude>
ErrorMetrics MeasureError(const Trace& trace, const Window& w, double band, Magnitude m) {
  ErrorMetrics out;
  double squared = 0.0, absolute = 0.0, weighted = 0.0;
  double a = m(w.first);
  double peak = a;
  for (std::size_t k = w.first; k + 1 < w.end; ++k) {
    const double b = m(k + 1);
    const double h = trace.t[k + 1] - trace.t[k];
    squared += 0.5 * h * (a * a + b * b);
    absolute += 0.5 * h * (a + b);
    weighted += 0.5 * h * ((trace.t[k] - w.start) * a + (trace.t[k + 1] - w.start) * b);
    if (std::isnan(b) || b > peak) peak = b;  // once NaN, stays NaN
    a = b;
  }
  out.rms = std::sqrt(squared / w.duration);
  out.iae = absolute;
  out.itae = weighted;
  out.max_abs = peak;

  // The last sample outside the band; settled just after it, where the linear interpolation
  // between it and the next sample meets the band.
  std::size_t last_out = w.n;
  for (std::size_t k = w.n; k-- > 0;) {
    if (!(m(k) <= band)) {  // NaN counts as outside
      last_out = k;
      break;
    }
  }
  if (last_out == w.n) {
    out.settling_time_s = 0.0;
  } else if (last_out + 1 < w.n && !std::isnan(m(last_out))) {
    const double a = m(last_out), b = m(last_out + 1);
    const double fraction = (a - band) / (a - b);
    out.settling_time_s =
        trace.t[last_out] + fraction * (trace.t[last_out + 1] - trace.t[last_out]) - w.t0;
  }
  return out;
}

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

// Fraction of each DOF's power at or above the cut-off, from Welch's averaged periodogram
// (Welch 1967, IEEE Trans. Audio Electroacoust. 15(2):70): the global mean is removed, segments
// of L = 2^p samples with a periodic Hann window start at round(k (n - L) / (K - 1)), K being the
// fewest segments that cover the window with at least 50 % overlap. The Hann window's side lobes
// fall by 18 dB per octave, so a strong low-frequency input (the tracking feed-forward) leaks
// almost nothing above the cut-off. Two DOFs share one complex FFT, z = a + i b, separated by
// A_m = (Z_m + conj Z_{L-m}) / 2, B_m = (Z_m - conj Z_{L-m}) / 2i (Press et al. 2007, Sec. 12.3).
Vector8 HighFrequencyFraction(const Trace& trace, const Window& w, const MetricsOptions& o) {
  Vector8 fraction = Vector8::Constant(kMetricNaN);
  const std::size_t n = w.end - w.first;
  const double h = w.duration / static_cast<double>(n - 1);  // mean sample interval [s]
  if (o.hf_cutoff_hz >= 0.5 / h) return fraction;            // nothing measurable above Nyquist
  const double wanted = std::min(static_cast<double>(n), std::floor(o.hf_segment_s / h + 1e-9));
  const std::size_t L = std::bit_floor(static_cast<std::size_t>(std::max(1.0, wanted)));
  if (L < 8) return fraction;
  const std::size_t segments = n == L ? 1 : (2 * (n - L) + L - 1) / L + 1;
  // First bin at or above the cut-off: f_m = m / (L h).
  const std::size_t first_hf =
      static_cast<std::size_t>(std::ceil(o.hf_cutoff_hz * static_cast<double>(L) * h - 1e-9));

  FftWorkspace fft(L);
  std::vector<double> hann(L);
  std::array<std::vector<double>, kNumDof> power;
  for (auto& p : power) p.assign(L / 2 + 1, 0.0);
  for (std::size_t j = 0; j < L; ++j) {
    hann[j] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * j / static_cast<double>(L));
  }
  Vector8 mean = Vector8::Zero();
  for (std::size_t k = w.first; k < w.end; ++k) mean += trace.tau[k];
  mean /= static_cast<double>(n);
  // A DOF whose input is constant to rounding (a steady weight compensation, say) has no
  // spectrum to speak of: its fraction is 0, not a ratio of rounding noises. Rounding noise of
  // the FFT partner leaks at about 1e-16 of its size, so "constant" is judged against both. A
  // non-finite DOF is fed as zeros, so that it cannot spoil its partner, and reported NaN.
  Vector8 peak = Vector8::Zero(), deviation = Vector8::Zero();
  for (std::size_t k = w.first; k < w.end; ++k) {
    peak = peak.cwiseMax(trace.tau[k].cwiseAbs());
    deviation = deviation.cwiseMax((trace.tau[k] - mean).cwiseAbs());
  }
  const Eigen::Array<bool, kNumDof, 1> finite = mean.array().isFinite();
  for (int i = 0; i < kNumDof; ++i) {
    if (!finite[i]) mean[i] = 0.0;  // cwiseMax drops NaN, so judge finiteness by the mean
  }

  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t start =
        segments == 1 ? 0
                      : static_cast<std::size_t>(std::llround(static_cast<double>(s * (n - L)) /
                                                              static_cast<double>(segments - 1)));
    for (int i = 0; i < kNumDof; i += 2) {
      for (std::size_t j = 0; j < L; ++j) {
        const Vector8& tau = trace.tau[w.first + start + j];
        fft.re[j] = finite[i] ? (tau[i] - mean[i]) * hann[j] : 0.0;
        fft.im[j] = finite[i + 1] ? (tau[i + 1] - mean[i + 1]) * hann[j] : 0.0;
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
  for (int i = 0; i < kNumDof; ++i) {
    double total = 0.0, high = 0.0;
    for (std::size_t m = 0; m <= L / 2; ++m) {
      total += power[i][m];
      if (m >= first_hf) high += power[i][m];
    }
    const double scale = std::max(peak[i], peak[i ^ 1]);
    if (!finite[i]) {
      fraction[i] = kMetricNaN;
    } else if (deviation[i] <= 1e-12 * scale || total <= 0.0) {
      fraction[i] = 0.0;
    } else {
      fraction[i] = high / total;
    }
  }
  return fraction;
}

// The transient phase, samples [0, w.first] (the window's first sample closes it): IAE of the
// group norms (trapezoidal, as in the window) and the overshoot of each DOF past zero.
TransientMetrics MeasureTransient(const Trace& trace, const Window& w,
                                  const std::vector<Vector8>& e) {
  TransientMetrics out;
  const auto iae = [&](auto norm) {
    double sum = 0.0;
    for (std::size_t k = 0; k < w.first; ++k) {
      sum += 0.5 * (trace.t[k + 1] - trace.t[k]) * (norm(e[k]) + norm(e[k + 1]));
    }
    return sum;
  };
  out.iae_position = iae([](const Vector8& x) { return x.head<3>().norm(); });
  out.iae_attitude = iae([](const Vector8& x) { return x.segment<3>(3).norm(); });
  out.iae_joint = iae([](const Vector8& x) { return x.tail<2>().norm(); });
  for (int i = 0; i < kNumDof; ++i) {
    const double initial = e[0][i];
    double peak = 0.0;
    for (std::size_t k = 0; k <= w.first; ++k) {
      const double past = initial > 0.0 ? -e[k][i] : initial < 0.0 ? e[k][i] : std::abs(e[k][i]);
      if (std::isnan(past) || past > peak) peak = past;  // once NaN, stays NaN
      if (std::isnan(peak)) break;
    }
    out.overshoot[i] = peak;
  }
  out.overshoot_position = out.overshoot.head<3>().maxCoeff();
  out.overshoot_attitude = out.overshoot.segment<3>(3).maxCoeff();
  out.overshoot_joint = out.overshoot.tail<2>().maxCoeff();
  if (!out.overshoot.allFinite()) {
    // maxCoeff's treatment of NaN is unspecified: make a NaN DOF spoil its group.
    if (!out.overshoot.head<3>().allFinite()) out.overshoot_position = kMetricNaN;
    if (!out.overshoot.segment<3>(3).allFinite()) out.overshoot_attitude = kMetricNaN;
    if (!out.overshoot.tail<2>().allFinite()) out.overshoot_joint = kMetricNaN;
  }
  if (trace.sliding_band) {
    Vector8 reached = Vector8::Constant(kMetricNaN);
    for (int i = 0; i < kNumDof; ++i) {
      for (std::size_t k = 0; k < w.n; ++k) {
        if (std::abs(trace.s[k][i]) <= (*trace.sliding_band)[i]) {
          reached[i] = trace.t[k] - w.t0;
          break;
        }
      }
    }
    out.reaching_time_s = reached;
    out.reaching_time_max_s = reached.allFinite() ? reached.maxCoeff() : kMetricNaN;
  }
  return out;
}

// The headline metrics by name: the late window reports them all (`late_<name>`), the batch
// means the intensive ones a table publishes (`batch_hw_<name>`).
struct HeadlineField {
  std::string_view name;
  double HeadlineMetrics::*member;
  bool in_batches;
};
constexpr std::array<HeadlineField, 8> kHeadlineFields{{
    {"rms_position_error_m", &HeadlineMetrics::rms_position_error_m, true},
    {"rms_attitude_error_deg", &HeadlineMetrics::rms_attitude_error_deg, true},
    {"rms_joint_error_deg", &HeadlineMetrics::rms_joint_error_deg, true},
    {"max_position_error_m", &HeadlineMetrics::max_position_error_m, false},
    {"max_attitude_error_deg", &HeadlineMetrics::max_attitude_error_deg, false},
    {"max_joint_error_deg", &HeadlineMetrics::max_joint_error_deg, false},
    {"tv_tau_per_s", &HeadlineMetrics::tv_total_per_s, true},
    {"mean_square_input_N2", &HeadlineMetrics::mean_square_input_N2, true},
}};

// Calls sink(name, value) for every metric in ScalarMetrics' order; `with_surface` forces the
// s-based names even where the metrics lack them (for MetricNames).
template <typename Sink>
void VisitMetrics(const TrialMetrics& m, bool with_surface, Sink&& sink) {
  auto str = [](std::string_view v) { return std::string(v); };
  auto group = [&](std::string_view name, std::string_view unit, const ErrorMetrics& e) {
    sink("rms_" + str(name) + "_error_" + str(unit), e.rms);
    sink("iae_" + str(name) + "_error_" + str(unit) + "_s", e.iae);
    sink("itae_" + str(name) + "_error_" + str(unit) + "_s2", e.itae);
    sink("max_" + str(name) + "_error_" + str(unit), e.max_abs);
    sink("settling_time_" + str(name) + "_s", e.settling_time_s);
  };
  const bool surface = with_surface || m.zero_crossing_rate_per_s.has_value();
  const bool layer = with_surface || m.boundary_layer_fraction.has_value();
  const bool band = with_surface || m.sliding_fraction.has_value();
  const TransientMetrics& tr = m.transient;
  const Vector8 nan = Vector8::Constant(kMetricNaN);

  sink("window_start_s", m.window_start_s);
  sink("window_duration_s", m.window_duration_s);
  group("position", "m", m.position_error);
  group("attitude", "deg", m.attitude_error);
  group("joint", "deg", m.joint_error);
  sink("effort_N2_s", m.effort_total);
  sink("effort_force_N2_s", m.effort_force);
  sink("effort_moment_N2_m2_s", m.effort_moment);
  sink("effort_joint_N2_m2_s", m.effort_joint);
  sink("mean_square_input_N2", m.mean_square_input_N2);
  sink("mechanical_energy_J", m.mechanical_energy_J);
  sink("tv_tau_per_s", m.tv_total_per_s);
  sink("tv_force_N_per_s", m.tv_force_per_s);
  sink("tv_moment_N_m_per_s", m.tv_moment_per_s);
  sink("tv_joint_N_m_per_s", m.tv_joint_per_s);
  sink("tv_normalised_mean_per_s", m.tv_normalised_mean_per_s);
  sink("hf_fraction_mean", m.hf_fraction_mean);
  if (surface)
    sink("s_zero_crossings_mean_per_s", m.zero_crossing_rate_mean_per_s.value_or(kMetricNaN));
  if (layer)
    sink("boundary_layer_fraction_mean", m.boundary_layer_fraction_mean.value_or(kMetricNaN));
  if (band) sink("sliding_fraction_min", m.sliding_fraction_min.value_or(kMetricNaN));

  sink("transient_iae_position_error_m_s", tr.iae_position);
  sink("transient_iae_attitude_error_deg_s", tr.iae_attitude);
  sink("transient_iae_joint_error_deg_s", tr.iae_joint);
  sink("overshoot_position_m", tr.overshoot_position);
  sink("overshoot_attitude_deg", tr.overshoot_attitude);
  sink("overshoot_joint_deg", tr.overshoot_joint);
  if (band) sink("reaching_time_s", tr.reaching_time_max_s.value_or(kMetricNaN));

  sink("late_window_start_s", m.late.window_start_s);
  for (const HeadlineField& f : kHeadlineFields) sink("late_" + str(f.name), m.late.*f.member);
  for (const HeadlineField& f : kHeadlineFields) {
    if (f.in_batches) sink("batch_hw_" + str(f.name), m.batch_half_width.*f.member);
  }

  for (int i = 0; i < kNumDof; ++i) {
    const std::string d = str(kXiNames[i]), u = str(kXiUnits[i]);
    const ErrorMetrics& e = m.error[i];
    sink("rms_error_" + d + "_" + u, e.rms);
    sink("iae_error_" + d + "_" + u + "_s", e.iae);
    sink("itae_error_" + d + "_" + u + "_s2", e.itae);
    sink("max_error_" + d + "_" + u, e.max_abs);
    sink("settling_time_" + d + "_s", e.settling_time_s);
    sink("overshoot_" + d + "_" + u, tr.overshoot[i]);
  }
  for (int i = 0; i < kNumDof; ++i) {
    const std::string d = str(kTauNames[i]), u = str(kTauUnits[i]);
    sink("effort_" + d + (i < 3 ? "_N2_s" : "_N2_m2_s"), m.effort[i]);
    sink("tv_" + d + "_" + u + "_per_s", m.tv_per_s[i]);
    sink("tv_normalised_" + d + "_per_s", m.tv_normalised_per_s[i]);
    sink("hf_fraction_" + d, m.hf_fraction[i]);
  }
  for (int i = 0; i < kNumDof && surface; ++i) {
    sink("s_zero_crossings_" + str(kXiNames[i]) + "_per_s",
         m.zero_crossing_rate_per_s.value_or(nan)[i]);
  }
  for (int i = 0; i < kNumDof && layer; ++i) {
    sink("boundary_layer_fraction_" + str(kXiNames[i]), m.boundary_layer_fraction.value_or(nan)[i]);
  }
  for (int i = 0; i < kNumDof && band; ++i) {
    sink("reaching_time_" + str(kXiNames[i]) + "_s", tr.reaching_time_s.value_or(nan)[i]);
    sink("sliding_fraction_" + str(kXiNames[i]), m.sliding_fraction.value_or(nan)[i]);
  }
}

// One option of the "metrics" object: its key, its member and its lower bound.
struct OptionField {
  std::string_view key;
  double MetricsOptions::*member;
  bool zero_allowed;
  std::string_view unit;
};
constexpr std::array<OptionField, 8> kOptionFields{{
    {"transient_s", &MetricsOptions::transient_s, true, "s"},
    {"tracking_duration_s", &MetricsOptions::tracking_duration_s, true, "s"},
    {"robustness_shift_s", &MetricsOptions::robustness_shift_s, true, "s"},
    {"settling_band_position_m", &MetricsOptions::settling_band_position_m, false, "m"},
    {"settling_band_attitude_deg", &MetricsOptions::settling_band_attitude_deg, false, "deg"},
    {"settling_band_joint_deg", &MetricsOptions::settling_band_joint_deg, false, "deg"},
    {"hf_cutoff_hz", &MetricsOptions::hf_cutoff_hz, false, "Hz"},
    {"hf_segment_s", &MetricsOptions::hf_segment_s, false, "s"},
}};

}  // namespace

void Trace::Reserve(std::size_t samples) {
  t.reserve(samples);
  for (auto* column : {&xi, &xi_d, &tau, &zeta, &s, &boundary_layer}) column->reserve(samples);
}

void Trace::Clear() {
  t.clear();
  for (auto* column : {&xi, &xi_d, &tau, &zeta, &s, &boundary_layer}) column->clear();
  sliding_band.reset();
}

namespace {

// The tracking window [first, end) that starts at t_0 + start_offset_s and, for a length > 0,
// ends there plus length (0: at the trace's end). A sample on a boundary belongs to the window
// even if the grid's rounding puts it a hair off (t_k = k h accumulates ulps).
Window MakeWindow(const Trace& trace, double start_offset_s, double length_s) {
  Window w;
  w.n = trace.size();
  w.t0 = trace.t.front();
  const double tolerance = 1e-6 * (trace.t[1] - trace.t[0]);
  w.first = static_cast<std::size_t>(
      std::lower_bound(trace.t.begin(), trace.t.end(), w.t0 + start_offset_s - tolerance) -
      trace.t.begin());
  w.end = w.n;
  if (length_s > 0.0) {
    const double last = trace.t[std::min(w.first, w.n - 1)] + length_s + tolerance;
    w.end = static_cast<std::size_t>(std::upper_bound(trace.t.begin(), trace.t.end(), last) -
                                     trace.t.begin());
  }
  Require(w.end >= w.first + 2, "the tracking window from " + std::to_string(start_offset_s) +
                                    " s holds fewer than 2 samples");
  w.start = trace.t[w.first];
  w.duration = trace.t[w.end - 1] - w.start;
  return w;
}

// Errors in the reported units: e = xi_d - xi, angles wrapped, then [m | deg].
std::vector<Vector8> ReportedErrors(const Trace& trace) {
  std::vector<Vector8> e(trace.size());
  for (std::size_t k = 0; k < trace.size(); ++k) {
    e[k] = trace.xi_d[k] - trace.xi[k];
    for (int i = 3; i < 6; ++i) e[k][i] = WrapAngle(e[k][i]);
    e[k].tail<5>() *= kRadToDeg;
  }
  return e;
}

// The group norms of the error, position [m], attitude and joints [deg], over the window.
std::array<ErrorMetrics, 3> MeasureGroups(const Trace& trace, const Window& w,
                                          const std::vector<Vector8>& e,
                                          const MetricsOptions& options) {
  return {MeasureError(trace, w, options.settling_band_position_m,
                       [&](std::size_t k) { return e[k].head<3>().norm(); }),
          MeasureError(trace, w, options.settling_band_attitude_deg,
                       [&](std::size_t k) { return e[k].segment<3>(3).norm(); }),
          MeasureError(trace, w, options.settling_band_joint_deg,
                       [&](std::size_t k) { return e[k].tail<2>().norm(); })};
}

// Input integrals over the holds [t_k, t_k+1) of the window: exact for a held tau.
struct InputIntegrals {
  Vector8 effort = Vector8::Zero();     // int tau_i^2 dt
  Vector8 variation = Vector8::Zero();  // sum |tau_i,k+1 - tau_i,k|
  double energy = 0.0;                  // int |tau . zeta| dt
};

InputIntegrals IntegrateInputs(const Trace& trace, const Window& w) {
  InputIntegrals in;
  for (std::size_t k = w.first; k + 1 < w.end; ++k) {
    const double h = trace.t[k + 1] - trace.t[k];
    const Vector8& tau = trace.tau[k];
    in.effort += h * tau.cwiseAbs2();
    in.variation += (trace.tau[k + 1] - tau).cwiseAbs();
    // Within a hold the power tau_k . zeta(t) varies only through zeta: trapezoidal in zeta.
    in.energy +=
        0.5 * h * (std::abs(tau.dot(trace.zeta[k])) + std::abs(tau.dot(trace.zeta[k + 1])));
  }
  return in;
}

// The fraction of the window's time, each sample holding for its interval, with
// |s_i,k| <= width(k)_i; NaN where s is.
template <typename Width>
Vector8 FractionInside(const Trace& trace, const Window& w, Width width) {
  Vector8 inside = Vector8::Zero();
  for (std::size_t k = w.first; k + 1 < w.end; ++k) {
    const double h = trace.t[k + 1] - trace.t[k];
    const Vector8& limit = width(k);
    for (int i = 0; i < kNumDof; ++i) {
      const double s_i = trace.s[k][i], phi_i = limit[i];
      inside[i] +=
          std::isnan(s_i) || std::isnan(phi_i) ? kMetricNaN : (std::abs(s_i) <= phi_i ? h : 0.0);
    }
  }
  return inside / w.duration;
}

// The headline tracking metrics of one window, by the same code as the full measurement: what
// the late window and the batches repeat.
HeadlineMetrics MeasureHeadline(const Trace& trace, const Window& w, const std::vector<Vector8>& e,
                                const MetricsOptions& options) {
  const std::array<ErrorMetrics, 3> groups = MeasureGroups(trace, w, e, options);
  const InputIntegrals in = IntegrateInputs(trace, w);
  return {.window_start_s = w.start,
          .rms_position_error_m = groups[0].rms,
          .rms_attitude_error_deg = groups[1].rms,
          .rms_joint_error_deg = groups[2].rms,
          .max_position_error_m = groups[0].max_abs,
          .max_attitude_error_deg = groups[1].max_abs,
          .max_joint_error_deg = groups[2].max_abs,
          .tv_total_per_s = Vector8(in.variation / w.duration).sum(),
          .mean_square_input_N2 = in.effort.sum() / w.duration};
}

}  // namespace

TrialMetrics ComputeMetrics(const Trace& trace, const MetricsOptions& options) {
  ValidateTrace(trace);
  ValidateOptions(options);
  const Window w = MakeWindow(trace, options.transient_s, options.tracking_duration_s);

  TrialMetrics m;
  m.window_start_s = w.start;
  m.window_duration_s = w.duration;

  const std::vector<Vector8> e = ReportedErrors(trace);
  const std::array<double, kNumDof> band{
      options.settling_band_position_m,   options.settling_band_position_m,
      options.settling_band_position_m,   options.settling_band_attitude_deg,
      options.settling_band_attitude_deg, options.settling_band_attitude_deg,
      options.settling_band_joint_deg,    options.settling_band_joint_deg};
  for (int i = 0; i < kNumDof; ++i) {
    m.error[i] = MeasureError(trace, w, band[i], [&](std::size_t k) { return std::abs(e[k][i]); });
  }
  const std::array<ErrorMetrics, 3> groups = MeasureGroups(trace, w, e, options);
  m.position_error = groups[0];
  m.attitude_error = groups[1];
  m.joint_error = groups[2];

  const InputIntegrals in = IntegrateInputs(trace, w);
  const Vector8& effort = in.effort;
  m.effort = effort;
  m.effort_total = effort.sum();
  m.effort_force = effort.head<3>().sum();
  m.effort_moment = effort.segment<3>(3).sum();
  m.effort_joint = effort.tail<2>().sum();
  m.mean_square_input_N2 = m.effort_total / w.duration;
  m.mechanical_energy_J = in.energy;

  m.tv_per_s = in.variation / w.duration;
  m.tv_total_per_s = m.tv_per_s.sum();
  m.tv_force_per_s = m.tv_per_s.head<3>().sum();
  m.tv_moment_per_s = m.tv_per_s.segment<3>(3).sum();
  m.tv_joint_per_s = m.tv_per_s.tail<2>().sum();
  for (int i = 0; i < kNumDof; ++i) {
    // RMS of the held input, sqrt((1/T) int tau_i^2 dt), from the effort integral.
    const double rms = std::sqrt(effort[i] / w.duration);
    m.tv_normalised_per_s[i] = rms > 0.0 ? m.tv_per_s[i] / rms : (rms == 0.0 ? 0.0 : kMetricNaN);
  }
  m.tv_normalised_mean_per_s = m.tv_normalised_per_s.mean();

  m.hf_fraction = HighFrequencyFraction(trace, w, options);
  m.hf_fraction_mean = m.hf_fraction.mean();

  if (!trace.s.empty()) {
    // A crossing is a change of sign between non-zero samples, so that an s resting at exactly
    // zero for a few samples counts once, not twice or never.
    Vector8 crossings = Vector8::Zero();
    for (int i = 0; i < kNumDof; ++i) {
      double last = 0.0;
      for (std::size_t k = w.first; k < w.end; ++k) {
        const double v = trace.s[k][i];
        if (std::isnan(v)) {
          crossings[i] = kMetricNaN;
          break;
        }
        if (v == 0.0) continue;
        if (last != 0.0 && (v > 0.0) != (last > 0.0)) crossings[i] += 1.0;
        last = v;
      }
    }
    m.zero_crossing_rate_per_s = crossings / w.duration;
    m.zero_crossing_rate_mean_per_s = m.zero_crossing_rate_per_s->mean();
  }
  if (!trace.boundary_layer.empty()) {
    m.boundary_layer_fraction =
        FractionInside(trace, w, [&](std::size_t k) { return trace.boundary_layer[k]; });
    m.boundary_layer_fraction_mean = m.boundary_layer_fraction->mean();
  }
  if (trace.sliding_band) {
    m.sliding_fraction = FractionInside(trace, w, [&](std::size_t) { return *trace.sliding_band; });
    m.sliding_fraction_min =
        m.sliding_fraction->allFinite() ? m.sliding_fraction->minCoeff() : kMetricNaN;
  }
  m.transient = MeasureTransient(trace, w, e);

  // The same headline metrics on a window robustness_shift_s later. With a fixed window length
  // the later window must fit in the trace whole, so that both windows cover the same span of a
  // periodic reference; open-ended, it needs 2 samples.
  const double shift = options.robustness_shift_s;
  const double h0 = trace.t[1] - trace.t[0];
  const bool later_fits = options.tracking_duration_s > 0.0
                              ? trace.t.back() >= w.start + shift + w.duration - 1e-6 * h0
                              : trace.t.back() > w.start + shift + h0;
  if (shift > 0.0 && later_fits) {
    m.late = MeasureHeadline(
        trace, MakeWindow(trace, options.transient_s + shift, options.tracking_duration_s), e,
        options);
  }

  // Batch means (Law, Simulation Modeling and Analysis, 5th ed., 2015, sec. 9.5.3): the window
  // cut into kTrackingBatches equal spans, each measured alone; the 95 % half-width of their mean
  // is t_{0.975, K-1} sd / sqrt(K). It is the uncertainty of one trial's time average, which a
  // one-trial table otherwise lacks.
  if (w.end - w.first >= 4 * kTrackingBatches) {
    const double span = w.duration / kTrackingBatches;
    std::array<HeadlineMetrics, kTrackingBatches> batch;
    for (int j = 0; j < kTrackingBatches; ++j) {
      batch[j] =
          MeasureHeadline(trace, MakeWindow(trace, (w.start - w.t0) + j * span, span), e, options);
    }
    const double t = StudentTQuantile(0.975, kTrackingBatches - 1);
    for (const HeadlineField& field : kHeadlineFields) {
      if (!field.in_batches) continue;
      double mean = 0.0, squares = 0.0;
      for (const HeadlineMetrics& b : batch) mean += b.*field.member / kTrackingBatches;
      for (const HeadlineMetrics& b : batch) {
        squares += (b.*field.member - mean) * (b.*field.member - mean);
      }
      m.batch_half_width.*field.member =
          t * std::sqrt(squares / (kTrackingBatches - 1)) / std::sqrt(kTrackingBatches);
    }
  }
  return m;
}

std::vector<std::pair<std::string, double>> ScalarMetrics(const TrialMetrics& metrics) {
  std::vector<std::pair<std::string, double>> out;
  out.reserve(160);
  VisitMetrics(metrics, false,
               [&](std::string name, double value) { out.emplace_back(std::move(name), value); });
  return out;
}

std::vector<std::string> MetricNames() {
  std::vector<std::string> out;
  VisitMetrics(TrialMetrics{}, true,
               [&](std::string name, double) { out.push_back(std::move(name)); });
  return out;
}

double MetricValue(const TrialMetrics& metrics, std::string_view name) {
  std::optional<double> found;
  VisitMetrics(metrics, false, [&](const std::string& n, double value) {
    if (n == name) found = value;
  });
  if (!found) throw std::out_of_range("no metric named '" + std::string(name) + "'");
  return *found;
}

json ToJson(const TrialMetrics& metrics) {
  json out = json::object();
  // nlohmann writes NaN as null already; spelling it out keeps that true for any serializer.
  VisitMetrics(metrics, false,
               [&](const std::string& name, double value) { out[name] = FiniteOrNull(value); });
  return out;
}

MetricsOptions MetricsOptionsFromJson(const json& object, const std::string& source,
                                      const std::string& json_path) {
  auto error = [&](const std::string& path, const json& value, const std::string& expected) {
    return InputError(FormatInputError(source, path, value.dump(), expected));
  };
  if (!object.is_object()) throw error(json_path, object, "an object");
  MetricsOptions options;
  for (auto it = object.begin(); it != object.end(); ++it) {
    const auto field = std::find_if(kOptionFields.begin(), kOptionFields.end(),
                                    [&](const OptionField& f) { return f.key == it.key(); });
    const std::string path = json_path + "/" + it.key();
    if (field == kOptionFields.end()) {
      std::string known;
      for (const OptionField& f : kOptionFields)
        known += (known.empty() ? "" : ", ") + std::string(f.key);
      throw error(path, it.value(), "no such key (known: " + known + ")");
    }
    const double x = it->is_number() ? it->get<double>() : kMetricNaN;
    if (!std::isfinite(x) || x < 0.0 || (x == 0.0 && !field->zero_allowed)) {
      throw error(path, it.value(),
                  std::string("a finite number ") + (field->zero_allowed ? ">= 0 [" : "> 0 [") +
                      std::string(field->unit) + "]");
    }
    options.*(field->member) = x;
  }
  return options;
}

json ToJson(const MetricsOptions& options) {
  json out = json::object();
  for (const OptionField& f : kOptionFields) out[std::string(f.key)] = options.*(f.member);
  return out;
}

}  // namespace uvms
