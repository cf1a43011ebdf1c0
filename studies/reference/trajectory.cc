#include "studies/reference/trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>

#include "plant/input_error.h"

namespace uvms {
namespace {

using nlohmann::json;
using Keys = std::span<const std::string_view>;

constexpr double kInf = std::numeric_limits<double>::infinity();
// |theta| = pi/2 is the singularity of the ZYX Euler angles (Fossen 2011, eq. 2.29): a reference
// there cannot be tracked, so it is refused where it is written.
constexpr double kHalfPi = std::numbers::pi / 2.0;

[[noreturn]] void FailAt(const std::string& source, const std::string& path, const json& value,
                         const std::string& expected) {
  std::string shown = value.is_null() ? "missing" : value.dump();
  if (shown.size() > 80) shown = shown.substr(0, 77) + "...";
  throw InputError(FormatInputError(source, path, shown, expected));
}

std::string JoinNames(Keys names) {
  std::string out;
  for (std::string_view name : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// An interval a value must lie in, with its unit for the message.
struct Range {
  double lower = -kInf;
  double upper = kInf;
  bool lower_open = false;
  bool upper_open = false;
  const char* unit = "";

  bool Contains(double x) const {
    return std::isfinite(x) && (lower_open ? x > lower : x >= lower) &&
           (upper_open ? x < upper : x <= upper);
  }
  std::string Describe() const {
    std::ostringstream out;
    out << "a finite number";
    if (std::isfinite(lower) && std::isfinite(upper)) {
      out << " in " << (lower_open ? "(" : "[") << lower << ", " << upper
          << (upper_open ? ")" : "]");
    } else if (std::isfinite(lower)) {
      out << (lower_open ? " > " : " >= ") << lower;
    } else if (std::isfinite(upper)) {
      out << (upper_open ? " < " : " <= ") << upper;
    }
    out << " [" << unit << "]";
    return out.str();
  }
};

constexpr Range kAnyLength{.unit = "m"};
constexpr Range kAnyAngle{.unit = "rad"};
constexpr Range kNonNegativeTime{.lower = 0.0, .unit = "s"};
constexpr std::array<Range, 3> kPositionRanges{kAnyLength, kAnyLength, kAnyLength};
constexpr std::array<Range, 3> kAttitudeRanges{
    kAnyAngle,
    Range{
        .lower = -kHalfPi, .upper = kHalfPi, .lower_open = true, .upper_open = true, .unit = "rad"},
    kAnyAngle};
constexpr std::array<Range, 2> kJointRanges{kAnyAngle, kAnyAngle};

constexpr std::array<std::string_view, 3> kPoseKeys{"position_m", "attitude_rad", "joints_rad"};
constexpr std::array<std::string_view, 7> kHelixKeys{
    "type", "radius_m", "period_s", "descent_rate_mps", "center_m", "attitude_rad", "joints_rad"};
constexpr std::array<std::string_view, 4> kSetpointKeys{"type", "step_time_s", "initial", "target"};
constexpr std::array<std::string_view, 2> kWaypointsKeys{"type", "waypoints"};
constexpr std::array<std::string_view, 4> kWaypointKeys{"time_s", "position_m", "attitude_rad",
                                                        "joints_rad"};

// Reads one JSON object of a study file; every refusal names the file, the JSON path (an
// RFC 6901 pointer), the offending value and what was expected. Unknown keys are refused on
// construction, so a misspelt key never falls back silently to its default.
class ObjectReader {
 public:
  ObjectReader(const json& object, const std::string& source, std::string path, Keys keys)
      : object_(object), source_(source), path_(std::move(path)) {
    if (!object_.is_object()) FailAt(source_, path_, object_, "an object");
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
        FailAt(source_, PathOf(it.key()), it.value(),
               "no such key (known: " + JoinNames(keys) + ")");
      }
    }
  }

  [[noreturn]] void Fail(std::string_view key, const json& value,
                         const std::string& expected) const {
    FailAt(source_, PathOf(key), value, expected);
  }
  std::string PathOf(std::string_view key) const { return path_ + "/" + std::string(key); }
  const json* Find(std::string_view key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  ObjectReader Child(std::string_view key, Keys keys) const {
    return ObjectReader(object_.at(key), source_, PathOf(key), keys);
  }
  ObjectReader Element(std::string_view key, std::size_t index, Keys keys) const {
    return ObjectReader(object_.at(key).at(index), source_,
                        PathOf(key) + "/" + std::to_string(index), keys);
  }

  double Number(std::string_view key, double fallback, const Range& range) const {
    const json* value = Find(key);
    return value == nullptr ? fallback : CheckedNumber(*value, PathOf(key), range);
  }

  // Each element has its own range, so that theta can be bounded inside an attitude triple.
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(std::string_view key,
                                     const Eigen::Matrix<double, N, 1>& fallback,
                                     const std::array<Range, N>& ranges) const {
    const json* value = Find(key);
    if (value == nullptr) return fallback;
    if (!value->is_array() || value->size() != N) {
      Fail(key, *value, "an array of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      v[i] = CheckedNumber((*value)[i], PathOf(key) + "/" + std::to_string(i), ranges[i]);
    }
    return v;
  }

 private:
  double CheckedNumber(const json& value, const std::string& path, const Range& range) const {
    if (!value.is_number() || !range.Contains(value.get<double>())) {
      FailAt(source_, path, value, range.Describe());
    }
    return value.get<double>();
  }

  const json& object_;
  const std::string& source_;
  std::string path_;
};

// The pose keys shared by setpoint ends and waypoints; absent parts are zero.
Vector8 ReadPose(const ObjectReader& in) {
  Vector8 xi;
  xi.segment<3>(0) = in.Vector<3>("position_m", Vector3::Zero(), kPositionRanges);
  xi.segment<3>(3) = in.Vector<3>("attitude_rad", Vector3::Zero(), kAttitudeRanges);
  xi.segment<2>(6) = in.Vector<2>("joints_rad", Eigen::Vector2d::Zero(), kJointRanges);
  return xi;
}

json PoseToJson(const Vector8& xi) {
  return {{"position_m", {xi[0], xi[1], xi[2]}},
          {"attitude_rad", {xi[3], xi[4], xi[5]}},
          {"joints_rad", {xi[6], xi[7]}}};
}

Trajectory::Kind ReadHelix(const ObjectReader& in) {
  const HelixTrajectory d;
  HelixTrajectory h;
  h.radius_m = in.Number("radius_m", d.radius_m, {.lower = 0.0, .unit = "m"});
  h.period_s = in.Number("period_s", d.period_s, {.lower = 0.0, .lower_open = true, .unit = "s"});
  h.descent_rate_mps = in.Number("descent_rate_mps", d.descent_rate_mps, {.unit = "m/s"});
  h.center_m = in.Vector<3>("center_m", d.center_m, kPositionRanges);
  h.attitude_rad = in.Vector<3>("attitude_rad", d.attitude_rad, kAttitudeRanges);
  h.joints_rad = in.Vector<2>("joints_rad", d.joints_rad, kJointRanges);
  return h;
}

Trajectory::Kind ReadSetpoint(const ObjectReader& in) {
  SetpointTrajectory s;
  s.step_time_s = in.Number("step_time_s", s.step_time_s, kNonNegativeTime);
  if (in.Find("initial") != nullptr) s.initial = ReadPose(in.Child("initial", kPoseKeys));
  if (in.Find("target") != nullptr) s.target = ReadPose(in.Child("target", kPoseKeys));
  return s;
}

Trajectory::Kind ReadWaypoints(const ObjectReader& in) {
  const json* list = in.Find("waypoints");
  if (list == nullptr) in.Fail("waypoints", json(), "a list of waypoints (the key is required)");
  if (!list->is_array() || list->empty()) {
    in.Fail("waypoints", *list, "a non-empty array of waypoints");
  }
  WaypointTrajectory w;
  for (std::size_t k = 0; k < list->size(); ++k) {
    const ObjectReader point = in.Element("waypoints", k, kWaypointKeys);
    // Strictly after the previous waypoint, so that every segment has a positive duration.
    const Range after_previous =
        k == 0 ? kNonNegativeTime
               : Range{.lower = w.waypoints.back().time_s, .lower_open = true, .unit = "s"};
    if (point.Find("time_s") == nullptr) {
      point.Fail("time_s", json(), after_previous.Describe() + " (the key is required)");
    }
    w.waypoints.push_back({point.Number("time_s", 0.0, after_previous), ReadPose(point)});
  }
  return w;
}

// The registry of kinds, sorted by name; its order is also the variant's.
struct TrajectoryType {
  std::string_view name;
  Keys keys;
  Trajectory::Kind (*read)(const ObjectReader&);
};
constexpr std::array<TrajectoryType, 3> kTypes{{
    {"helix", kHelixKeys, ReadHelix},
    {"setpoint", kSetpointKeys, ReadSetpoint},
    {"waypoints", kWaypointsKeys, ReadWaypoints},
}};
static_assert(std::variant_size_v<Trajectory::Kind> == kTypes.size());

// The same checks as the reader, for parameters built in code.
void Validate(const Trajectory::Kind& kind) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("trajectory: ") + what);
  };
  auto theta_ok = [](double theta) { return kAttitudeRanges[1].Contains(theta); };
  if (const auto* h = std::get_if<HelixTrajectory>(&kind)) {
    require(std::isfinite(h->radius_m) && h->radius_m >= 0.0, "helix radius_m must be >= 0");
    require(std::isfinite(h->period_s) && h->period_s > 0.0, "helix period_s must be > 0");
    require(theta_ok(h->attitude_rad[1]), "helix |theta| must be < pi/2");
  } else if (const auto* s = std::get_if<SetpointTrajectory>(&kind)) {
    require(kNonNegativeTime.Contains(s->step_time_s), "setpoint step_time_s must be >= 0");
    require(theta_ok(s->initial[4]) && theta_ok(s->target[4]), "setpoint |theta| must be < pi/2");
  } else {
    const auto& points = std::get<WaypointTrajectory>(kind).waypoints;
    require(!points.empty(), "waypoints needs at least one waypoint");
    require(kNonNegativeTime.Contains(points.front().time_s), "waypoint times must be >= 0");
    for (std::size_t k = 0; k < points.size(); ++k) {
      require(theta_ok(points[k].xi[4]), "waypoint |theta| must be < pi/2");
      require(k == 0 || points[k].time_s > points[k - 1].time_s,
              "waypoint times must increase strictly");
    }
  }
}

}  // namespace

