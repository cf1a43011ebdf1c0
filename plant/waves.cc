#include "plant/waves.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "plant/parameter_fields.h"
#include "plant/vector_math.h"

namespace uvms {

namespace {

constexpr double kPi = std::numbers::pi;
// The part of its sub-bin a component's frequency may take, centred: two components are then at
// least (1 - kFrequencyJitter) dw / D apart [-].
constexpr double kFrequencyJitter = 0.8;

// The tables behind parsing, to_json and ValidateWaveParameters.
constexpr std::array<NumberField<WaveParameters>, 7> kWaveFields{{
    {"significant_height_m", &WaveParameters::significant_height_m,
     Range{.lower = 0.0, .upper = 30.0, .lower_open = true, .unit = "m"},
     "significant wave height"},
    {"peak_period_s", &WaveParameters::peak_period_s,
     Range{.lower = 0.0, .upper = 40.0, .lower_open = true, .unit = "s"}, "peak period"},
    {"peak_enhancement", &WaveParameters::peak_enhancement, Range::Closed(1.0, 7.0, "-"),
     "JONSWAP peak enhancement factor gamma"},
    {"mean_direction_rad", &WaveParameters::mean_direction_rad, Range::Any("rad"),
     "mean direction of propagation"},
    {"spreading_exponent", &WaveParameters::spreading_exponent, Range::Closed(0.0, 500.0, "-"),
     "exponent s of the cos^2s spreading"},
    {"water_depth_m", &WaveParameters::water_depth_m, Range::NonNegative("m"),
     "water depth, 0 for deep water"},
    {"min_frequency_factor", &WaveParameters::min_frequency_factor,
     Range{.lower = 0.0, .upper = 1.0, .lower_open = true, .unit = "-"},
     "lowest frequency, times the peak's"},
}};
// Its lower bound is the minimum factor, so it is checked on its own.
constexpr std::string_view kMaxFrequencyFactorKey = "max_frequency_factor";
constexpr double kMaxFrequencyFactor = 20.0;

constexpr std::array<IntegerField<WaveParameters>, 2> kWaveIntegerFields{{
    {"num_frequencies", &WaveParameters::num_frequencies, IntegerRange{1, 4096, "-"},
     "frequency components"},
    {"num_directions", &WaveParameters::num_directions, IntegerRange{1, 360, "-"},
     "direction bins; num_frequencies * num_directions <= 65536"},
}};

constexpr auto kWaveKeys = JoinKeys(std::array{kEnabledKey}, KeysOf(kWaveFields),
                                std::array{kMaxFrequencyFactorKey}, KeysOf(kWaveIntegerFields));

Range MaxFrequencyFactorRange(double min_factor) {
  return Range{.lower = min_factor, .upper = kMaxFrequencyFactor, .lower_open = true, .unit = "-"};
}

// The weights W_j of the direction bins: the integral of D over each bin by composite Simpson,
// normalised to sum 1 (the quadrature's own sum differs from 1 by less than 1e-9).
std::vector<double> DirectionWeights(int num_directions, double s) {
  std::vector<double> weights(num_directions, 1.0);
  if (num_directions == 1) return weights;
  const double width = 2.0 * kPi / num_directions;
  constexpr int kIntervals = 1024;  // even
  const double h = width / kIntervals;
  double total = 0.0;
  for (int j = 0; j < num_directions; ++j) {
    const double lo = -kPi + j * width;
    double sum = CosTwoSSpreading(lo, s) + CosTwoSSpreading(lo + width, s);
    for (int m = 1; m < kIntervals; ++m) {
      sum += (m % 2 == 1 ? 4.0 : 2.0) * CosTwoSSpreading(lo + m * h, s);
    }
    weights[j] = sum * h / 3.0;
    total += weights[j];
  }
  for (double& w : weights) w /= total;
  return weights;
}

}  // namespace

void ValidateWaveParameters(const WaveParameters& p, const std::string& source,
                            const std::string& json_path) {
  CheckNumbers(kWaveFields, p, source, json_path);
  CheckNumber(p.max_frequency_factor, MaxFrequencyFactorRange(p.min_frequency_factor), source,
              FieldPath(json_path, kMaxFrequencyFactorKey));
  CheckIntegers(kWaveIntegerFields, p, source, json_path);
  const IntegerRange directions{1, kMaxWaveComponents / p.num_frequencies, "-"};
  if (!directions.Contains(p.num_directions)) {
    throw InputError(FormatInputError(
        source, FieldPath(json_path, "num_directions"), std::to_string(p.num_directions),
        directions.Describe() +
            " (num_frequencies * num_directions <= " + std::to_string(kMaxWaveComponents) + ")"));
  }
}

void to_json(nlohmann::json& j, const WaveParameters& p) {
  j = nlohmann::json::object();
  j[kEnabledKey] = p.enabled;
  WriteNumbers(kWaveFields, p, j);
  j[kMaxFrequencyFactorKey] = p.max_frequency_factor;
  WriteIntegers(kWaveIntegerFields, p, j);
}

WaveParameters ParseWaveParameters(const nlohmann::json& j, const std::string& source,
                                   const std::string& json_path) {
  const JsonReader in(j, source, json_path, kWaveKeys);
  WaveParameters p;
  p.enabled = in.Boolean(kEnabledKey, p.enabled);
  ReadNumbers(in, kWaveFields, &p);
  p.max_frequency_factor = in.Number(kMaxFrequencyFactorKey, p.max_frequency_factor,
                                     MaxFrequencyFactorRange(p.min_frequency_factor));
  ReadIntegers(in, kWaveIntegerFields, &p);
  ValidateWaveParameters(p, source, json_path);
  return p;
}

InputObject WaveInputObject() {
  const WaveParameters defaults;
  InputObject object = EnabledInputObject(
      "waves",
      "linear irregular waves, JONSWAP spectrum (docs/waves.md has the defaults and sources), "
      "phases drawn per trial from the waves stream of (seed, trial)",
      defaults.enabled, "the waves are on");
  AppendInputKeys(kWaveFields, defaults, &object.keys);
  // Its lower bound, min_frequency_factor, is another key's value: documented in words.
  object.keys.push_back(input::Number(
      kMaxFrequencyFactorKey, Range{.upper = kMaxFrequencyFactor, .unit = "-"},
      defaults.max_frequency_factor, "highest frequency, times the peak's, above the lowest"));
  AppendInputKeys(kWaveIntegerFields, defaults, &object.keys);
  return object;
}

void from_json(const nlohmann::json& j, WaveParameters& p) {
  p = ParseWaveParameters(j, "<json>", "");
}

double JonswapSpectrum(double omega, double significant_height_m, double peak_period_s,
                       double peak_enhancement) {
  if (!(omega > 0.0)) return 0.0;
  const double omega_p = 2.0 * kPi / peak_period_s;
  const double r = omega_p / omega;
  const double r4 = (r * r) * (r * r);
  const double pierson_moskowitz =
      5.0 / 16.0 * significant_height_m * significant_height_m * r4 / omega * std::exp(-1.25 * r4);
  const double sigma = omega <= omega_p ? 0.07 : 0.09;
  const double x = (omega - omega_p) / (sigma * omega_p);
  const double normaliser = 1.0 - 0.287 * std::log(peak_enhancement);
  return normaliser * pierson_moskowitz * std::pow(peak_enhancement, std::exp(-0.5 * x * x));
}

double CosTwoSSpreading(double relative_direction_rad, double s) {
  if (!(std::abs(relative_direction_rad) <= kPi)) return 0.0;
  // Gamma(s + 1) / Gamma(s + 1/2) through lgamma: tgamma overflows beyond s = 170.
  const double normaliser =
      std::exp(std::lgamma(s + 1.0) - std::lgamma(s + 0.5)) / (2.0 * std::sqrt(kPi));
  const double c = std::max(std::cos(0.5 * relative_direction_rad), 0.0);
  return normaliser * std::pow(c, 2.0 * s);
}

double WaveNumber(double omega, double g, double depth) {
  const double k_deep = omega * omega / g;
  if (depth == 0.0) return k_deep;
  // x = k d solves x tanh(x) = y = omega^2 d / g; Eckart's x0 = y / sqrt(tanh(y)) is within 5 %.
  const double y = k_deep * depth;
  double x = y / std::sqrt(std::tanh(y));
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double t = std::tanh(x);
    const double f = x * t - y;
    const double df = t + x * (1.0 - t * t);
    const double dx = f / df;
    x -= dx;
    if (std::abs(dx) <= 1e-15 * x) return x / depth;
  }
  throw std::runtime_error("WaveNumber: Newton did not converge for omega = " +
                           FormatNumber(omega) + " rad/s, depth = " + FormatNumber(depth) + " m");
}

