#include "plant/model_parameters.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "plant/input_error.h"

namespace uvms {
namespace {

using nlohmann::json;

// Reads one model document, remembering the file name so that every refusal names the file,
// the JSON path, the offending value and the bound.
class ModelReader {
 public:
  explicit ModelReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const json& value,
                         const std::string& expected) const {
    std::string shown = value.is_null() ? "missing" : value.dump();
    if (shown.size() > 80) shown = shown.substr(0, 77) + "...";
    throw InputError(FormatInputError(source_, path, shown, expected));
  }

  void RequireObject(const json& node, const std::string& path) const {
    if (!node.is_object()) Fail(path, node, "an object");
  }

  void CheckKeys(const json& node, const std::string& path,
                 std::initializer_list<const char*> allowed) const {
    for (auto it = node.begin(); it != node.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* key : allowed) {
        known = known || it.key() == key;
        list += (list.empty() ? "" : ", ") + std::string(key);
      }
      if (!known) Fail(path + "/" + it.key(), it.value(), "no such key (known: " + list + ")");
    }
  }

  const json& Member(const json& node, const std::string& path, const char* key) const {
    RequireObject(node, path);
    if (!node.contains(key)) Fail(path + "/" + key, json(), "a value (the key is required)");
    return node.at(key);
  }

  // A quantity is {"value": ..., "unit": ..., "source": "..."}; returns the value after checking
  // that the unit is the one the code works in and that the provenance is stated.
  const json& Quantity(const json& node, const std::string& path, const char* key,
                       const json& expected_unit) const {
    const std::string qpath = path + "/" + key;
    const json& q = Member(node, path, key);
    RequireObject(q, qpath);
    CheckKeys(q, qpath, {"value", "unit", "source", "note"});
    const json& unit = Member(q, qpath, "unit");
    if (unit != expected_unit) Fail(qpath + "/unit", unit, "the unit " + expected_unit.dump());
    const json& source = Member(q, qpath, "source");
    if (!source.is_string() || source.get<std::string>().empty()) {
      Fail(qpath + "/source", source, "a non-empty string saying where the value comes from");
    }
    return Member(q, qpath, "value");
  }

  double Number(const json& value, const std::string& path, double lower, double upper,
                bool lower_open = false) const {
    if (!value.is_number()) Fail(path, value, "a number");
    const double x = value.get<double>();
    std::ostringstream bound;
    bound << "a finite number in " << (lower_open ? "(" : "[") << lower << ", " << upper << "]";
    if (!std::isfinite(x) || x < lower || x > upper || (lower_open && x == lower)) {
      Fail(path, value, bound.str());
    }
    return x;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const json& value, const std::string& path, double lower,
                                     double upper) const {
    if (!value.is_array() || value.size() != N) {
      Fail(path, value, "an array of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i)
      v[i] = Number(value[i], path + "/" + std::to_string(i), lower, upper);
    return v;
  }

  // A symmetric positive-definite inertia tensor about the centre of mass that a real body can
  // have: its principal moments satisfy the triangle inequality.
  Matrix3 Inertia(const json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) Fail(path, value, "a 3x3 array of numbers");
    Matrix3 I;
    for (int r = 0; r < 3; ++r) {
      I.row(r) = Vector<3>(value[r], path + "/" + std::to_string(r), -1e6, 1e6).transpose();
    }
    const double scale = I.cwiseAbs().maxCoeff();
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
      Fail(path, value, "a symmetric matrix");
    }
    const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Matrix3>(I).eigenvalues();
    if (!(moments.minCoeff() > 0.0)) {
      Fail(path, value,
           "a positive-definite matrix (smallest eigenvalue " + std::to_string(moments.minCoeff()) +
               " kg m^2 > 0)");
    }
    if (moments[2] > moments[0] + moments[1] + 1e-12 * scale) {
      Fail(path, value, "principal moments satisfying the triangle inequality I3 <= I1 + I2");
    }
    return I;
  }

  BodyParameters Body(const json& node, const std::string& path, bool has_center_of_mass) const {
    BodyParameters body;
    body.mass_kg = Number(Quantity(node, path, "mass", "kg"), path + "/mass/value", 0.0, 1e6, true);
    if (has_center_of_mass) {
      body.center_of_mass_m = Vector<3>(Quantity(node, path, "center_of_mass", "m"),
                                        path + "/center_of_mass/value", -100.0, 100.0);
    }
    body.inertia_kgm2 = Inertia(Quantity(node, path, "inertia", "kg m^2"), path + "/inertia/value");
    body.buoyancy_fraction = Number(Quantity(node, path, "buoyancy_fraction", "-"),
                                    path + "/buoyancy_fraction/value", 0.0, 100.0);
    body.center_of_buoyancy_m = Vector<3>(Quantity(node, path, "center_of_buoyancy", "m"),
                                          path + "/center_of_buoyancy/value", -100.0, 100.0);
    return body;
  }