TrajectoryPoint HelixTrajectory::Evaluate(double t_s) const {
  const double omega = 2.0 * std::numbers::pi / period_s;
  const double c = std::cos(omega * t_s);
  const double s = std::sin(omega * t_s);
  TrajectoryPoint p;
  p.position << center_m[0] + radius_m * c, center_m[1] + radius_m * s,
      center_m[2] + descent_rate_mps * t_s, attitude_rad, joints_rad;
  p.velocity[0] = -radius_m * omega * s;
  p.velocity[1] = radius_m * omega * c;
  p.velocity[2] = descent_rate_mps;
  p.acceleration[0] = -radius_m * omega * omega * c;
  p.acceleration[1] = -radius_m * omega * omega * s;
  return p;
}

TrajectoryPoint SetpointTrajectory::Evaluate(double t_s) const {
  TrajectoryPoint p;
  p.position = t_s < step_time_s ? initial : target;
  return p;
}

TrajectoryPoint WaypointTrajectory::Evaluate(double t_s) const {
  TrajectoryPoint p;
  // The first waypoint strictly after t; the segment is [next - 1, next].
  const auto next = std::upper_bound(waypoints.begin(), waypoints.end(), t_s,
                                     [](double t, const Waypoint& w) { return t < w.time_s; });
  if (next == waypoints.begin()) {
    p.position = waypoints.front().xi;
  } else if (next == waypoints.end()) {
    p.position = waypoints.back().xi;
  } else {
    const Waypoint& from = *(next - 1);
    const double duration = next->time_s - from.time_s;
    const double u = (t_s - from.time_s) / duration;
    const double u2 = u * u;
    const double u3 = u2 * u;
    const double shape = u3 * (10.0 + u * (-15.0 + 6.0 * u));
    const double shape_dot = u2 * (30.0 + u * (-60.0 + 30.0 * u)) / duration;
    const double shape_ddot = u * (60.0 + u * (-180.0 + 120.0 * u)) / (duration * duration);
    const Vector8 delta = next->xi - from.xi;
    p.position = from.xi + shape * delta;
    p.velocity = shape_dot * delta;
    p.acceleration = shape_ddot * delta;
  }
  return p;
}

