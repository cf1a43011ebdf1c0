#include "studies/reference/trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "common/input_keys.h"
#include "common/json_reader.h"

namespace uvms {
namespace {

using nlohmann::json;

// |theta| = pi/2 is the singularity of the ZYX Euler angles (Fossen 2011, eq. 2.29): a reference
// there cannot be tracked, so it is refused where it is written.
constexpr double kHalfPi = std::numbers::pi / 2.0;

constexpr Range kNonNegativeTime = Range::NonNegative("s");
constexpr Range kAnyLength = Range::Any("m");
constexpr Range kAnyAngle = Range::Any("rad");
constexpr std::array<Range, 3> kPositionRanges{kAnyLength, kAnyLength, kAnyLength};
// Each entry has its own range, so that theta alone is bounded inside the attitude triple.
constexpr std::array<Range, 3> kAttitudeRanges{
    kAnyAngle,
    Range{
        .lower = -kHalfPi, .upper = kHalfPi, .lower_open = true, .upper_open = true, .unit = "rad"},
    kAnyAngle};

constexpr std::array<std::string_view, 1> kHelixName{"helix"};
constexpr std::array<std::string_view, 1> kSetpointName{"setpoint"};
constexpr std::array<std::string_view, 1> kWaypointsName{"waypoints"};
constexpr std::string_view kJointsMeaning = "one angle per joint of the model";

constexpr KeyTable<3> kPose{"trajectory.pose",
                            "a pose; absent parts are zero",
                            {{
                                input::Numbers("position_m", 3, kAnyLength, "[0, 0, 0]",
                                               "position of the vehicle in the earth frame, NED"),
                                input::Numbers("attitude_rad", 3, kAnyAngle, "[0, 0, 0]",
                                               "ZYX Euler angles phi, theta, psi; |theta| < pi/2"),
                                input::Numbers("joints_rad", 0, kAnyAngle, "zeros", kJointsMeaning),
                            }}};
constexpr KeyTable<7> kHelix{
    "trajectory.helix",
    "the paper's helix",
    {{
        input::Enum("type", kHelixName, "helix", "the helix (the default)"),
        input::Number("radius_m", Range::NonNegative("m"), 4.0, "radius"),
        input::Number("period_s", Range::Positive("s"), 50.0,
                      "period of one turn (50 s: omega = 0.04 pi rad/s)"),
        input::Number("descent_rate_mps", Range::Any("m/s"), 0.5, "descent rate, positive down"),
        input::Numbers("center_m", 3, kAnyLength, "[0, 0, 0]", "centre of the helix"),
        input::Numbers("attitude_rad", 3, kAnyAngle, "[0, 0, 0]",
                       "constant attitude phi, theta, psi; |theta| < pi/2"),
        input::Numbers("joints_rad", 0, kAnyAngle,
                       "the paper's [10, 20] deg for a 2-joint arm, zeros otherwise",
                       kJointsMeaning),
    }}};
constexpr KeyTable<4> kSetpoint{
    "trajectory.setpoint",
    "a step from one pose to another",
    {{
        input::Enum("type", kSetpointName, "", "a setpoint").Required(),
        input::Number("step_time_s", kNonNegativeTime, 0.0, "time of the step"),
        input::Object("initial", "rest at zero", "the pose before the step"),
        input::Object("target", "rest at zero", "the pose from the step on"),
    }}};
constexpr KeyTable<2> kWaypoints{
    "trajectory.waypoints",
    "waypoints joined by rest-to-rest quintic (minimum-jerk) segments",
    {{
        input::Enum("type", kWaypointsName, "", "waypoints").Required(),
        input::Array("waypoints", "", "the waypoints, in time order, at least one").Required(),
    }}};
constexpr KeyTable<4> kWaypoint{
    "trajectory.waypoint",
    "a waypoint: a pose at a time",
    {{
        input::Number("time_s", kNonNegativeTime, std::nullopt,
                      "time, strictly after the previous waypoint's")
            .Required(),
        input::Numbers("position_m", 3, kAnyLength, "[0, 0, 0]",
                       "position in the earth frame, NED"),
        input::Numbers("attitude_rad", 3, kAnyAngle, "[0, 0, 0]",
                       "ZYX Euler angles; |theta| < pi/2"),
        input::Numbers("joints_rad", 0, kAnyAngle, "zeros", kJointsMeaning),
    }}};

// The n joint angles at key, n of them, zeros when absent.
JointVector ReadJoints(const JsonReader& in, int num_joints, const JointVector& fallback) {
  return in.Has("joints_rad") ? JointVector(in.Vector("joints_rad", num_joints, kAnyAngle))
                              : fallback;
}

// The pose keys shared by setpoint ends and waypoints; absent parts are zero.
DofVector ReadPose(const JsonReader& in, int num_joints) {
  DofVector xi(kVehicleDof + num_joints);
  xi.segment<3>(0) = in.Vector<3>("position_m", Vector3::Zero(), kPositionRanges);
  xi.segment<3>(3) = in.Vector<3>("attitude_rad", Vector3::Zero(), kAttitudeRanges);
  xi.tail(num_joints) = ReadJoints(in, num_joints, JointVector::Zero(num_joints));
  return xi;
}

json JointsToJson(const Eigen::Ref<const Eigen::VectorXd>& q) {
  return std::vector<double>(q.data(), q.data() + q.size());
}

json PoseToJson(const DofVector& xi) {
  return {{"position_m", {xi[0], xi[1], xi[2]}},
          {"attitude_rad", {xi[3], xi[4], xi[5]}},
          {"joints_rad", JointsToJson(JointPart(xi))}};
}

Trajectory::Kind ReadHelix(const JsonReader& in, int num_joints) {
  const HelixTrajectory d;
  HelixTrajectory h;
  h.radius_m = ReadNumber(in, kHelix["radius_m"]);
  h.period_s = ReadNumber(in, kHelix["period_s"]);
  h.descent_rate_mps = ReadNumber(in, kHelix["descent_rate_mps"]);
  h.center_m = in.Vector<3>("center_m", d.center_m, kPositionRanges);
  h.attitude_rad = in.Vector<3>("attitude_rad", d.attitude_rad, kAttitudeRanges);
  h.joints_rad = ReadJoints(
      in, num_joints, num_joints == 2 ? d.joints_rad : JointVector(JointVector::Zero(num_joints)));
  return h;
}

Trajectory::Kind ReadSetpoint(const JsonReader& in, int num_joints) {
  SetpointTrajectory s;
  s.step_time_s = ReadNumber(in, kSetpoint["step_time_s"]);
  const DofVector rest = DofVector::Zero(kVehicleDof + num_joints);
  const auto initial = in.OptionalChild("initial", kPose);
  s.initial = initial ? ReadPose(*initial, num_joints) : rest;
  const auto target = in.OptionalChild("target", kPose);
  s.target = target ? ReadPose(*target, num_joints) : rest;
  return s;
}

Trajectory::Kind ReadWaypoints(const JsonReader& in, int num_joints) {
  const json& list = in.Required("waypoints");
  if (!list.is_array() || list.empty())
    in.Fail("waypoints", list, "a non-empty array of waypoints");
  WaypointTrajectory w;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const JsonReader point = in.Element("waypoints", k, kWaypoint);
    // Strictly after the previous waypoint, so that every segment has a positive duration.
    const Range after_previous =
        k == 0 ? kNonNegativeTime
               : Range{.lower = w.waypoints.back().time_s, .lower_open = true, .unit = "s"};
    w.waypoints.push_back({point.Number("time_s", after_previous), ReadPose(point, num_joints)});
  }
  return w;
}

// The registry of kinds, sorted by name; its order is also the variant's.
struct TrajectoryType {
  std::string_view name;
  Keys keys;
  Trajectory::Kind (*read)(const JsonReader&, int num_joints);
};
constexpr std::array<TrajectoryType, 3> kTypes{{
    {"helix", kHelix, ReadHelix},
    {"setpoint", kSetpoint, ReadSetpoint},
    {"waypoints", kWaypoints, ReadWaypoints},
}};
static_assert(std::variant_size_v<Trajectory::Kind> == kTypes.size());

// The same checks as the reader, for parameters built in code.
void Validate(const Trajectory::Kind& kind) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("trajectory: ") + what);
  };
  auto theta_ok = [](double theta) { return kAttitudeRanges[1].Contains(theta); };
  auto joints_ok = [](Eigen::Index joints) { return joints >= 1 && joints <= kMaxJoints; };
  if (const auto* h = std::get_if<HelixTrajectory>(&kind)) {
    require(joints_ok(h->joints_rad.size()),
            "helix joints_rad must have 1 to kMaxJoints = 8 entries");
    require(std::isfinite(h->radius_m) && h->radius_m >= 0.0, "helix radius_m must be >= 0");
    require(std::isfinite(h->period_s) && h->period_s > 0.0, "helix period_s must be > 0");
    require(theta_ok(h->attitude_rad[1]), "helix |theta| must be < pi/2");
  } else if (const auto* s = std::get_if<SetpointTrajectory>(&kind)) {
    require(kNonNegativeTime.Contains(s->step_time_s), "setpoint step_time_s must be >= 0");
    require(
        joints_ok(s->initial.size() - kVehicleDof) && s->target.size() == s->initial.size(),
        "setpoint initial and target must have the same 6 + n entries, 1 <= n <= kMaxJoints = 8");
    require(theta_ok(s->initial[4]) && theta_ok(s->target[4]), "setpoint |theta| must be < pi/2");
  } else {
    const auto& points = std::get<WaypointTrajectory>(kind).waypoints;
    require(!points.empty(), "waypoints needs at least one waypoint");
    require(kNonNegativeTime.Contains(points.front().time_s), "waypoint times must be >= 0");
    for (std::size_t k = 0; k < points.size(); ++k) {
      require(joints_ok(points[k].xi.size() - kVehicleDof) &&
                  points[k].xi.size() == points.front().xi.size(),
              "every waypoint must have the same 6 + n entries, 1 <= n <= kMaxJoints = 8");
      require(theta_ok(points[k].xi[4]), "waypoint |theta| must be < pi/2");
      require(k == 0 || points[k].time_s > points[k - 1].time_s,
              "waypoint times must increase strictly");
    }
  }
}

}  // namespace