WaveField::WaveField(const WaveParameters& p, double gravity_mps2, RandomStream stream)
    : parameters_(p), gravity_mps2_(gravity_mps2) {
  ValidateWaveParameters(parameters_, "waves", "");
  if (!(gravity_mps2 > 0.0) || !std::isfinite(gravity_mps2)) {
    throw std::invalid_argument("WaveField: gravity must be finite and > 0 m/s^2, got " +
                                FormatNumber(gravity_mps2));
  }
  if (!p.enabled) return;

  const double omega_p = 2.0 * kPi / p.peak_period_s;
  const double omega_min = p.min_frequency_factor * omega_p;
  const double omega_max = p.max_frequency_factor * omega_p;
  const double dw = (omega_max - omega_min) / p.num_frequencies;
  frequency_bin_width_ = dw;
  const double direction_width = 2.0 * kPi / p.num_directions;
  const std::vector<double> weights = DirectionWeights(p.num_directions, p.spreading_exponent);

  const int n = p.num_frequencies * p.num_directions;
  components_.reserve(n);
  double variance = 0.0;  // sum a^2 / 2 before scaling [m^2]
  std::vector<int> sub_bin(p.num_directions);
  for (int i = 0; i < p.num_frequencies; ++i) {
    // Direction j of bin i takes sub-bin sub_bin[j], a random permutation (Fisher-Yates), so that
    // no direction sits systematically low or high in its bins and no two share a sub-bin.
    for (int m = 0; m < p.num_directions; ++m) sub_bin[m] = m;
    for (int m = p.num_directions - 1; m >= 1; --m) {
      const int r = std::min(static_cast<int>(stream.NextUniform() * (m + 1)), m);
      std::swap(sub_bin[m], sub_bin[r]);
    }
    for (int j = 0; j < p.num_directions; ++j) {
      const double offset = stream.NextUniform();
      const double phase = 2.0 * kPi * stream.NextUniform();
      const double position = sub_bin[j] + 0.5 + kFrequencyJitter * (offset - 0.5);
      const double omega = omega_min + (i + position / p.num_directions) * dw;
      const double direction = p.num_directions == 1
                                   ? p.mean_direction_rad
                                   : p.mean_direction_rad - kPi + (j + 0.5) * direction_width;
      const double energy =
          JonswapSpectrum(omega, p.significant_height_m, p.peak_period_s, p.peak_enhancement) * dw *
          weights[j];
      variance += energy;
      components_.push_back(Component{omega, WaveNumber(omega, gravity_mps2, p.water_depth_m),
                                      direction, std::sqrt(2.0 * energy), phase});
    }
  }
  if (!(variance > 0.0)) {  // e.g. a band far below omega_p, where S_J underflows to 0
    throw InputError(FormatInputError(
        "waves", "/max_frequency_factor", FormatNumber(p.max_frequency_factor),
        "a band [min_frequency_factor, max_frequency_factor] omega_p in which the spectrum "
        "holds energy"));
  }
  height_scale_ = 0.25 * p.significant_height_m / std::sqrt(variance);

  const int blocks = (static_cast<int>(components_.size()) + kTermBlock - 1) / kTermBlock;
  padded_components_ = blocks * kTermBlock;
  terms_.assign(static_cast<std::size_t>(kNumTermRows) * padded_components_, 0.0);
  const auto row = [&](TermRow r) { return terms_.data() + r * padded_components_; };
  std::fill_n(row(kDepthScale), padded_components_, 1.0);
  const double d = p.water_depth_m;
  for (int i = 0; i < static_cast<int>(components_.size()); ++i) {
    Component& c = components_[i];
    c.amplitude *= height_scale_;
    const double cos_theta = std::cos(c.direction), sin_theta = std::sin(c.direction);
    const double a_w = c.amplitude * c.omega, a_w2 = a_w * c.omega;
    const double two_kd = 2.0 * c.k * d;
    row(kKx)[i] = c.k * cos_theta;
    row(kKy)[i] = c.k * sin_theta;
    row(kOmega)[i] = c.omega;
    row(kPhase)[i] = c.phase;
    row(kK)[i] = c.k;
    row(kTwoKDepth)[i] = two_kd;
    row(kDepthScale)[i] = d > 0.0 ? 1.0 / -std::expm1(-two_kd) : 1.0;
    row(kVelocityNorth)[i] = a_w * cos_theta;
    row(kVelocityEast)[i] = a_w * sin_theta;
    row(kVelocityDown)[i] = a_w;
    row(kAccelerationNorth)[i] = a_w2 * cos_theta;
    row(kAccelerationEast)[i] = a_w2 * sin_theta;
    row(kAccelerationDown)[i] = a_w2;
  }
}