 private:
  std::string source_;
};

const json kTranslationRotationUnits(const char* translation, const char* rotation) {
  return json::array({translation, translation, translation, rotation, rotation, rotation});
}

}  // namespace

ModelParameters ParseModelParameters(const json& document, const std::string& source) {
  const ModelReader in(source);
  in.RequireObject(document, "");
  in.CheckKeys(document, "",
               {"schema", "name", "description", "rigid", "gravity", "vehicle", "links"});
  const json& schema = in.Member(document, "", "schema");
  if (schema != "uvmsbench.model/1") in.Fail("/schema", schema, "\"uvmsbench.model/1\"");

  ModelParameters p;
  const json& name = in.Member(document, "", "name");
  if (!name.is_string()) in.Fail("/name", name, "a string");
  p.name = name.get<std::string>();
  if (document.contains("rigid")) {
    if (!document["rigid"].is_boolean()) in.Fail("/rigid", document["rigid"], "true or false");
    p.rigid = document["rigid"].get<bool>();
  }
  p.gravity_mps2 =
      in.Number(in.Quantity(document, "", "gravity", "m/s^2"), "/gravity/value", 0.0, 100.0);

  const json& vehicle = in.Member(document, "", "vehicle");
  in.RequireObject(vehicle, "/vehicle");
  in.CheckKeys(vehicle, "/vehicle",
               {"mass", "inertia", "buoyancy_fraction", "center_of_buoyancy", "added_mass",
                "quadratic_drag"});
  p.vehicle = in.Body(vehicle, "/vehicle", false);
  const Vector6 added = in.Vector<6>(
      in.Quantity(vehicle, "/vehicle", "added_mass", kTranslationRotationUnits("kg", "kg m^2")),
      "/vehicle/added_mass/value", 0.0, 1e6);
  p.added_mass = added.asDiagonal();
  p.quadratic_drag = in.Vector<6>(in.Quantity(vehicle, "/vehicle", "quadratic_drag",
                                              kTranslationRotationUnits("kg/m", "kg m^2")),
                                  "/vehicle/quadratic_drag/value", 0.0, 1e6);

  const json& links = in.Member(document, "", "links");
  if (!links.is_array() || links.size() != kNumJoints) {
    in.Fail("/links", links, "an array of " + std::to_string(kNumJoints) + " links");
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string path = "/links/" + std::to_string(i);
    const json& link = links[i];
    in.RequireObject(link, path);
    in.CheckKeys(link, path,
                 {"name", "joint", "mass", "center_of_mass", "inertia", "buoyancy_fraction",
                  "center_of_buoyancy"});
    p.links[i] = in.Body(link, path, true);
    const std::string jpath = path + "/joint";
    const json& joint = in.Member(link, path, "joint");
    in.RequireObject(joint, jpath);
    in.CheckKeys(joint, jpath, {"origin", "rpy", "axis"});
    JointParameters& j = p.joints[i];
    j.origin_m = in.Vector<3>(in.Quantity(joint, jpath, "origin", "m"), jpath + "/origin/value",
                              -100.0, 100.0);
    j.rpy_rad =
        in.Vector<3>(in.Quantity(joint, jpath, "rpy", "rad"), jpath + "/rpy/value", -10.0, 10.0);
    const Vector3 axis =
        in.Vector<3>(in.Quantity(joint, jpath, "axis", "-"), jpath + "/axis/value", -1.0, 1.0);
    if (std::abs(axis.norm() - 1.0) > 1e-9) {
      in.Fail(jpath + "/axis/value", in.Quantity(joint, jpath, "axis", "-"), "a unit vector");
    }
    j.axis = axis;
  }
  return p;
}

ModelParameters LoadModelParameters(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(FormatInputError(path, "", "unreadable", "a readable model file"));
  json document;
  try {
    file >> document;
  } catch (const json::parse_error& e) {
    throw InputError(
        FormatInputError(path, "", "not JSON", std::string("valid JSON (") + e.what() + ")"));
  }
  return ParseModelParameters(document, path);
}

ModelParameters ApplyRigidSwitch(ModelParameters parameters) {
  if (!parameters.rigid) return parameters;
  parameters.added_mass.setZero();
  parameters.quadratic_drag.setZero();
  parameters.vehicle.buoyancy_fraction = 0.0;
  for (BodyParameters& link : parameters.links) link.buoyancy_fraction = 0.0;
  return parameters;
}

std::string DefaultModelPath() {
  return std::string(UVMS_SOURCE_DIR) + "/plant/models/paper_uvms.json";
}

}  // namespace uvms