Reference HelixTrajectory::Evaluate(double t_s) const {
  const double omega = 2.0 * std::numbers::pi / period_s;
  const double c = std::cos(omega * t_s);
  const double s = std::sin(omega * t_s);
  Reference p = Reference::Zero(kVehicleDof + static_cast<int>(joints_rad.size()));
  p.xi_d << center_m[0] + radius_m * c, center_m[1] + radius_m * s,
      center_m[2] + descent_rate_mps * t_s, attitude_rad, joints_rad;
  p.xi_d_dot[0] = -radius_m * omega * s;
  p.xi_d_dot[1] = radius_m * omega * c;
  p.xi_d_dot[2] = descent_rate_mps;
  p.xi_d_ddot[0] = -radius_m * omega * omega * c;
  p.xi_d_ddot[1] = -radius_m * omega * omega * s;
  return p;
}

Reference SetpointTrajectory::Evaluate(double t_s) const {
  Reference p = Reference::Zero(static_cast<int>(initial.size()));
  p.xi_d = t_s < step_time_s ? initial : target;
  return p;
}

Reference WaypointTrajectory::Evaluate(double t_s) const {
  Reference p = Reference::Zero(static_cast<int>(waypoints.front().xi.size()));
  // The first waypoint strictly after t; the segment is [next - 1, next].
  const auto next = std::upper_bound(waypoints.begin(), waypoints.end(), t_s,
                                     [](double t, const Waypoint& w) { return t < w.time_s; });
  if (next == waypoints.begin()) {
    p.xi_d = waypoints.front().xi;
  } else if (next == waypoints.end()) {
    p.xi_d = waypoints.back().xi;
  } else {
    const Waypoint& from = *(next - 1);
    const double duration = next->time_s - from.time_s;
    const double u = (t_s - from.time_s) / duration;
    const double u2 = u * u;
    const double u3 = u2 * u;
    const double shape = u3 * (10.0 + u * (-15.0 + 6.0 * u));
    const double shape_dot = u2 * (30.0 + u * (-60.0 + 30.0 * u)) / duration;
    const double shape_ddot = u * (60.0 + u * (-180.0 + 120.0 * u)) / (duration * duration);
    const DofVector delta = next->xi - from.xi;
    p.xi_d = from.xi + shape * delta;
    p.xi_d_dot = shape_dot * delta;
    p.xi_d_ddot = shape_ddot * delta;
  }
  return p;
}

