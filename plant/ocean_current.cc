#include "plant/ocean_current.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "plant/json_reader.h"

namespace uvms {

namespace {

// Beyond this many nodes a grid is a typo (a step in ms read as s), not a study [-].
constexpr double kMaxNodes = 1e8;

// One number-valued key: its name in the JSON file, where it lives in the struct, and its bound
// with its unit. The one table behind parsing, to_json and ValidateOceanCurrentParameters.
struct NumberField {
  std::string_view key;
  double OceanCurrentParameters::*member;
  Range range;
};

constexpr std::array<NumberField, 11> kNumberFields{{
    {"mean_speed_mps", &OceanCurrentParameters::mean_speed_mps, Range::NonNegative("m/s")},
    {"speed_sigma_mps", &OceanCurrentParameters::speed_sigma_mps, Range::NonNegative("m/s")},
    {"speed_time_constant_s", &OceanCurrentParameters::speed_time_constant_s, Range::Positive("s")},
    {"mean_direction_rad", &OceanCurrentParameters::mean_direction_rad, Range::Any("rad")},
    {"direction_sigma_rad", &OceanCurrentParameters::direction_sigma_rad,
     Range::NonNegative("rad")},
    {"direction_time_constant_s", &OceanCurrentParameters::direction_time_constant_s,
     Range::Positive("s")},
    {"mean_vertical_angle_rad", &OceanCurrentParameters::mean_vertical_angle_rad,
     Range::Any("rad")},
    {"vertical_angle_sigma_rad", &OceanCurrentParameters::vertical_angle_sigma_rad,
     Range::NonNegative("rad")},
    {"vertical_angle_time_constant_s", &OceanCurrentParameters::vertical_angle_time_constant_s,
     Range::Positive("s")},
    {"grid_step_s", &OceanCurrentParameters::grid_step_s, Range::Positive("s")},
    {"max_speed_mps", &OceanCurrentParameters::max_speed_mps, Range::NonNegative("m/s")},
}};
constexpr std::string_view kEnabledKey = "enabled";

// "enabled" and then every number's key, in the table's order.
constexpr std::array<std::string_view, 1 + kNumberFields.size()> kKeys = [] {
  std::array<std::string_view, 1 + kNumberFields.size()> keys;
  keys[0] = kEnabledKey;
  for (std::size_t i = 0; i < kNumberFields.size(); ++i) keys[i + 1] = kNumberFields[i].key;
  return keys;
}();

std::string KeyPath(const std::string& json_path, std::string_view key) {
  return json_path + "/" + std::string(key);
}

// One step of the exactly discretised Gauss-Markov process, phi = exp(-h/T).
double GaussMarkovStep(double x, double mu, double sigma, double phi, double w) {
  return mu + phi * (x - mu) + sigma * std::sqrt(1.0 - phi * phi) * w;
}

}  // namespace

void ValidateOceanCurrentParameters(const OceanCurrentParameters& p, const std::string& source,
                                    const std::string& json_path) {
  for (const NumberField& field : kNumberFields) {
    CheckNumber(p.*field.member, field.range, source, KeyPath(json_path, field.key));
  }
  // The mean speed must be one the clamp lets through.
  CheckNumber(p.mean_speed_mps, Range::Closed(0.0, p.max_speed_mps, "m/s"), source,
              KeyPath(json_path, "mean_speed_mps"));
}

void to_json(nlohmann::json& j, const OceanCurrentParameters& p) {
  j = nlohmann::json::object();
  j[kEnabledKey] = p.enabled;
  for (const NumberField& field : kNumberFields) j[field.key] = p.*field.member;
}

OceanCurrentParameters ParseOceanCurrentParameters(const nlohmann::json& j,
                                                   const std::string& source,
                                                   const std::string& json_path) {
  const JsonReader in(j, source, json_path, kKeys);
  OceanCurrentParameters p;
  p.enabled = in.Boolean(kEnabledKey, p.enabled);
  for (const NumberField& field : kNumberFields) {
    p.*field.member = in.Number(field.key, p.*field.member, field.range);
  }
  ValidateOceanCurrentParameters(p, source, json_path);
  return p;
}

void from_json(const nlohmann::json& j, OceanCurrentParameters& parameters) {
  parameters = ParseOceanCurrentParameters(j, "<json>", "");
}

OceanCurrentParameters UniformCurrentParameters(double speed_mps, double direction_rad,
                                                double vertical_angle_rad) {
  OceanCurrentParameters p;
  p.enabled = true;
  p.mean_speed_mps = speed_mps;
  p.speed_sigma_mps = 0.0;
  p.mean_direction_rad = direction_rad;
  p.direction_sigma_rad = 0.0;
  p.mean_vertical_angle_rad = vertical_angle_rad;
  p.vertical_angle_sigma_rad = 0.0;
  p.max_speed_mps = std::max(p.max_speed_mps, speed_mps);
  return p;
}

Vector3 CurrentVelocityFromSpeedAndAngles(double speed_mps, double direction_rad,
                                          double vertical_angle_rad) {
  const double ca = std::cos(vertical_angle_rad);
  return speed_mps * Vector3(ca * std::cos(direction_rad), ca * std::sin(direction_rad),
                             std::sin(vertical_angle_rad));
}

OceanCurrent::OceanCurrent(const OceanCurrentParameters& parameters, double duration_s,
                           RandomStream stream)
    : parameters_(parameters), duration_s_(duration_s) {
  ValidateOceanCurrentParameters(parameters_, "ocean current", "");
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("OceanCurrent: duration must be finite and >= 0 s, got " +
                                FormatNumber(duration_s));
  }
  if (!parameters_.enabled) return;

