#include "plant/ocean_current.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "common/json_reader.h"
#include "plant/parameter_fields.h"

namespace uvms {

namespace {

// Beyond this many nodes a grid is a typo (a step in ms read as s), not a study [-].
constexpr double kMaxNodes = 1e8;

using Field = NumberField<OceanCurrentParameters>;

// The one table behind parsing, to_json and ValidateOceanCurrentParameters.
constexpr std::array<Field, 12> kCurrentFields{{
    {"mean_speed_mps", &OceanCurrentParameters::mean_speed_mps, Range::NonNegative("m/s"),
     "mean speed"},
    {"speed_sigma_mps", &OceanCurrentParameters::speed_sigma_mps, Range::NonNegative("m/s"),
     "standard deviation of the speed"},
    {"speed_time_constant_s", &OceanCurrentParameters::speed_time_constant_s, Range::Positive("s"),
     "time constant of the speed"},
    {"mean_direction_rad", &OceanCurrentParameters::mean_direction_rad, Range::Any("rad"),
     "mean direction in the horizontal plane"},
    {"direction_sigma_rad", &OceanCurrentParameters::direction_sigma_rad, Range::NonNegative("rad"),
     "standard deviation of the direction"},
    {"direction_time_constant_s", &OceanCurrentParameters::direction_time_constant_s,
     Range::Positive("s"), "time constant of the direction"},
    {"mean_vertical_angle_rad", &OceanCurrentParameters::mean_vertical_angle_rad, Range::Any("rad"),
     "mean vertical angle"},
    {"vertical_angle_sigma_rad", &OceanCurrentParameters::vertical_angle_sigma_rad,
     Range::NonNegative("rad"), "standard deviation of the vertical angle"},
    {"vertical_angle_time_constant_s", &OceanCurrentParameters::vertical_angle_time_constant_s,
     Range::Positive("s"), "time constant of the vertical angle"},
    {"grid_step_s", &OceanCurrentParameters::grid_step_s, Range::Positive("s"),
     "step of the grid the processes are drawn on"},
    {"max_speed_mps", &OceanCurrentParameters::max_speed_mps, Range::NonNegative("m/s"),
     "the speed is clipped to this"},
    // Absent when 0: published tables of first-order currents keep their bytes.
    {"acceleration_time_constant_s", &OceanCurrentParameters::acceleration_time_constant_s,
     Range::NonNegative("s"),
     "T_a > 0: second-order (integrated) Gauss-Markov processes of bandwidth 1/T_a; 0 keeps the "
     "first-order model",
     /*omitted_when_zero=*/true},
}};

// "enabled" and then every number's key, in the table's order.
constexpr auto kCurrentKeys = JoinKeys(std::array{kEnabledKey}, KeysOf(kCurrentFields));

// One step of the exactly discretised Gauss-Markov process, phi = exp(-h/T).
double GaussMarkovStep(double x, double mu, double sigma, double phi, double w) {
  return mu + phi * (x - mu) + sigma * std::sqrt(1.0 - phi * phi) * w;
}

// phi1(c) = (1 - e^{-c}) / c = int_0^1 e^{-c u} du, and psi(d) = (e^d - 1) / d, both 1 at 0 and
// accurate to an ulp or two near it through expm1.
double Phi1(double c) { return c == 0.0 ? 1.0 : -std::expm1(-c) / c; }
double Psi(double d) { return d == 0.0 ? 1.0 : std::expm1(d) / d; }

// J1 = int_0^1 e^{-2 beta u} p(u) du and J2 = int_0^1 e^{-2 beta u} p(u)^2 du with
// p(u) = (e^{D u} - 1) / D, summed as power series in u: for |D| <= 1 and beta <= 1 every
// exponent is at most 2 in modulus, and degree 40 leaves a remainder below 3^41 / 41! < 1e-30.
void SeriesJ(double beta, double d, double* j1, double* j2) {
  constexpr int kDegree = 40;
  std::array<double, kDegree + 1> f{}, p{}, fp{}, fpp{};
  f[0] = 1.0;  // e^{-2 beta u}
  p[1] = 1.0;  // (e^{D u} - 1) / D
  for (int k = 1; k <= kDegree; ++k) {
    f[k] = f[k - 1] * (-2.0 * beta) / k;
    if (k > 1) p[k] = p[k - 1] * d / k;
  }
  for (int n = 1; n <= kDegree; ++n) {
    for (int k = 1; k <= n; ++k) fp[n] += p[k] * f[n - k];
  }
  for (int n = 2; n <= kDegree; ++n) {
    for (int k = 1; k < n; ++k) fpp[n] += p[k] * fp[n - k];
  }
  *j1 = 0.0;
  *j2 = 0.0;
  for (int n = kDegree; n >= 1; --n) {  // smallest terms first
    *j1 += fp[n] / (n + 1);
    *j2 += fpp[n] / (n + 1);
  }
}

}  // namespace

SecondOrderGaussMarkovStep DiscretiseSecondOrderGaussMarkov(double sigma, double time_constant_s,
                                                            double acceleration_time_constant_s,
                                                            double h) {
  const double t = time_constant_s, ta = acceleration_time_constant_s;
  if (!(sigma >= 0.0 && std::isfinite(sigma)) || !(t > 0.0 && std::isfinite(t)) ||
      !(ta > 0.0 && std::isfinite(ta)) || !(h > 0.0 && h <= ta)) {
    throw std::invalid_argument(
        "DiscretiseSecondOrderGaussMarkov: expected sigma >= 0, T > 0, T_a > 0 and 0 < h <= T_a, "
        "got sigma = " +
        FormatNumber(sigma) + ", T = " + FormatNumber(t) + " s, T_a = " + FormatNumber(ta) +
        " s, h = " + FormatNumber(h) + " s");
  }
  const double a = 1.0 / t, b = 1.0 / ta;
  const double alpha = a * h, beta = b * h, d = beta - alpha;
  double j1 = 0.0, j2 = 0.0;
  if (std::abs(d) <= 1.0) {
    SeriesJ(beta, d, &j1, &j2);
  } else {  // alpha > 1 + beta: the differences below lose no more than a digit
    j1 = (Phi1(alpha + beta) - Phi1(2.0 * beta)) / d;
    j2 = (Phi1(2.0 * alpha) - 2.0 * Phi1(alpha + beta) + Phi1(2.0 * beta)) / (d * d);
  }
  // Q = q M with M = [h^3 J2, h^2 J1; h^2 J1, h phi1(2 beta)]; the factor of M is scaled by
  // sqrt(q) afterwards so that sigma = 0 gives L = 0 rather than 0/0.
  const double m11 = h * h * h * j2, m12 = h * h * j1, m22 = h * Phi1(2.0 * beta);
  const double l11 = std::sqrt(m11), l21 = m12 / l11;
  const double l22 = std::sqrt(m22 - l21 * l21);
  const double q = 2.0 * sigma * sigma * a * b * (a + b);  // 2 b s^2, s^2 = sigma^2 a (a + b)
  const double root_q = sigma * std::sqrt(2.0 * a * b * (a + b));

  SecondOrderGaussMarkovStep step;
  step.transition << std::exp(-alpha), h * std::exp(-beta) * Psi(d), 0.0, std::exp(-beta);
  step.noise_covariance << q * m11, q * m12, q * m12, q * m22;
  step.noise_factor << root_q * l11, 0.0, root_q * l21, root_q * l22;
  if (!(m11 > 0.0) || !step.transition.allFinite() || !step.noise_covariance.allFinite() ||
      !step.noise_factor.allFinite()) {
    throw std::invalid_argument(
        "DiscretiseSecondOrderGaussMarkov: not representable for T = " + FormatNumber(t) +
        " s, T_a = " + FormatNumber(ta) + " s, h = " + FormatNumber(h) + " s");
  }
  return step;
}

Eigen::Matrix2d SecondOrderGaussMarkovStationaryCovariance(double sigma, double time_constant_s,
                                                           double acceleration_time_constant_s) {
  const double a = 1.0 / time_constant_s, b = 1.0 / acceleration_time_constant_s;
  Eigen::Matrix2d p;
  p << 1.0, a, a, a * (a + b);
  return sigma * sigma * p;
}

void ValidateOceanCurrentParameters(const OceanCurrentParameters& p, const std::string& source,
                                    const std::string& json_path) {
  CheckNumbers(kCurrentFields, p, source, json_path);
  // The mean speed must be one the clamp lets through.
  CheckNumber(p.mean_speed_mps, Range::Closed(0.0, p.max_speed_mps, "m/s"), source,
              FieldPath(json_path, "mean_speed_mps"));
  // The second-order model: the spline follows the C1 path between nodes only where the grid
  // resolves the acceleration, whose spectrum falls off above 1/min(T, T_a) (the spectrum is
  // symmetric in 1/T and 1/T_a), so h <= T_a / 10 and h <= T / 10 for every process.
  const double ta = p.acceleration_time_constant_s;
  if (ta == 0.0) return;
  for (const Field& field : kCurrentFields) {
    const bool resolved = field.member == &OceanCurrentParameters::acceleration_time_constant_s ||
                          field.member == &OceanCurrentParameters::speed_time_constant_s ||
                          field.member == &OceanCurrentParameters::direction_time_constant_s ||
                          field.member == &OceanCurrentParameters::vertical_angle_time_constant_s;
    const double time_s = p.*field.member;
    if (!resolved || p.grid_step_s <= time_s / 10.0) continue;
    const Range step{.lower = 0.0, .upper = time_s / 10.0, .lower_open = true, .unit = "s"};
    std::string expected = step.Describe() + ", at most " + std::string(field.key) + " / 10 with " +
                           std::string(field.key) + " = " + FormatNumber(time_s) + " s";
    if (field.member != &OceanCurrentParameters::acceleration_time_constant_s) {
      expected += " (acceleration_time_constant_s = " + FormatNumber(ta) + " s > 0)";
    }
    throw InputError(FormatInputError(source, FieldPath(json_path, "grid_step_s"),
                                      FormatNumber(p.grid_step_s), expected));
  }
}

void to_json(nlohmann::json& j, const OceanCurrentParameters& p) {
  j = nlohmann::json::object();
  j[kEnabledKey] = p.enabled;
  WriteNumbers(kCurrentFields, p, j);
}

OceanCurrentParameters ParseOceanCurrentParameters(const nlohmann::json& j,
                                                   const std::string& source,
                                                   const std::string& json_path) {
  const JsonReader in(j, source, json_path, kCurrentKeys);
  OceanCurrentParameters p;
  p.enabled = in.Boolean(kEnabledKey, p.enabled);
  ReadNumbers(in, kCurrentFields, &p);
  ValidateOceanCurrentParameters(p, source, json_path);
  return p;
}

void from_json(const nlohmann::json& j, OceanCurrentParameters& parameters) {
  parameters = ParseOceanCurrentParameters(j, "<json>", "");
}

InputObject OceanCurrentInputObject() {
  const OceanCurrentParameters defaults;
  InputObject object = EnabledInputObject(
      "current",
      "the Gauss-Markov ocean current (docs/ocean_current.md), drawn per trial from the "
      "ocean_current stream of (seed, trial)",
      defaults.enabled, "the current is on");
  AppendInputKeys(kCurrentFields, defaults, &object.keys);
  return object;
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

  speed_.resize(n);
  direction_.resize(n);
  vertical_angle_.resize(n);
  velocity_E_.resize(n);
  slope_E_.resize(n);
  if (parameters_.acceleration_time_constant_s == 0.0) {
    DrawFirstOrder(stream, n);
  } else {
    DrawSecondOrder(stream, n);
  }
}

void OceanCurrent::DrawFirstOrder(RandomStream& stream, int n) {
  const OceanCurrentParameters& p = parameters_;
  const double phi_speed = std::exp(-h_ / p.speed_time_constant_s);
  const double phi_direction = std::exp(-h_ / p.direction_time_constant_s);
  const double phi_vertical = std::exp(-h_ / p.vertical_angle_time_constant_s);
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

void OceanCurrent::DrawSecondOrder(RandomStream& stream, int n) {
  const OceanCurrentParameters& p = parameters_;
  const double ta = p.acceleration_time_constant_s;
  struct Process {
    double mu, sigma, time_constant_s;
    std::vector<double>* value;
    std::vector<double>* rate;
    SecondOrderGaussMarkovStep step{};
    Eigen::Vector2d z = Eigen::Vector2d::Zero();  // [x - mu, y]
  };
  speed_rate_.resize(n);
  direction_rate_.resize(n);
  vertical_angle_rate_.resize(n);
  std::array<Process, 3> processes{{
      {p.mean_speed_mps, p.speed_sigma_mps, p.speed_time_constant_s, &speed_, &speed_rate_},
      {p.mean_direction_rad, p.direction_sigma_rad, p.direction_time_constant_s, &direction_,
       &direction_rate_},
      {p.mean_vertical_angle_rad, p.vertical_angle_sigma_rad, p.vertical_angle_time_constant_s,
       &vertical_angle_, &vertical_angle_rate_},
  }};
  for (Process& x : processes) {
    x.step = DiscretiseSecondOrderGaussMarkov(x.sigma, x.time_constant_s, ta, h_);
  }
  // Draw order: per node, speed, direction, vertical angle, each w1 then w2 (12 words a node).
  for (int k = 0; k < n; ++k) {
    for (Process& x : processes) {
      const double w1 = stream.NextNormal();
      const double w2 = stream.NextNormal();
      if (k == 0) {  // the stationary law: Cholesky factor of sigma^2 [1, a; a, a (a + b)]
        const double a = 1.0 / x.time_constant_s, b = 1.0 / ta;
        x.z = x.sigma * Eigen::Vector2d(w1, a * w1 + std::sqrt(a * b) * w2);
      } else {
        x.z = x.step.transition * x.z + x.step.noise_factor * Eigen::Vector2d(w1, w2);
      }
      (*x.value)[k] = x.mu + x.z[0];
      (*x.rate)[k] = -x.z[0] / x.time_constant_s + x.z[1];
    }
  }
  // The exact slopes, d/dt [V u(beta, alpha)], with V_dot = 0 where the speed is clamped.
  for (int k = 0; k < n; ++k) {
    const bool clamped = speed_[k] < 0.0 || speed_[k] > p.max_speed_mps;
    const double speed = std::clamp(speed_[k], 0.0, p.max_speed_mps);
    const double speed_rate = clamped ? 0.0 : speed_rate_[k];
    const double cb = std::cos(direction_[k]), sb = std::sin(direction_[k]);
    const double ca = std::cos(vertical_angle_[k]), sa = std::sin(vertical_angle_[k]);
    const Vector3 u(ca * cb, ca * sb, sa);
    const Vector3 du_dbeta(-ca * sb, ca * cb, 0.0);
    const Vector3 du_dalpha(-sa * cb, -sa * sb, ca);
    velocity_E_[k] = CurrentVelocityFromSpeedAndAngles(speed, direction_[k], vertical_angle_[k]);
    slope_E_[k] = speed_rate * u +
                  speed * (direction_rate_[k] * du_dbeta + vertical_angle_rate_[k] * du_dalpha);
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