Trajectory::Trajectory(Kind kind) : kind_(std::move(kind)) { Validate(kind_); }

Trajectory Trajectory::FromJson(const json& object, const std::string& source,
                                const std::string& json_path) {
  if (!object.is_object()) FailAt(source, json_path, object, "an object");
  std::string type = "helix";
  if (const auto it = object.find("type"); it != object.end()) {
    const auto known = std::find_if(kTypes.begin(), kTypes.end(), [&](const TrajectoryType& k) {
      return it->is_string() && it->get<std::string>() == k.name;
    });
    if (known == kTypes.end()) {
      FailAt(source, json_path + "/type", *it,
             "a trajectory type (known: " + JoinNames(KnownTypes()) + ")");
    }
    type = known->name;
  }
  for (const TrajectoryType& k : kTypes) {
    if (k.name == type) return Trajectory(k.read(ObjectReader(object, source, json_path, k.keys)));
  }
  throw std::logic_error("unreachable: trajectory type checked above");
}

const std::vector<std::string_view>& Trajectory::KnownTypes() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> out;
    for (const TrajectoryType& k : kTypes) out.push_back(k.name);
    return out;
  }();
  return names;
}

TrajectoryPoint Trajectory::Evaluate(double t_s) const {
  return std::visit([t_s](const auto& k) { return k.Evaluate(t_s); }, kind_);
}

std::string_view Trajectory::type() const { return kTypes[kind_.index()].name; }

json ToJson(const Trajectory& trajectory) {
  json out = {{"type", std::string(trajectory.type())}};
  const Trajectory::Kind& kind = trajectory.kind();
  if (const auto* h = std::get_if<HelixTrajectory>(&kind)) {
    out["radius_m"] = h->radius_m;
    out["period_s"] = h->period_s;
    out["descent_rate_mps"] = h->descent_rate_mps;
    out["center_m"] = {h->center_m[0], h->center_m[1], h->center_m[2]};
    out["attitude_rad"] = {h->attitude_rad[0], h->attitude_rad[1], h->attitude_rad[2]};
    out["joints_rad"] = {h->joints_rad[0], h->joints_rad[1]};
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