Trajectory::Trajectory(Kind kind) : kind_(std::move(kind)) { Validate(kind_); }

Trajectory Trajectory::FromJson(const json& object, int num_joints, const std::string& source,
                                const std::string& json_path) {
  if (num_joints < 1 || num_joints > kMaxJoints) {
    throw std::invalid_argument("Trajectory::FromJson: num_joints must be in [1, kMaxJoints]");
  }
  // The keys a trajectory may hold depend on its type, so the type is read first, by a reader
  // that allows whatever keys are there; the type's own reader then refuses the others.
  std::vector<std::string_view> present;
  if (object.is_object()) {
    for (auto it = object.begin(); it != object.end(); ++it) present.push_back(it.key());
  }
  const std::string type =
      JsonReader(object, source, json_path, present).Enum("type", "helix", KnownTypes());
  for (const TrajectoryType& k : kTypes) {
    if (k.name == type) {
      return Trajectory(k.read(JsonReader(object, source, json_path, k.keys), num_joints));
    }
  }
  throw std::logic_error("unreachable: the trajectory type was checked above");
}

std::vector<InputObject> TrajectoryInputObjects() {
  return {kHelix.Object(), kSetpoint.Object(), kWaypoints.Object(), kPose.Object(),
          kWaypoint.Object()};
}