  // Two margin nodes before 0 and after the end: one so that every node inside [0, duration] has
  // a central-difference slope, one more for an integrator probing a little past the end.
  h_ = parameters_.grid_step_s;
  const double intervals = std::ceil(duration_s / h_);
  if (intervals + 5.0 > kMaxNodes) {
    throw std::invalid_argument(
        "OceanCurrent: duration / grid_step_s = " + FormatNumber(duration_s / h_) + " exceeds " +
        FormatNumber(kMaxNodes) + " grid nodes");
  }
  constexpr int kMargin = 2;
  const int n = static_cast<int>(intervals) + 1 + 2 * kMargin;
  t0_ = -kMargin * h_;

  const OceanCurrentParameters& p = parameters_;
  const double phi_speed = std::exp(-h_ / p.speed_time_constant_s);
  const double phi_direction = std::exp(-h_ / p.direction_time_constant_s);
  const double phi_vertical = std::exp(-h_ / p.vertical_angle_time_constant_s);

  speed_.resize(n);
  direction_.resize(n);
  vertical_angle_.resize(n);
  velocity_E_.resize(n);
  slope_E_.resize(n);
  // Draw order is fixed (speed, direction, vertical angle per node) and part of the stream's
  // contract: it makes node k depend on the first 6(k + 1) words only.
  speed_[0] = p.mean_speed_mps + p.speed_sigma_mps * stream.NextNormal();
  direction_[0] = p.mean_direction_rad + p.direction_sigma_rad * stream.NextNormal();
  vertical_angle_[0] = p.mean_vertical_angle_rad + p.vertical_angle_sigma_rad * stream.NextNormal();
  for (int k = 1; k < n; ++k) {
    speed_[k] = GaussMarkovStep(speed_[k - 1], p.mean_speed_mps, p.speed_sigma_mps, phi_speed,
                                stream.NextNormal());
    direction_[k] = GaussMarkovStep(direction_[k - 1], p.mean_direction_rad, p.direction_sigma_rad,
                                    phi_direction, stream.NextNormal());
    vertical_angle_[k] =
        GaussMarkovStep(vertical_angle_[k - 1], p.mean_vertical_angle_rad,
                        p.vertical_angle_sigma_rad, phi_vertical, stream.NextNormal());
  }
  for (int k = 0; k < n; ++k) {
    const double speed = std::clamp(speed_[k], 0.0, p.max_speed_mps);
    velocity_E_[k] = CurrentVelocityFromSpeedAndAngles(speed, direction_[k], vertical_angle_[k]);
  }
  // One-sided slopes at the two end nodes; they lie in the margin, outside [0, duration].
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(k - 1, 0), hi = std::min(k + 1, n - 1);
    slope_E_[k] = (velocity_E_[hi] - velocity_E_[lo]) / ((hi - lo) * h_);
  }
}

CurrentSample OceanCurrent::Sample(double t) const {
  CurrentSample sample;
  if (!parameters_.enabled) return sample;
  const int n = num_nodes();
  const double t_last = t0_ + (n - 1) * h_;
  if (!(t > t0_)) {  // also catches NaN: hold the first node
    sample.velocity_E = velocity_E_.front();
    return sample;
  }
  if (t >= t_last) {
    sample.velocity_E = velocity_E_.back();
    return sample;
  }
  const double x = (t - t0_) / h_;
  const int k = std::min(static_cast<int>(x), n - 2);
  const double s = x - k;
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis on [t_k, t_k+1] and its derivative with respect to s.
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
  const double d00 = 6.0 * s2 - 6.0 * s, d10 = 3.0 * s2 - 4.0 * s + 1.0;
  const double d01 = -d00, d11 = 3.0 * s2 - 2.0 * s;
  const Vector3& v0 = velocity_E_[k];
  const Vector3& v1 = velocity_E_[k + 1];
  const Vector3& m0 = slope_E_[k];
  const Vector3& m1 = slope_E_[k + 1];
  sample.velocity_E = h00 * v0 + (h10 * h_) * m0 + h01 * v1 + (h11 * h_) * m1;
  sample.acceleration_E = (d00 / h_) * v0 + d10 * m0 + (d01 / h_) * v1 + d11 * m1;
  return sample;
}

}  // namespace uvms
