// The Gauss-Markov ocean current (plant/ocean_current.h): the statistics of the exact
// discretisation against theory, reproducibility, continuity of the interpolated velocity and
// acceleration, and the parameter file format.
//
// Theory for x_{k+1} = mu + phi (x_k - mu) + sigma sqrt(1 - phi^2) w_k, phi = exp(-h/T), started
// from the stationary law, over n samples (Priestley 1981, Spectral Analysis and Time Series,
// sec. 5.3): the sample mean has standard error sigma sqrt((1 + phi) / ((1 - phi) n)), the sample
// variance sigma^2 sqrt(2 (1 + phi^2) / ((1 - phi^2) n)), and the lag-one autocorrelation
// (Bartlett) sqrt((1 - phi^2) / n). Every statistical check allows k = 4 standard errors.

#include "plant/ocean_current.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/input_error_message.h"

namespace uvms {
namespace ocean_current_test {
namespace {

constexpr double kSigmas = 4.0;

struct SeriesStatistics {
  double mean, variance, lag_one;
};
SeriesStatistics Statistics(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double mean = 0;
  for (double v : x) mean += v;
  mean /= n;
  double c0 = 0, c1 = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    c0 += (x[k] - mean) * (x[k] - mean);
    if (k > 0) c1 += (x[k] - mean) * (x[k - 1] - mean);
  }
  return {mean, c0 / n, c1 / c0};
}

void ExpectGaussMarkov(const std::vector<double>& x, double mu, double sigma, double h, double T,
                       const char* what) {
  const double n = static_cast<double>(x.size());
  const double phi = std::exp(-h / T);
  const SeriesStatistics s = Statistics(x);
  EXPECT_NEAR(s.mean, mu, kSigmas * sigma * std::sqrt((1 + phi) / ((1 - phi) * n))) << what;
  EXPECT_NEAR(s.variance, sigma * sigma,
              kSigmas * sigma * sigma * std::sqrt(2 * (1 + phi * phi) / ((1 - phi * phi) * n)))
      << what;
  EXPECT_NEAR(s.lag_one, phi, kSigmas * std::sqrt((1 - phi * phi) / n)) << what;
}

OceanCurrentParameters VaryingParameters() {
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
  p.grid_step_s = 1.0;
  p.max_speed_mps = 10.0;  // far above the process: no clamping to bias the statistics
  return p;
}

TEST(OceanCurrentTest, ProcessStatisticsMatchTheory) {
  const OceanCurrentParameters p = VaryingParameters();
  const OceanCurrent current(p, 400000.0, RandomStream(11, 0, RandomPurpose::kOceanCurrent));
  ASSERT_GT(current.num_nodes(), 400000);
  ExpectGaussMarkov(current.node_speed_mps(), p.mean_speed_mps, p.speed_sigma_mps, p.grid_step_s,
                    p.speed_time_constant_s, "speed");
  ExpectGaussMarkov(current.node_direction_rad(), p.mean_direction_rad, p.direction_sigma_rad,
                    p.grid_step_s, p.direction_time_constant_s, "direction");
  ExpectGaussMarkov(current.node_vertical_angle_rad(), p.mean_vertical_angle_rad,
                    p.vertical_angle_sigma_rad, p.grid_step_s, p.vertical_angle_time_constant_s,
                    "vertical angle");
}

TEST(OceanCurrentTest, StartsFromTheStationaryLaw) {
  // The first node across many trials: N(mu, sigma^2), not mu.
  const OceanCurrentParameters p = VaryingParameters();
  constexpr int kTrials = 4000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kTrials; ++i) {
    const OceanCurrent current(p, 1.0, RandomStream(3, i, RandomPurpose::kOceanCurrent));
    const double v = current.node_speed_mps().front();
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / kTrials, variance = sum2 / kTrials - mean * mean;
  const double s2 = p.speed_sigma_mps * p.speed_sigma_mps;
  EXPECT_NEAR(mean, p.mean_speed_mps, kSigmas * p.speed_sigma_mps / std::sqrt(kTrials));
  EXPECT_NEAR(variance, s2, kSigmas * s2 * std::sqrt(2.0 / kTrials));
}

TEST(OceanCurrentTest, SameKeyGivesTheSameCurrent) {
  const OceanCurrentParameters p = VaryingParameters();
  const OceanCurrent a(p, 100.0, RandomStream(5, 2, RandomPurpose::kOceanCurrent));
  const OceanCurrent b(p, 100.0, RandomStream(5, 2, RandomPurpose::kOceanCurrent));
  const OceanCurrent other_trial(p, 100.0, RandomStream(5, 3, RandomPurpose::kOceanCurrent));
  EXPECT_EQ(a.node_speed_mps(), b.node_speed_mps());
  EXPECT_NE(a.node_speed_mps(), other_trial.node_speed_mps());
  for (double t = 0.0; t < 100.0; t += 0.37) {
    const CurrentSample sa = a.Sample(t), sb = b.Sample(t);
    ASSERT_EQ(sa.velocity_E, sb.velocity_E) << t;
    ASSERT_EQ(sa.acceleration_E, sb.acceleration_E) << t;
  }
  // A shorter trial sees the same current over its duration: node k depends on the stream's
  // first words only.
  const OceanCurrent shorter(p, 50.0, RandomStream(5, 2, RandomPurpose::kOceanCurrent));
  EXPECT_EQ(shorter.Sample(31.4).velocity_E, a.Sample(31.4).velocity_E);
}

TEST(OceanCurrentTest, InterpolatesTheNodes) {
  OceanCurrentParameters p = VaryingParameters();
  p.grid_step_s = 0.1;
  const OceanCurrent current(p, 20.0, RandomStream(1, 1, RandomPurpose::kOceanCurrent));
  for (int k = 0; k < current.num_nodes() - 1; ++k) {
    const double t = current.first_node_time_s() + k * p.grid_step_s;
    EXPECT_LT((current.Sample(t).velocity_E - current.node_velocity_E()[k]).norm(), 1e-14) << k;
  }
  // The speed of a node is clamp(V, 0, max) and its direction the angles'.
  const int k = 50;
  const Vector3 v = current.node_velocity_E()[k];
  EXPECT_NEAR(v.norm(), current.node_speed_mps()[k], 1e-15);
  EXPECT_EQ(v, CurrentVelocityFromSpeedAndAngles(current.node_speed_mps()[k],
                                                 current.node_direction_rad()[k],
                                                 current.node_vertical_angle_rad()[k]));
}

TEST(OceanCurrentTest, VelocityAndAccelerationAreContinuous) {
  OceanCurrentParameters p = VaryingParameters();
  p.grid_step_s = 0.1;
  p.speed_time_constant_s = 1.0;  // a fast, rough process makes any jump visible
  const OceanCurrent current(p, 30.0, RandomStream(2, 0, RandomPurpose::kOceanCurrent));
  double max_acceleration = 0.0;
  for (int k = 0; k < current.num_nodes(); ++k) {
    max_acceleration = std::max(
        max_acceleration,
        current.Sample(current.first_node_time_s() + k * p.grid_step_s).acceleration_E.norm());
  }
  ASSERT_GT(max_acceleration, 0.01);
  // Either side of every node inside [0, duration]: the left limit comes from the previous
  // interval's polynomial, the right from the next one.
  const double delta = 1e-9;
  for (int k = 3; k < current.num_nodes() - 3; ++k) {
    const double t = current.first_node_time_s() + k * p.grid_step_s;
    const CurrentSample left = current.Sample(t - delta), right = current.Sample(t + delta);
    // Differences of O(delta) times the next derivative: about 1e-9 (v) and 1e-7 (a) at most.
    EXPECT_LT((left.velocity_E - right.velocity_E).norm(), 1e-8) << "node " << k;
    EXPECT_LT((left.acceleration_E - right.acceleration_E).norm(), 1e-6 * (1 + max_acceleration))
        << "node " << k;
  }
}

TEST(OceanCurrentTest, AccelerationIsTheDerivativeOfVelocity) {
  OceanCurrentParameters p = VaryingParameters();
  p.grid_step_s = 0.1;
  p.speed_time_constant_s = 1.0;
  const OceanCurrent current(p, 30.0, RandomStream(4, 0, RandomPurpose::kOceanCurrent));
  RandomStream times(4, 1, RandomPurpose::kTuning);
  for (int i = 0; i < 500; ++i) {
    // Inside an interval, at least 2 ms from its nodes: there the spline is one cubic and the
    // fourth-order central difference (h = eps^(1/5)) is exact up to rounding. Across a node the
    // second derivative of a C1 spline jumps, which a difference stencil cannot resolve; the
    // continuity test above covers the nodes.
    const int interval = static_cast<int>(300 * times.NextUniform());
    const double t = (interval + 0.02 + 0.96 * times.NextUniform()) * p.grid_step_s;
    const double h = 7.4e-4;
    const Vector3 derivative =
        (8.0 * (current.Sample(t + h).velocity_E - current.Sample(t - h).velocity_E) -
         (current.Sample(t + 2 * h).velocity_E - current.Sample(t - 2 * h).velocity_E)) /
        (12.0 * h);
    const Vector3 a = current.Sample(t).acceleration_E;
    EXPECT_LT((derivative - a).norm(), 1e-9 * (1.0 + a.norm())) << "t = " << t;
  }
}

TEST(OceanCurrentTest, UniformCurrentIsConstant) {
  const OceanCurrentParameters p = UniformCurrentParameters(0.4, 0.5, 0.1);
  const OceanCurrent current(p, 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  const Vector3 expected = CurrentVelocityFromSpeedAndAngles(0.4, 0.5, 0.1);
  for (double t : {-1.0, 0.0, 0.05, 3.3, 10.0, 11.0}) {
    const CurrentSample s = current.Sample(t);
    EXPECT_LT((s.velocity_E - expected).norm(), 1e-15) << t;
    EXPECT_LT(s.acceleration_E.norm(), 1e-15) << t;
  }
  EXPECT_NEAR(expected.norm(), 0.4, 1e-15);
  EXPECT_NEAR(expected.z(), 0.4 * std::sin(0.1), 1e-15);  // positive alpha: downwards in NED
}

TEST(OceanCurrentTest, DisabledCurrentIsStillWater) {
  OceanCurrentParameters p = VaryingParameters();
  p.enabled = false;
  const OceanCurrent current(p, 10.0, RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  EXPECT_EQ(current.Sample(3.0).velocity_E, Vector3::Zero());
  EXPECT_EQ(current.Sample(3.0).acceleration_E, Vector3::Zero());
}

TEST(OceanCurrentTest, SpeedIsClamped) {
  OceanCurrentParameters p = VaryingParameters();
  p.mean_speed_mps = 0.05;
  p.speed_sigma_mps = 0.2;  // often negative, often above the bound
  p.max_speed_mps = 0.2;
  const OceanCurrent current(p, 2000.0, RandomStream(6, 0, RandomPurpose::kOceanCurrent));
  int clamped_low = 0, clamped_high = 0;
  for (int k = 0; k < current.num_nodes(); ++k) {
    const double speed = current.node_velocity_E()[k].norm();
    EXPECT_LE(speed, p.max_speed_mps + 1e-15);
    clamped_low += current.node_speed_mps()[k] < 0.0;
    clamped_high += current.node_speed_mps()[k] > p.max_speed_mps;
    if (current.node_speed_mps()[k] < 0.0) {
      EXPECT_EQ(speed, 0.0);
    }
  }
  EXPECT_GT(clamped_low, 0);
  EXPECT_GT(clamped_high, 0);
}

TEST(OceanCurrentTest, SampleAllocatesNothing) {
  const OceanCurrent current(VaryingParameters(), 100.0,
                             RandomStream(1, 0, RandomPurpose::kOceanCurrent));
  double sink = 0.0;
  testing::NoAllocationScope scope;
  for (double t = -5.0; t < 105.0; t += 0.01) sink += current.Sample(t).acceleration_E.x();
  EXPECT_EQ(scope.Allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(OceanCurrentTest, RejectsBadDurations) {
  EXPECT_THROW(OceanCurrent(VaryingParameters(), -1.0, RandomStream(1, 0, {})),
               std::invalid_argument);
  OceanCurrentParameters p = VaryingParameters();
  p.grid_step_s = 1e-9;
  EXPECT_THROW(OceanCurrent(p, 1000.0, RandomStream(1, 0, {})), std::invalid_argument);
}

// --- The parameter file format.

TEST(OceanCurrentParametersTest, JsonRoundTrips) {
  const OceanCurrentParameters p = VaryingParameters();
  const nlohmann::json j = p;
  EXPECT_EQ(j.at("mean_speed_mps"), 0.5);
  EXPECT_EQ(j.get<OceanCurrentParameters>(), p);
}

TEST(OceanCurrentParametersTest, MissingKeysTakeDefaults) {
  const auto p = nlohmann::json::parse(R"({"enabled": true, "mean_speed_mps": 0.7})")
                     .get<OceanCurrentParameters>();
  OceanCurrentParameters expected;
  expected.enabled = true;
  expected.mean_speed_mps = 0.7;
  EXPECT_EQ(p, expected);
}

std::string ParseError(const std::string& text) {
  return InputErrorMessage(
      [&] {
        ParseOceanCurrentParameters(nlohmann::json::parse(text), "study.json",
                                    "/disturbances/current");
      },
      "no error");
}

TEST(OceanCurrentParametersTest, RejectsBadInputNamingKeyValueAndBound) {
  // {input, the whole message}
  const std::pair<const char*, const char*> kCases[] = {
      {R"({"speed_sigma_mps": -0.1})",
       "study.json: /disturbances/current/speed_sigma_mps: -0.1: expected a finite number "
       ">= 0 [m/s]"},
      {R"({"grid_step_s": 0})",
       "study.json: /disturbances/current/grid_step_s: 0: expected a finite number > 0 [s]"},
      {R"({"mean_direction_rad": "north"})",
       "study.json: /disturbances/current/mean_direction_rad: \"north\": expected a finite "
       "number [rad]"},
      {R"({"mean_sped_mps": 1})",
       "study.json: /disturbances/current/mean_sped_mps: 1: expected one of the keys: "
       "enabled, mean_speed_mps, speed_sigma_mps, speed_time_constant_s, "
       "mean_direction_rad, direction_sigma_rad, direction_time_constant_s, "
       "mean_vertical_angle_rad, vertical_angle_sigma_rad, vertical_angle_time_constant_s, "
       "grid_step_s, max_speed_mps, acceleration_time_constant_s; did you mean "
       "\"mean_speed_mps\"?"},
      {R"({"enabled": 1})", "study.json: /disturbances/current/enabled: 1: expected true or false"},
      {R"({"mean_speed_mps": "fast"})",
       "study.json: /disturbances/current/mean_speed_mps: \"fast\": expected a finite "
       "number >= 0 [m/s]"},
      {R"({"mean_speed_mps": true})",
       "study.json: /disturbances/current/mean_speed_mps: true: expected a finite number "
       ">= 0 [m/s]"},
      {R"({"mean_speed_mps": 3, "max_speed_mps": 2})",
       "study.json: /disturbances/current/mean_speed_mps: 3: expected a finite number in "
       "[0, 2] [m/s]"},
      {R"([1, 2])", "study.json: /disturbances/current: [1,2]: expected an object"},
  };
  for (const auto& [input, message] : kCases) EXPECT_EQ(ParseError(input), message) << input;
}

TEST(OceanCurrentParametersTest, ValuesBuiltInCodeMeetTheFileBounds) {
  OceanCurrentParameters p;
  p.direction_time_constant_s = std::numeric_limits<double>::infinity();
  try {
    OceanCurrent(p, 1.0, RandomStream(1, 0, {}));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "ocean current: /direction_time_constant_s: inf: expected a finite number > 0 [s]");
  }
}

// The echo in result tables: every key, numbers as JSON floats.
TEST(OceanCurrentParametersTest, DefaultsWriteTheSameJsonAsEver) {
  EXPECT_EQ(nlohmann::json(OceanCurrentParameters{}).dump(),
            R"({"direction_sigma_rad":0.1,"direction_time_constant_s":120.0,"enabled":false,)"
            R"("grid_step_s":0.1,"max_speed_mps":2.0,"mean_direction_rad":0.0,)"
            R"("mean_speed_mps":0.3,"mean_vertical_angle_rad":0.0,"speed_sigma_mps":0.05,)"
            R"("speed_time_constant_s":60.0,"vertical_angle_sigma_rad":0.02,)"
            R"("vertical_angle_time_constant_s":120.0})");
}

}  // namespace
}  // namespace ocean_current_test
}  // namespace uvms