const std::vector<std::string_view>& Trajectory::KnownTypes() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> out;
    for (const TrajectoryType& k : kTypes) out.push_back(k.name);
    return out;
  }();
  return names;
}

Reference Trajectory::Evaluate(double t_s) const {
  return std::visit([t_s](const auto& k) { return k.Evaluate(t_s); }, kind_);
}

std::string_view Trajectory::type() const { return kTypes[kind_.index()].name; }

int Trajectory::num_joints() const {
  if (const auto* h = std::get_if<HelixTrajectory>(&kind_)) {
    return static_cast<int>(h->joints_rad.size());
  }
  if (const auto* s = std::get_if<SetpointTrajectory>(&kind_)) {
    return static_cast<int>(s->initial.size()) - kVehicleDof;
  }
  return static_cast<int>(std::get<WaypointTrajectory>(kind_).waypoints.front().xi.size()) -
         kVehicleDof;
}

json ToJson(const Trajectory& trajectory) {
  json out = {{"type", std::string(trajectory.type())}};
  const Trajectory::Kind& kind = trajectory.kind();
  if (const auto* h = std::get_if<HelixTrajectory>(&kind)) {
    out["radius_m"] = h->radius_m;
    out["period_s"] = h->period_s;
    out["descent_rate_mps"] = h->descent_rate_mps;
    out["center_m"] = {h->center_m[0], h->center_m[1], h->center_m[2]};
    out["attitude_rad"] = {h->attitude_rad[0], h->attitude_rad[1], h->attitude_rad[2]};
    out["joints_rad"] = JointsToJson(h->joints_rad);
  } else if (const auto* s = std::get_if<SetpointTrajectory>(&kind)) {
    out["step_time_s"] = s->step_time_s;
    out["initial"] = PoseToJson(s->initial);
    out["target"] = PoseToJson(s->target);
  } else {
    json list = json::array();
    for (const auto& w : std::get<WaypointTrajectory>(kind).waypoints) {
      json point = PoseToJson(w.xi);
      point["time_s"] = w.time_s;
      list.push_back(std::move(point));
    }
    out["waypoints"] = std::move(list);
  }
  return out;
}

}  // namespace uvms