double WaveField::Elevation(double t, double x_m, double y_m) const {
  double eta = 0.0;
  const double *kx = term(kKx), *ky = term(kKy);
  for (int i = 0; i < num_components(); ++i) {
    const Component& c = components_[i];
    eta += c.amplitude * std::cos(kx[i] * x_m + ky[i] * y_m - c.omega * t + c.phase);
  }
  return eta;
}

void WaveField::AddAt(double t, const Vector3& p_E, Vector3* velocity_E,
                      Vector3* acceleration_E) const {
  using Block = Eigen::Array<double, kTermBlock, 1>;
  using Row = Eigen::Map<const Block>;
  const double x = p_E.x(), y = p_E.y();
  const double d = parameters_.water_depth_m;
  const bool deep = d == 0.0;
  // Depth below the mean surface, held at 0 above it (no stretching) and at d below the seabed.
  double z = std::max(p_E.z(), 0.0);
  if (!deep) z = std::min(z, d);
  double u_n = 0.0, u_e = 0.0, u_d = 0.0, a_n = 0.0, a_e = 0.0, a_d = 0.0;
  Block sin_chi, cos_chi;
  for (int o = 0; o < padded_components_; o += kTermBlock) {
    const auto at = [&](TermRow r) { return Row(term(r) + o); };
    const Block chi = at(kKx) * x + at(kKy) * y - at(kOmega) * t + at(kPhase);
    BlockSinCos(chi, &sin_chi, &cos_chi);
    const Block kz = at(kK) * z;
    const Block decay = (-kz).exp();
    Block horizontal = decay, vertical = decay;
    if (!deep) {
      // cosh(k (d - z)) / sinh(k d) and sinh(k (d - z)) / sinh(k d) without overflow.
      const Block image = (kz - at(kTwoKDepth)).exp();  // exp(-k (2 d - z)) <= exp(-k z)
      horizontal = (decay + image) * at(kDepthScale);
      vertical = (decay - image) * at(kDepthScale);
    }
    const Block h_cos = horizontal * cos_chi, h_sin = horizontal * sin_chi;
    u_n += (at(kVelocityNorth) * h_cos).sum();
    u_e += (at(kVelocityEast) * h_cos).sum();
    u_d -= (at(kVelocityDown) * vertical * sin_chi).sum();
    a_n += (at(kAccelerationNorth) * h_sin).sum();
    a_e += (at(kAccelerationEast) * h_sin).sum();
    a_d += (at(kAccelerationDown) * vertical * cos_chi).sum();
  }
  *velocity_E += Vector3(u_n, u_e, u_d);
  *acceleration_E += Vector3(a_n, a_e, a_d);
}

}  // namespace uvms
