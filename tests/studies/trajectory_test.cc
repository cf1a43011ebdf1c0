#include "studies/reference/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "common/input_error.h"
#include "tests/support/allocation_counter.h"

namespace uvms {
namespace trajectory_test {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The paper's arm has 2 joints; the n = 4 cases read for plant/models/bluerov2_alpha5.json's arm.
Trajectory Parse(const json& j, int num_joints = 2) {
  return Trajectory::FromJson(j, num_joints, "study.json");
}

// Central differences with the scaled step h = eps^(1/3) max(1, |t|), whose truncation and
// rounding errors are both O(eps^(2/3)) (Crocoddyl NumDiff; Nocedal & Wright 2006, eq. 8.9);
// the tolerance eps^(1/3) max(1, |f'|) leaves a wide margin above that.
void ExpectDerivativesMatchFiniteDifferences(const Trajectory& trajectory, double t) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double h = std::cbrt(eps) * std::max(1.0, std::abs(t));
  const Reference p = trajectory.Evaluate(t);
  const Reference plus = trajectory.Evaluate(t + h);
  const Reference minus = trajectory.Evaluate(t - h);
  const DofVector velocity_fd = (plus.xi_d - minus.xi_d) / (2.0 * h);
  const DofVector acceleration_fd = (plus.xi_d_dot - minus.xi_d_dot) / (2.0 * h);
  ASSERT_EQ(p.xi_d.size(), kVehicleDof + trajectory.num_joints());
  for (int i = 0; i < p.xi_d.size(); ++i) {
    EXPECT_NEAR(p.xi_d_dot[i], velocity_fd[i],
                std::cbrt(eps) * std::max(1.0, std::abs(p.xi_d_dot[i])))
        << trajectory.type() << " dof " << i << " t " << t;
    EXPECT_NEAR(p.xi_d_ddot[i], acceleration_fd[i],
                std::cbrt(eps) * std::max(1.0, std::abs(p.xi_d_ddot[i])))
        << trajectory.type() << " dof " << i << " t " << t;
  }
}

DofVector Xi(double x, double y, double z, double phi, double theta, double psi, double q1,
             double q2) {
  DofVector xi(8);
  xi << x, y, z, phi, theta, psi, q1, q2;
  return xi;
}

TEST(HelixTest, DefaultIsThePapersHelix) {
  // Seed paper, Section 4: x = 4 cos(0.04 pi t), y = 4 sin(0.04 pi t), z = 0.5 t, attitude 0,
  // q = (10, 20) deg.
  const Trajectory helix;
  EXPECT_EQ(helix.type(), "helix");
  for (double t : {0.0, 3.7, 12.5, 50.0, 99.9}) {
    const Reference p = helix.Evaluate(t);
    const double w = 0.04 * kPi;
    EXPECT_NEAR(p.xi_d[0], 4.0 * std::cos(w * t), 1e-14);
    EXPECT_NEAR(p.xi_d[1], 4.0 * std::sin(w * t), 1e-14);
    EXPECT_NEAR(p.xi_d[2], 0.5 * t, 1e-14);
    EXPECT_EQ(p.xi_d.segment<3>(3), Vector3::Zero());
    EXPECT_NEAR(p.xi_d[6], 10.0 * kDeg, 1e-16);
    EXPECT_NEAR(p.xi_d[7], 20.0 * kDeg, 1e-16);
    EXPECT_NEAR(p.xi_d_dot[0], -4.0 * w * std::sin(w * t), 1e-14);
    EXPECT_NEAR(p.xi_d_dot[1], 4.0 * w * std::cos(w * t), 1e-14);
    EXPECT_EQ(p.xi_d_dot[2], 0.5);
    EXPECT_NEAR(p.xi_d_ddot[0], -4.0 * w * w * std::cos(w * t), 1e-14);
    EXPECT_EQ(p.xi_d_ddot[2], 0.0);
    EXPECT_EQ(p.xi_d_dot.tail<5>().norm() + p.xi_d_ddot.tail<6>().norm(), 0.0);
  }
  // A quarter turn (12.5 s) reaches (0, 4, 6.25) m; the speed along the circle is r omega.
  const Reference quarter = helix.Evaluate(12.5);
  EXPECT_NEAR(quarter.xi_d[0], 0.0, 1e-14);
  EXPECT_NEAR(quarter.xi_d[1], 4.0, 1e-14);
  EXPECT_NEAR(quarter.xi_d[2], 6.25, 1e-14);
  EXPECT_NEAR(quarter.xi_d_dot.head<2>().norm(), 4.0 * 0.04 * kPi, 1e-14);
  EXPECT_NEAR(quarter.xi_d_ddot.head<2>().norm(), 4.0 * std::pow(0.04 * kPi, 2), 1e-15);
}

TEST(HelixTest, ParametersAndDerivatives) {
  const Trajectory helix = Parse({{"type", "helix"},
                                  {"radius_m", 2.5},
                                  {"period_s", 20},
                                  {"descent_rate_mps", -0.1},
                                  {"center_m", {1.0, -2.0, 3.0}},
                                  {"attitude_rad", {0.1, -0.2, 1.5}},
                                  {"joints_rad", {0.3, -0.4}}});
  const Reference p = helix.Evaluate(5.0);  // a quarter turn
  EXPECT_NEAR(p.xi_d[0], 1.0, 1e-14);
  EXPECT_NEAR(p.xi_d[1], 0.5, 1e-14);
  EXPECT_NEAR(p.xi_d[2], 2.5, 1e-14);
  EXPECT_EQ(p.xi_d.tail<5>(), Xi(0, 0, 0, 0.1, -0.2, 1.5, 0.3, -0.4).tail<5>());
  for (double t : {0.0, 1.3, 7.0, 42.0, 100.0}) ExpectDerivativesMatchFiniteDifferences(helix, t);
}

TEST(SetpointTest, StepsAtTheStepTime) {
  const Trajectory step =
      Parse({{"type", "setpoint"},
             {"step_time_s", 2.0},
             {"initial", {{"position_m", {1, 2, 3}}}},
             {"target", {{"attitude_rad", {0.1, 0.2, 0.3}}, {"joints_rad", {0.5, 0.6}}}}});
  EXPECT_EQ(step.Evaluate(1.999).xi_d, Xi(1, 2, 3, 0, 0, 0, 0, 0));
  EXPECT_EQ(step.Evaluate(2.0).xi_d, Xi(0, 0, 0, 0.1, 0.2, 0.3, 0.5, 0.6));
  EXPECT_EQ(step.Evaluate(50.0).xi_d, Xi(0, 0, 0, 0.1, 0.2, 0.3, 0.5, 0.6));
  for (double t : {0.0, 1.0, 2.0, 3.0}) {
    EXPECT_EQ(step.Evaluate(t).xi_d_dot, DofVector::Zero(8));
    EXPECT_EQ(step.Evaluate(t).xi_d_ddot, DofVector::Zero(8));
  }
}

TEST(WaypointTest, PassesThroughWaypointsAtRest) {
  const json j = {{"type", "waypoints"},
                  {"waypoints",
                   {{{"time_s", 1.0}, {"position_m", {0, 0, 0}}, {"joints_rad", {0.1, 0.2}}},
                    {{"time_s", 5.0}, {"position_m", {2, -1, 3}}, {"attitude_rad", {0, 0.3, 1}}},
                    {{"time_s", 6.5}, {"position_m", {2, 4, 3}}, {"joints_rad", {-0.5, 0.7}}}}}};
  const Trajectory path = Parse(j);
  const auto& waypoints = std::get<WaypointTrajectory>(path.kind()).waypoints;
  ASSERT_EQ(waypoints.size(), 3u);
  for (const auto& w : waypoints) {
    const Reference p = path.Evaluate(w.time_s);
    EXPECT_LT((p.xi_d - w.xi).norm(), 1e-14) << w.time_s;
    EXPECT_LT(p.xi_d_dot.norm(), 1e-14) << w.time_s;
    EXPECT_LT(p.xi_d_ddot.norm(), 1e-14) << w.time_s;
    // Just before the waypoint, the segment that ends there arrives at rest too.
    const Reference before = path.Evaluate(w.time_s - 1e-9);
    EXPECT_LT((before.xi_d - w.xi).norm(), 1e-12) << w.time_s;
    EXPECT_LT(before.xi_d_dot.norm(), 1e-12) << w.time_s;
    EXPECT_LT(before.xi_d_ddot.norm(), 1e-6) << w.time_s;
  }
  // Rests at the ends.
  EXPECT_EQ(path.Evaluate(0.0).xi_d, waypoints.front().xi);
  EXPECT_EQ(path.Evaluate(100.0).xi_d, waypoints.back().xi);
  // Mid-segment, the minimum-jerk shape is at half way with its peak speed 15/8 d / T.
  const Reference mid = path.Evaluate(3.0);
  const DofVector delta = waypoints[1].xi - waypoints[0].xi;
  EXPECT_LT((mid.xi_d - (waypoints[0].xi + 0.5 * delta)).norm(), 1e-14);
  EXPECT_LT((mid.xi_d_dot - 15.0 / 8.0 * delta / 4.0).norm(), 1e-14);
  EXPECT_LT(mid.xi_d_ddot.norm(), 1e-14);
  for (double t : {1.2, 2.0, 3.3, 4.9, 5.4, 6.0}) ExpectDerivativesMatchFiniteDifferences(path, t);
}

TEST(WaypointTest, SingleWaypointIsConstant) {
  const Trajectory one =
      Parse({{"type", "waypoints"}, {"waypoints", {{{"time_s", 0}, {"position_m", {1, 1, 1}}}}}});
  EXPECT_EQ(one.Evaluate(-1.0).xi_d, Xi(1, 1, 1, 0, 0, 0, 0, 0));
  EXPECT_EQ(one.Evaluate(3.0).xi_d, Xi(1, 1, 1, 0, 0, 0, 0, 0));
  EXPECT_EQ(one.Evaluate(3.0).xi_d_dot, DofVector::Zero(8));
}

TEST(TrajectoryTest, EvaluateAllocatesNothing) {
  const Trajectory helix;
  const Trajectory path = Parse({{"type", "waypoints"},
                                 {"waypoints",
                                  {{{"time_s", 0}},
                                   {{"time_s", 1}, {"position_m", {1, 0, 0}}},
                                   {{"time_s", 3}, {"position_m", {1, 2, 0}}}}}});
  const Trajectory step = Parse({{"type", "setpoint"}, {"step_time_s", 1}});
  double sink = 0.0;
  testing::NoAllocationScope scope;
  for (double t = 0.0; t < 4.0; t += 0.01) {
    sink += helix.Evaluate(t).xi_d_ddot.sum() + path.Evaluate(t).xi_d_dot.sum() +
            step.Evaluate(t).xi_d.sum();
  }
  EXPECT_EQ(scope.Allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(TrajectoryTest, JsonEchoFillsDefaultsAndRoundTrips) {
  const json echo = ToJson(Parse(json::object()));
  EXPECT_EQ(echo, json::parse(R"({"type": "helix", "radius_m": 4.0, "period_s": 50.0,
      "descent_rate_mps": 0.5, "center_m": [0.0, 0.0, 0.0], "attitude_rad": [0.0, 0.0, 0.0],
      "joints_rad": [0.17453292519943295, 0.3490658503988659]})"));
  for (const json& j :
       {json{{"type", "helix"}, {"radius_m", 1.5}, {"center_m", {1, 2, 3}}},
        json{{"type", "setpoint"}, {"step_time_s", 3}, {"target", {{"position_m", {1, 2, 3}}}}},
        json{{"type", "waypoints"},
             {"waypoints", {{{"time_s", 0.5}}, {{"time_s", 2}, {"joints_rad", {1, 2}}}}}}}) {
    const Trajectory t = Parse(j);
    EXPECT_EQ(Parse(ToJson(t)), t) << j.dump();
    EXPECT_EQ(ToJson(Parse(ToJson(t))), ToJson(t));
  }
  EXPECT_EQ(Trajectory::KnownTypes(),
            (std::vector<std::string_view>{"helix", "setpoint", "waypoints"}));
}

// Every refusal is the one line "study.json: POINTER: VALUE: expected WHAT".
void ExpectRefused(const json& j, const std::string& message) {
  try {
    Parse(j);
    ADD_FAILURE() << "accepted " << j.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "study.json: " + message) << j.dump();
  }
}

TEST(TrajectoryTest, RefusesBadInput) {
  ExpectRefused(json::array(), "/trajectory: []: expected an object");
  ExpectRefused({{"type", "spiral"}},
                "/trajectory/type: \"spiral\": expected one of: helix, setpoint, waypoints");
  ExpectRefused({{"type", 3}}, "/trajectory/type: 3: expected one of: helix, setpoint, waypoints");
  ExpectRefused({{"radius", 4}},
                "/trajectory/radius: 4: expected one of the keys: type, radius_m, period_s, "
                "descent_rate_mps, center_m, attitude_rad, joints_rad; did you mean \"radius_m\"?");
  ExpectRefused({{"radius_m", -1}}, "/trajectory/radius_m: -1: expected a finite number >= 0 [m]");
  ExpectRefused({{"period_s", 0}}, "/trajectory/period_s: 0: expected a finite number > 0 [s]");
  ExpectRefused({{"period_s", "50"}},
                "/trajectory/period_s: \"50\": expected a finite number > 0 [s]");
  ExpectRefused({{"descent_rate_mps", true}},
                "/trajectory/descent_rate_mps: true: expected a finite number [m/s]");
  ExpectRefused({{"attitude_rad", {0, 1.6, 0}}},
                "/trajectory/attitude_rad/1: 1.6: expected a finite number in "
                "(-1.5707963267948966, 1.5707963267948966) [rad]");
  ExpectRefused({{"joints_rad", {0, 1, 2}}},
                "/trajectory/joints_rad: [0,1,2]: expected an array of 2 numbers, each a finite "
                "number [rad]");
  ExpectRefused({{"type", "setpoint"}, {"step_time_s", -1}},
                "/trajectory/step_time_s: -1: expected a finite number >= 0 [s]");
  ExpectRefused({{"type", "setpoint"}, {"target", {{"position", {1, 2, 3}}}}},
                "/trajectory/target/position: [1,2,3]: expected one of the keys: position_m, "
                "attitude_rad, joints_rad; did you mean \"position_m\"?");
  ExpectRefused({{"type", "setpoint"}, {"radius_m", 1}},
                "/trajectory/radius_m: 1: expected one of the keys: type, step_time_s, initial, "
                "target");
  ExpectRefused({{"type", "waypoints"}},
                "/trajectory/waypoints: missing: expected a value (the key is required)");
  ExpectRefused({{"type", "waypoints"}, {"waypoints", json::array()}},
                "/trajectory/waypoints: []: expected a non-empty array of waypoints");
  ExpectRefused({{"type", "waypoints"}, {"waypoints", {{{"position_m", {1, 2, 3}}}}}},
                "/trajectory/waypoints/0/time_s: missing: expected a value (the key is required)");
  ExpectRefused({{"type", "waypoints"}, {"waypoints", {{{"time_s", 2}}, {{"time_s", 2}}}}},
                "/trajectory/waypoints/1/time_s: 2: expected a finite number > 2 [s]");
  ExpectRefused({{"type", "waypoints"}, {"waypoints", {{{"time_s", -0.5}}}}},
                "/trajectory/waypoints/0/time_s: -0.5: expected a finite number >= 0 [s]");
  ExpectRefused({{"type", "waypoints"}, {"waypoints", {3}}},
                "/trajectory/waypoints/0: 3: expected an object");
}

// --- Any arm: the same readers for n = 4 joints (plant/models/bluerov2_alpha5.json) ----------

// xi = [x y z phi theta psi q1 q2 q3 q4].
DofVector Xi4(const Vector6& vehicle, double q1, double q2, double q3, double q4) {
  DofVector xi(10);
  xi << vehicle, q1, q2, q3, q4;
  return xi;
}

TEST(AnyArmTrajectoryTest, HelixTakesOneAnglePerJoint) {
  const Trajectory helix = Parse({{"radius_m", 2.0},
                                  {"period_s", 20},
                                  {"attitude_rad", {0.1, -0.2, 0.3}},
                                  {"joints_rad", {0.5, -0.6, 0.7, -0.8}}},
                                 4);
  EXPECT_EQ(helix.num_joints(), 4);
  const Reference p = helix.Evaluate(5.0);  // a quarter turn
  ASSERT_EQ(p.xi_d.size(), 10);
  ASSERT_EQ(p.xi_d_dot.size(), 10);
  ASSERT_EQ(p.xi_d_ddot.size(), 10);
  EXPECT_NEAR(p.xi_d[0], 0.0, 1e-14);
  EXPECT_NEAR(p.xi_d[1], 2.0, 1e-14);
  EXPECT_EQ(p.xi_d.tail<7>(),
            Xi4((Vector6() << 0, 0, 0, 0.1, -0.2, 0.3).finished(), 0.5, -0.6, 0.7, -0.8).tail<7>());
  EXPECT_EQ(p.xi_d_dot.tail<7>().norm() + p.xi_d_ddot.tail<7>().norm(), 0.0);
  for (double t : {0.0, 1.3, 7.0, 42.0}) ExpectDerivativesMatchFiniteDifferences(helix, t);
  // Without joints_rad the joints rest at zero: the paper's (10, 20) deg belong to its 2 joints.
  const Reference rest = Parse(json::object(), 4).Evaluate(3.0);
  ASSERT_EQ(rest.xi_d.size(), 10);
  EXPECT_EQ(rest.xi_d.tail<4>(), Eigen::Vector4d::Zero());
  EXPECT_EQ(Parse(ToJson(helix), 4), helix);
  EXPECT_EQ(ToJson(helix).at("joints_rad"), json({0.5, -0.6, 0.7, -0.8}));
}

TEST(AnyArmTrajectoryTest, SetpointAndWaypointPosesHaveTenEntries) {
  const Trajectory step = Parse({{"type", "setpoint"},
                                 {"step_time_s", 1.0},
                                 {"initial", {{"joints_rad", {0.1, 0.2, 0.3, 0.4}}}},
                                 {"target", {{"position_m", {1, 2, 3}}}}},
                                4);
  EXPECT_EQ(step.num_joints(), 4);
  EXPECT_EQ(step.Evaluate(0.5).xi_d, Xi4(Vector6::Zero(), 0.1, 0.2, 0.3, 0.4));
  EXPECT_EQ(step.Evaluate(1.0).xi_d, Xi4((Vector6() << 1, 2, 3, 0, 0, 0).finished(), 0, 0, 0, 0));
  EXPECT_EQ(step.Evaluate(1.0).xi_d_dot, DofVector::Zero(10));
  EXPECT_EQ(Parse(ToJson(step), 4), step);

  const Trajectory path = Parse(
      {{"type", "waypoints"},
       {"waypoints",
        {{{"time_s", 0.0}, {"joints_rad", {0.1, -0.2, 0.3, -0.4}}},
         {{"time_s", 2.0}, {"position_m", {1, 0, 0}}, {"joints_rad", {0.5, 0.6, 0.7, 0.8}}}}}},
      4);
  EXPECT_EQ(path.num_joints(), 4);
  const auto& waypoints = std::get<WaypointTrajectory>(path.kind()).waypoints;
  ASSERT_EQ(waypoints.size(), 2u);
  EXPECT_EQ(waypoints[1].xi, Xi4((Vector6() << 1, 0, 0, 0, 0, 0).finished(), 0.5, 0.6, 0.7, 0.8));
  // Half way, every joint is half way too, the fourth included.
  const Reference mid = path.Evaluate(1.0);
  ASSERT_EQ(mid.xi_d.size(), 10);
  EXPECT_LT((mid.xi_d - 0.5 * (waypoints[0].xi + waypoints[1].xi)).norm(), 1e-14);
  EXPECT_NEAR(mid.xi_d_dot[9], 15.0 / 8.0 * 1.2 / 2.0, 1e-14);
  for (double t : {0.3, 1.0, 1.7}) ExpectDerivativesMatchFiniteDifferences(path, t);
  EXPECT_EQ(Parse(ToJson(path), 4), path);
}

// Two joint angles written for a 4-joint arm: refused where they are written, expecting 4.
TEST(AnyArmTrajectoryTest, RefusesTheWrongNumberOfJointAngles) {
  const auto refusal = [](const json& j) {
    try {
      Parse(j, 4);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string four =
      ": [0.1,0.2]: expected an array of 4 numbers, each a finite number [rad]";
  EXPECT_EQ(refusal({{"joints_rad", {0.1, 0.2}}}), "study.json: /trajectory/joints_rad" + four);
  EXPECT_EQ(refusal({{"type", "setpoint"}, {"target", {{"joints_rad", {0.1, 0.2}}}}}),
            "study.json: /trajectory/target/joints_rad" + four);
  EXPECT_EQ(
      refusal({{"type", "waypoints"},
               {"waypoints", {{{"time_s", 0}}, {{"time_s", 1}, {"joints_rad", {0.1, 0.2}}}}}}),
      "study.json: /trajectory/waypoints/1/joints_rad" + four);
  // And the 2-joint reading of the same files takes them.
  EXPECT_EQ(Parse({{"joints_rad", {0.1, 0.2}}}).num_joints(), 2);
}

TEST(AnyArmTrajectoryTest, ConstructorRefusesPosesOfDifferentArms) {
  SetpointTrajectory step;
  step.initial = DofVector::Zero(10);
  step.target = DofVector::Zero(8);
  EXPECT_THROW(Trajectory{step}, std::invalid_argument);
  step.target = DofVector::Zero(10);
  EXPECT_EQ(Trajectory{step}.num_joints(), 4);
  WaypointTrajectory path;
  path.waypoints = {{0.0, DofVector::Zero(10)}, {1.0, DofVector::Zero(8)}};
  EXPECT_THROW(Trajectory{path}, std::invalid_argument);
  HelixTrajectory helix;
  helix.joints_rad = JointVector();  // an arm without joints
  EXPECT_THROW(Trajectory{helix}, std::invalid_argument);
}

TEST(TrajectoryTest, ConstructorRefusesBadParameters) {
  HelixTrajectory helix;
  helix.period_s = 0.0;
  EXPECT_THROW(Trajectory{helix}, std::invalid_argument);
  WaypointTrajectory path;
  EXPECT_THROW(Trajectory{path}, std::invalid_argument);
  path.waypoints = {{1.0, DofVector::Zero(8)}, {0.5, DofVector::Zero(8)}};
  EXPECT_THROW(Trajectory{path}, std::invalid_argument);
  SetpointTrajectory step;
  step.target[4] = kPi / 2;
  EXPECT_THROW(Trajectory{step}, std::invalid_argument);
}

}  // namespace
}  // namespace trajectory_test
}  // namespace uvms
