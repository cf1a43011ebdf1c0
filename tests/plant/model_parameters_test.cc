// Model files: the shipped ones parse, and a bad one is refused with an InputError whose one-line
// message names the file, the JSON path (RFC 6901 pointer) and the bound it violates.

#include "plant/model_parameters.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "plant/dof_vocabulary.h"
#include "plant/uvms_model.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace model_parameters_test {
namespace {

using nlohmann::json;

json ModelDocument(const std::string& file_name) {
  std::ifstream file(std::filesystem::path(DefaultModelPath()).parent_path() / file_name);
  return json::parse(file);
}

json PaperDocument() { return ModelDocument("paper_uvms.json"); }

// Lengthens the paper's arm to n links by repeating its last link (without a joint name, so that
// each copy gets its default, q3, q4, ...).
void ExtendToLinks(json& document, int n) {
  json link = document["links"].back();
  link["joint"].erase("name");
  while (static_cast<int>(document["links"].size()) < n) document["links"].push_back(link);
  // One joint actuator per joint: the copies get the last one's, unnamed.
  if (document.contains("joint_actuators")) {
    json actuator = document["joint_actuators"].back();
    actuator.erase("joint");
    while (document["joint_actuators"].size() < document["links"].size()) {
      document["joint_actuators"].push_back(actuator);
    }
  }
}

// The paper's document with four links whose joints are named.
json FourLinkDocument() {
  json document = PaperDocument();
  ExtendToLinks(document, 4);
  const char* names[] = {"pan", "shoulder", "elbow", "wrist"};
  for (int i = 0; i < 4; ++i) {
    document["links"][i]["joint"]["name"] = names[i];
    document["joint_actuators"][i]["joint"] = names[i];
  }
  document["links"][3]["joint"]["axis"]["value"] = json::array({1.0, 0.0, 0.0});
  return document;
}

TEST(ModelParametersTest, PaperModelParsesWithItsNumbers) {
  const ModelParameters p = ParseModelParameters(PaperDocument(), "test.json");
  EXPECT_EQ(p, LoadModelParameters(DefaultModelPath()));
  EXPECT_EQ(p.name, "paper_uvms");
  EXPECT_FALSE(p.rigid);
  EXPECT_EQ(p.gravity_mps2, 9.81);
  EXPECT_EQ(p.vehicle.mass_kg, 85.2);
  EXPECT_EQ(p.vehicle.inertia_kgm2(1, 2), -0.0233);
  EXPECT_EQ(p.vehicle.center_of_mass_m, Vector3::Zero());
  EXPECT_EQ(p.added_mass, (Vector6() << 29.13, 247.04, 462.66, 2.01, 48.6, 23.455)
                              .finished()
                              .asDiagonal()
                              .toDenseMatrix());
  EXPECT_EQ(p.quadratic_drag(3), 0.0148);  // the assumed K_p|p| = N_r|r|
  EXPECT_EQ(p.links[1].mass_kg, 3.159);
  EXPECT_EQ(p.links[1].center_of_mass_m, Vector3(0.0, 0.0, 0.156));
  EXPECT_EQ(p.joints[0].origin_m, Vector3(0.40, 0.0, 0.25));
  EXPECT_EQ(p.joints[1].axis, Vector3::UnitY());
}

// The strips and the water density (issue 13): read with their numbers; optional, a file
// without them reads as before (no strips, seawater), and the switches are never read from a file.
TEST(ModelParametersTest, StripsAndWaterDensityParse) {
  json document = PaperDocument();
  const ModelParameters with = ParseModelParameters(document, "test.json");
  EXPECT_EQ(with.water_density_kgpm3, 1025.0);
  ASSERT_TRUE(with.links[1].strip.has_value());
  const StripParameters& s = *with.links[1].strip;
  EXPECT_EQ(s.diameter_m, 0.1003);
  EXPECT_EQ(s.length_m, 0.312);
  EXPECT_EQ(s.start_m, Vector3::Zero());
  EXPECT_EQ(s.axis, Vector3::UnitZ());
  EXPECT_EQ(s.drag_coefficient, 1.2);
  EXPECT_EQ(s.added_mass_coefficient, 1.0);
  EXPECT_EQ(s.gauss_points, 4);
  EXPECT_FALSE(with.vehicle.strip.has_value());
  EXPECT_FALSE(with.arm_hydrodynamics);
  EXPECT_FALSE(with.froude_krylov);

  document.erase("water_density");
  document["links"][1]["strip"].erase("gauss_points");
  const ModelParameters defaults = ParseModelParameters(document, "test.json");
  EXPECT_EQ(defaults.water_density_kgpm3, 1025.0);
  EXPECT_EQ(defaults.links[1].strip->gauss_points, 4);
  for (json& link : document["links"]) link.erase("strip");
  const ModelParameters without = ParseModelParameters(document, "test.json");
  ModelParameters stripped = with;
  for (BodyParameters& link : stripped.links) link.strip.reset();
  EXPECT_EQ(stripped, without);

  const ModelParameters alpha5 = LoadModelParameters(
      (std::filesystem::path(DefaultModelPath()).parent_path() / "bluerov2_alpha5.json").string());
  EXPECT_EQ(alpha5.water_density_kgpm3, 1000.0);
  EXPECT_TRUE(alpha5.links[1].strip.has_value());
  EXPECT_EQ(alpha5.links[1].strip->diameter_m, 0.04);
}

// The keys of issue 12 are optional: without them a file reads as it did before, with no
// thrusters, no joint actuators and no linear drag, and everything else unchanged.
TEST(ModelParametersTest, FilesWithoutActuatorsParseAsBefore) {
  json document = PaperDocument();
  const ModelParameters with = ParseModelParameters(document, "test.json");
  for (const char* key : {"thruster_types", "thrusters", "joint_actuators"}) document.erase(key);
  const ModelParameters without = ParseModelParameters(document, "test.json");
  EXPECT_TRUE(without.thrusters.empty());
  EXPECT_TRUE(without.joint_actuators.empty());
  EXPECT_EQ(without.linear_drag, Vector6::Zero());
  ModelParameters stripped = with;
  stripped.thrusters.clear();
  stripped.joint_actuators.clear();
  EXPECT_EQ(stripped, without);
}

// The paper's vehicle carries an assumed vectored layout of eight equal thrusters (a type read
// once), with a first-order lag, and a torque limit per joint.
TEST(ModelParametersTest, PaperThrustersComeFromTheirType) {
  const ModelParameters p = testing::PaperParameters();
  ASSERT_EQ(p.thrusters.size(), 8u);
  for (std::size_t i = 0; i < p.thrusters.size(); ++i) {
    SCOPED_TRACE(i);
    const ThrusterParameters& t = p.thrusters[i];
    std::string name = "t";  // appended: GCC 12 warns falsely on "t" + to_string (bug 105329)
    name += std::to_string(i + 1);
    EXPECT_EQ(t.name, name);
    EXPECT_NEAR(t.direction.norm(), 1.0, 1e-9);
    EXPECT_LT(t.min_thrust_N, 0.0);
    EXPECT_GT(t.max_thrust_N, 0.0);
    EXPECT_EQ(t.min_thrust_N, p.thrusters[0].min_thrust_N);
    EXPECT_EQ(t.max_thrust_N, p.thrusters[0].max_thrust_N);
    EXPECT_EQ(t.dynamics.kind, ActuatorDynamics::Kind::kFirstOrder);
    EXPECT_GT(t.dynamics.time_constant_s, 0.0);
    EXPECT_EQ(t.dynamics.order(), 1);
    EXPECT_TRUE(t.curve.empty());
  }
  ASSERT_EQ(p.joint_actuators.size(), 2u);
  for (const JointActuatorParameters& a : p.joint_actuators) EXPECT_GT(a.max_torque_Nm, 0.0);
}

// A thruster's own key wins over its type's; the other thrusters keep the type's.
TEST(ModelParametersTest, ThrusterKeysOverrideTheirType) {
  json document = PaperDocument();
  document["thrusters"][2]["thrust_limits"] =
      json::parse(R"({"value": [-1, 2], "unit": "N", "source": "test"})");
  document["thrusters"][2]["dynamics"] = json::parse(R"({"kind": "none"})");
  const ModelParameters p = ParseModelParameters(document, "test.json");
  EXPECT_EQ(p.thrusters[2].min_thrust_N, -1.0);
  EXPECT_EQ(p.thrusters[2].max_thrust_N, 2.0);
  EXPECT_EQ(p.thrusters[2].dynamics.kind, ActuatorDynamics::Kind::kNone);
  EXPECT_EQ(p.thrusters[2].dynamics.order(), 0);
  EXPECT_EQ(p.thrusters[3], testing::PaperParameters().thrusters[3]);
}

// A third-order denominator with positive coefficients can still be unstable: c1 c2 < c3
// (Routh-Hurwitz). (s + 3)(s^2 - s + 4) = s^3 + 2 s^2 + s + 12 has roots 0.5 +- 1.94j.
TEST(ModelParametersTest, ThirdOrderTransferFunctionsAreCheckedByRouthHurwitz) {
  json document = ModelDocument("bluerov2_heavy.json");
  json& dynamics = document["thruster_types"]["T200"]["dynamics"];
  dynamics["numerator"]["value"] = json::parse("[12]");
  dynamics["denominator"]["value"] = json::parse("[1, 2, 1, 12]");
  try {
    ParseModelParameters(document, "test.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    const std::string prefix =
        "test.json: /thruster_types/T200/dynamics/denominator/value: [1,2,1,12]: expected a "
        "stable denominator, every root in the open left half-plane (its rightmost root has real "
        "part ";
    ASSERT_EQ(message.rfind(prefix, 0), 0u) << message;
    // The companion matrix's eigenvalues, to rounding.
    EXPECT_NEAR(std::stod(message.substr(prefix.size())), 0.5, 1e-12) << message;
  }
  // Stable, c1 c2 = 6 > c3 = 1; a_0 = 2 is normalised away; a numerator of lower degree.
  dynamics["numerator"]["value"] = json::parse("[2]");
  dynamics["denominator"]["value"] = json::parse("[2, 4, 6, 2]");
  const ModelParameters p = ParseModelParameters(document, "test.json");
  EXPECT_EQ(p.thrusters[0].dynamics.numerator, std::vector<double>{2.0});
  EXPECT_EQ(p.thrusters[0].dynamics.denominator, (std::vector<double>{2.0, 4.0, 6.0, 2.0}));
  EXPECT_EQ(p.thrusters[0].dynamics.order(), 3);
}

TEST(ModelParametersTest, RealisticModelParses) {
  const std::string path =
      (std::filesystem::path(DefaultModelPath()).parent_path() / "realistic_uvms.json").string();
  EXPECT_NO_THROW(LoadModelParameters(path));
}

TEST(ModelParametersTest, EveryShippedModelParsesAndBuilds) {
  int models = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(DefaultModelPath()).parent_path())) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    ++models;
    const ModelParameters p = LoadModelParameters(entry.path().string());
    EXPECT_GE(p.num_joints(), 1);
    EXPECT_LE(p.num_joints(), kMaxJoints);
    EXPECT_NO_THROW(UvmsModel{p});
  }
  EXPECT_GE(models, 3);
}

TEST(ModelParametersTest, RigidSwitchLeavesTheRigidBodiesOnly) {
  ModelParameters p = testing::PaperParameters();
  EXPECT_EQ(ApplyRigidSwitch(p), p) << "the switch is off in the paper's file";
  p.rigid = true;
  const ModelParameters rigid = ApplyRigidSwitch(p);
  EXPECT_EQ(rigid.added_mass, Matrix6::Zero());
  EXPECT_EQ(rigid.quadratic_drag, Vector6::Zero());
  EXPECT_EQ(rigid.vehicle.buoyancy_fraction, 0.0);
  for (const BodyParameters& link : rigid.links) EXPECT_EQ(link.buoyancy_fraction, 0.0);
  // Everything else is kept: the bodies differ from the originals by their buoyancy only.
  BodyParameters vehicle = rigid.vehicle;
  vehicle.buoyancy_fraction = p.vehicle.buoyancy_fraction;
  EXPECT_EQ(vehicle, p.vehicle);
  for (int i = 0; i < p.num_joints(); ++i) {
    BodyParameters link = rigid.links[i];
    link.buoyancy_fraction = p.links[i].buoyancy_fraction;
    EXPECT_EQ(link, p.links[i]);
  }
  EXPECT_EQ(rigid.joints, p.joints);
  EXPECT_EQ(rigid.gravity_mps2, p.gravity_mps2);

  json document = PaperDocument();
  document["rigid"] = true;
  EXPECT_TRUE(ParseModelParameters(document, "test.json").rigid);
}

// Rigid, the linear drag goes with the quadratic; the actuators are no hydrodynamics and stay.
TEST(ModelParametersTest, RigidSwitchZeroesLinearDragAndKeepsTheActuators) {
  ModelParameters p = LoadModelParameters(
      (std::filesystem::path(DefaultModelPath()).parent_path() / "bluerov2_heavy.json").string());
  ASSERT_NE(p.linear_drag, Vector6::Zero());
  p.rigid = true;
  const ModelParameters rigid = ApplyRigidSwitch(p);
  EXPECT_EQ(rigid.linear_drag, Vector6::Zero());
  EXPECT_EQ(rigid.quadratic_drag, Vector6::Zero());
  EXPECT_EQ(rigid.thrusters, p.thrusters);
  EXPECT_EQ(rigid.joint_actuators, p.joint_actuators);
}

// The test arms (plant_testing.h) are arms the parser would accept, with the spread the suites
// rely on: axes in varied directions, valid inertias, masses and buoyancies in their ranges.
TEST(ChainParametersTest, DrawsValidVariedArms) {
  for (int n = 1; n <= kMaxJoints; ++n) {
    SCOPED_TRACE(n);
    const ModelParameters p = testing::ChainParameters(n, testing::kChainSeed);
    ASSERT_EQ(p.num_joints(), n);
    ASSERT_EQ(p.joints.size(), p.links.size());
    EXPECT_EQ(p.vehicle, testing::PaperParameters().vehicle);
    double smallest_angle_cosine = 1.0;  // |cos| of the angle between the least parallel pair
    for (int i = 0; i < n; ++i) {
      const JointParameters& joint = p.joints[i];
      const BodyParameters& link = p.links[i];
      EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-15);
      EXPECT_LE(joint.origin_m.norm(), 0.3);
      EXPECT_GE(link.mass_kg, 0.5);
      EXPECT_LE(link.mass_kg, 5.0);
      EXPECT_LE(link.center_of_mass_m.norm(), 0.2);
      EXPECT_LE(link.center_of_buoyancy_m.norm(), 0.2);
      EXPECT_GE(link.buoyancy_fraction, 0.5);
      EXPECT_LE(link.buoyancy_fraction, 1.2);
      EXPECT_EQ(link.inertia_kgm2, link.inertia_kgm2.transpose());
      const Vector3 moments =
          Eigen::SelfAdjointEigenSolver<Matrix3>(link.inertia_kgm2).eigenvalues();
      EXPECT_GT(moments[0], 0.0);
      EXPECT_LE(moments[2], moments[0] + moments[1]);  // the triangle inequality
      for (int j = 0; j < i; ++j) {
        smallest_angle_cosine =
            std::min(smallest_angle_cosine, std::abs(joint.axis.dot(p.joints[j].axis)));
      }
    }
    // Not all parallel: some pair of axes at least 25 degrees apart.
    if (n >= 2) {
      EXPECT_LT(smallest_angle_cosine, 0.9);
    }
    EXPECT_NO_THROW(UvmsModel{p});
  }
  EXPECT_NE(testing::ChainParameters(4, 1), testing::ChainParameters(4, 2));
  EXPECT_EQ(testing::ChainParameters(4, 1), testing::ChainParameters(4, 1));
}

struct BadInput {
  std::string name;
  std::function<void(json&)> edit;
  std::string path;      ///< JSON pointer the message must name
  std::string expected;  ///< what the message must say was expected, exactly
  /// The value the message must show, when it is not the one at `path` in the edited document
  /// (a default the file leaves out).
  std::string shown_value = "";
  /// The shipped model file the case edits.
  std::string model = "paper_uvms.json";
};

std::ostream& operator<<(std::ostream& os, const BadInput& c) { return os << c.name; }

json::json_pointer Pointer(const std::string& path) { return json::json_pointer(path); }

// Long: a table of 88 bad model files, one case each; splitting it would scatter them.
std::vector<BadInput> BadInputs() {
  const auto set = [](const std::string& path, json value) {
    return [path, value](json& d) { d[Pointer(path)] = value; };
  };
  const auto erase = [](const std::string& parent, const std::string& key) {
    return [parent, key](json& d) { d[Pointer(parent)].erase(key); };
  };
  const std::string required = "a value (the key is required)";
  const std::string kHeavy = "bluerov2_heavy.json";
  const std::string kPaperType = "/thruster_types/paper_thruster";
  const std::string kT200 = "/thruster_types/T200";
  const std::string kLimitsExpected =
      "[min, max] with min <= 0 < max: the largest reverse thrust as a signed value, then the "
      "largest forward thrust [N]";
  const std::string kLinkCount = "an array of 1 to " + std::to_string(kMaxJoints) + " elements";
  return {
      {"MissingVehicleMass", erase("/vehicle", "mass"), "/vehicle/mass", required},
      {"MissingLinkMass", erase("/links/1", "mass"), "/links/1/mass", required},
      {"MissingMassValue", erase("/vehicle/mass", "value"), "/vehicle/mass/value", required},
      {"MissingSource", erase("/gravity", "source"), "/gravity/source", required},
      {"NegativeMass", set("/links/1/mass/value", -1.0), "/links/1/mass/value",
       "a finite number in (0, 1e+06] [kg]"},
      {"ZeroMass", set("/vehicle/mass/value", 0.0), "/vehicle/mass/value",
       "a finite number in (0, 1e+06] [kg]"},
      {"MassNotANumber", set("/vehicle/mass/value", "heavy"), "/vehicle/mass/value",
       "a finite number in (0, 1e+06] [kg]"},
      {"MassABoolean", set("/vehicle/mass/value", true), "/vehicle/mass/value",
       "a finite number in (0, 1e+06] [kg]"},
      {"GravityTooLarge", set("/gravity/value", 981.0), "/gravity/value",
       "a finite number in [0, 100] [m/s^2]"},
      // Semi-definite: a zero principal moment is refused too.
      {"SingularInertia",
       set("/vehicle/inertia/value", json::parse("[[1, 0, 0], [0, 1, 0], [0, 0, 0]]")),
       "/vehicle/inertia/value",
       "a positive-definite matrix (its smallest eigenvalue is 0 [kg m^2])"},
      {"NegativeInertia",
       set("/links/0/inertia/value", json::parse("[[-1, 0, 0], [0, 1, 0], [0, 0, 1]]")),
       "/links/0/inertia/value",
       "a positive-definite matrix (its smallest eigenvalue is -1 [kg m^2])"},
      {"AsymmetricInertia",
       set("/vehicle/inertia/value", json::parse("[[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]")),
       "/vehicle/inertia/value", "a symmetric matrix"},
      // Positive definite, but no rigid body has it: 3 > 1 + 1.
      {"InertiaBreakingTriangleInequality",
       set("/links/1/inertia/value", json::parse("[[1, 0, 0], [0, 1, 0], [0, 0, 3]]")),
       "/links/1/inertia/value",
       "principal moments satisfying the triangle inequality I3 <= I1 + I2"},
      {"InertiaFlat", set("/vehicle/inertia/value", json::parse("[1, 0, 0, 0, 1, 0, 0, 0, 1]")),
       "/vehicle/inertia/value", "a 3x3 array of numbers [kg m^2]"},
      {"InertiaRowTooShort", set("/vehicle/inertia/value/2", json::parse("[0, 1]")),
       "/vehicle/inertia/value/2", "an array of 3 numbers, each a finite number"},
      {"InertiaEntryNotANumber", set("/vehicle/inertia/value/1/2", "x"),
       "/vehicle/inertia/value/1/2", "a finite number in [-1e+06, 1e+06] [kg m^2]"},
      {"AddedMassTooShort", set("/vehicle/added_mass/value", json::parse("[1, 2, 3, 4, 5]")),
       "/vehicle/added_mass/value", "an array of 6 numbers, each a finite number"},
      {"DragTooLong", set("/vehicle/quadratic_drag/value", json::parse("[1, 2, 3, 4, 5, 6, 7]")),
       "/vehicle/quadratic_drag/value", "an array of 6 numbers, each a finite number"},
      {"NegativeDrag", set("/vehicle/quadratic_drag/value/3", -0.01),
       "/vehicle/quadratic_drag/value/3", "a finite number in [0, 1e+06] [kg m^2]"},
      {"NegativeAddedMass", set("/vehicle/added_mass/value/0", -1), "/vehicle/added_mass/value/0",
       "a finite number in [0, 1e+06] [kg]"},
      {"CenterOfMassTooShort", set("/links/1/center_of_mass/value", json::parse("[0, 0]")),
       "/links/1/center_of_mass/value", "an array of 3 numbers, each a finite number"},
      // One link above the capacity kMaxJoints; no links at all.
      {"MoreLinksThanTheCapacity", [](json& d) { ExtendToLinks(d, kMaxJoints + 1); }, "/links",
       kLinkCount},
      {"NoLinks", set("/links", json::array()), "/links", kLinkCount},
      {"LinksNotAnArray", set("/links", json::object()), "/links", kLinkCount},
      {"MissingMassOfAFourthLink",
       [](json& d) {
         ExtendToLinks(d, 4);
         d["links"][3].erase("mass");
       },
       "/links/3/mass", required},
      {"DuplicateJointName",
       [](json& d) {
         ExtendToLinks(d, 4);
         d["links"][1]["joint"]["name"] = "elbow";
         d["links"][3]["joint"]["name"] = "elbow";
       },
       "/links/3/joint/name", "a joint name not used by an earlier joint"},
      // A file's default name taken explicitly by an earlier joint collides too.
      {"NameTakenFromADefault", set("/links/0/joint/name", "q2"), "/links/1/joint/name",
       "a joint name not used by an earlier joint", "\"q2\""},
      {"JointNameNotAString", set("/links/1/joint/name", 2), "/links/1/joint/name", "a string"},
      {"ZeroAxis", set("/links/1/joint/axis/value", json::parse("[0, 0, 0]")),
       "/links/1/joint/axis/value", "a unit vector"},
      {"JointNotAnObject", set("/links/0/joint", 3), "/links/0/joint", "an object"},
      {"UnknownTopLevelKey", set("/massx", 1.0), "/massx",
       "one of the keys: schema, name, description, rigid, gravity, water_density, vehicle, links, "
       "end_effector, thruster_types, thrusters, joint_actuators, $schema"},
      {"UnknownVehicleKey", set("/vehicle/mass_kg", 85.2), "/vehicle/mass_kg",
       "one of the keys: mass, inertia, buoyancy_fraction, center_of_buoyancy, added_mass, "
       "quadratic_drag, linear_drag"},
      {"UnknownQuantityKey", set("/links/0/mass/valeu", 2.6), "/links/0/mass/valeu",
       "one of the keys: value, unit, source, note; did you mean \"value\"?"},
      {"WrongSchema", set("/schema", "uvmsbench.model/2"), "/schema", "one of: uvmsbench.model/1"},
      {"NameNotAString", set("/name", 7), "/name", "a string"},
      {"RigidNotABoolean", set("/rigid", 1), "/rigid", "true or false"},
      {"WrongUnit", set("/vehicle/mass/unit", "g"), "/vehicle/mass/unit", "the unit \"kg\""},
      {"WrongUnitOfACoefficientVector", set("/vehicle/quadratic_drag/unit", "kg/m"),
       "/vehicle/quadratic_drag/unit",
       "the unit [\"kg/m\",\"kg/m\",\"kg/m\",\"kg m^2\",\"kg m^2\",\"kg m^2\"]"},
      {"EmptySource", set("/vehicle/mass/source", ""), "/vehicle/mass/source",
       "a non-empty string saying where the value comes from"},
      {"NonUnitAxis", set("/links/1/joint/axis/value", json::parse("[0, 0.5, 0]")),
       "/links/1/joint/axis/value", "a unit vector"},

      // Linear drag (bluerov2_heavy.json has it).
      {"NegativeLinearDrag", set("/vehicle/linear_drag/value/2", -1.0),
       "/vehicle/linear_drag/value/2", "a finite number in [0, 1e+06] [kg/s]", "", kHeavy},
      {"WrongLinearDragUnit", set("/vehicle/linear_drag/unit", "N s/m"),
       "/vehicle/linear_drag/unit",
       "the unit [\"kg/s\",\"kg/s\",\"kg/s\",\"kg m^2/s\",\"kg m^2/s\",\"kg m^2/s\"]", "", kHeavy},

      // Thruster geometry and limits (the paper's assumed layout).
      {"ZeroThrusterDirection", set("/thrusters/0/direction/value", json::parse("[0, 0, 0]")),
       "/thrusters/0/direction/value", "a unit vector to 1e-09 (its norm is 0)"},
      {"NonUnitThrusterDirection", set("/thrusters/5/direction/value", json::parse("[1, 1, 0]")),
       "/thrusters/5/direction/value", "a unit vector to 1e-09 (its norm is 1.4142135623730951)"},
      {"ThrustLimitsOutOfOrder",
       set(kPaperType + "/thrust_limits/value", json::parse("[100, -100]")),
       kPaperType + "/thrust_limits/value", kLimitsExpected},
      {"ThrustLimitsWithoutReverse",
       set(kPaperType + "/thrust_limits/value", json::parse("[10, 100]")),
       kPaperType + "/thrust_limits/value", kLimitsExpected},
      {"ThrustLimitsWrongUnit", set(kPaperType + "/thrust_limits/unit", "kgf"),
       kPaperType + "/thrust_limits/unit", "the unit \"N\""},
      {"ThrustLimitsMissing", erase(kPaperType, "thrust_limits"), "/thrusters/0/thrust_limits",
       required},
      {"TooManyThrusters",
       [](json& d) {
         for (int i = 9; i <= kMaxThrusters + 1; ++i) {
           json copy = d["thrusters"][0];
           std::string name = "t";  // appended, as above
           name += std::to_string(i);
           copy["name"] = name;
           d["thrusters"].push_back(copy);
         }
       },
       "/thrusters", "an array of 0 to " + std::to_string(kMaxThrusters) + " elements"},
      {"DuplicateThrusterName", set("/thrusters/3/name", "t1"), "/thrusters/3/name",
       "a thruster name not used by an earlier thruster"},
      {"ThrusterNameNotAnIdentifier", set("/thrusters/1/name", "t 2"), "/thrusters/1/name",
       "an identifier [A-Za-z_][A-Za-z0-9_]*"},
      // A type no thruster names is checked all the same.
      {"BadUnusedType",
       set("/thruster_types/spare",
           json::parse(R"({"thrust_limits": {"value": [1, 2], "unit": "N", "source": "x"}})")),
       "/thruster_types/spare/thrust_limits/value", kLimitsExpected},
      {"UnknownThrusterType", set("/thrusters/2/type", "T500"), "/thrusters/2/type",
       "the name of one of the thruster_types"},
      {"UnknownThrusterKey", set("/thrusters/0/positon", 1.0), "/thrusters/0/positon",
       "one of the keys: name, type, position, direction, thrust_limits, dynamics, curve, note; "
       "did you mean \"position\"?"},

      // Thruster dynamics: first order (the paper's), transfer function (the T200's).
      {"ZeroTimeConstant", set(kPaperType + "/dynamics/time_constant/value", 0.0),
       kPaperType + "/dynamics/time_constant/value", "a finite number in (0, 1000] [s]"},
      {"TimeConstantInMilliseconds", set(kPaperType + "/dynamics/time_constant/unit", "ms"),
       kPaperType + "/dynamics/time_constant/unit", "the unit \"s\""},
      {"UnknownDynamicsKind", set(kPaperType + "/dynamics/kind", "second_order"),
       kPaperType + "/dynamics/kind", "one of: none, first_order, transfer_function"},
      {"NumeratorForAFirstOrderLag",
       set(kPaperType + "/dynamics/numerator", json::parse(R"({"value": [1], "unit": "-"})")),
       kPaperType + "/dynamics/numerator", "no numerator for the kind \"first_order\""},
      {"UnstableTransferFunction",
       set(kT200 + "/dynamics/denominator/value", json::parse("[1, -1]")),
       kT200 + "/dynamics/denominator/value",
       "a stable denominator, every root in the open left half-plane (its rightmost root has real "
       "part 1 [1/s])",
       "", kHeavy},
      {"ImproperTransferFunction",
       [kT200](json& d) {
         d[Pointer(kT200 + "/dynamics/numerator/value")] = json::parse("[1, 2, 1]");
         d[Pointer(kT200 + "/dynamics/denominator/value")] = json::parse("[1, 1]");
       },
       kT200 + "/dynamics/numerator/value",
       "a proper transfer function: at most 2 coefficients, the numerator's degree at most the "
       "denominator's 1",
       "", kHeavy},
      {"NonUnitDcGain", set(kT200 + "/dynamics/numerator/value/1", 217400.0),
       kT200 + "/dynamics/numerator/value",
       "a unit DC gain b_m / a_k = 1 to 1e-09 (it is 2); normalise the coefficients and say so in "
       "the source",
       "", kHeavy},
      {"ZeroLeadingCoefficient",
       set(kT200 + "/dynamics/denominator/value", json::parse("[0, 89, 9258, 108700]")),
       kT200 + "/dynamics/denominator/value",
       "a leading coefficient a_0 != 0 (highest power of s first)", "", kHeavy},
      {"OrderAboveTheCapacity",
       set(kT200 + "/dynamics/denominator/value", json::parse("[1, 1, 1, 1, 1]")),
       kT200 + "/dynamics/denominator/value",
       "an array of 2 to 4 numbers, each a finite number [-]", "", kHeavy},
      {"CoefficientsWrongUnit", set(kT200 + "/dynamics/numerator/unit", "s"),
       kT200 + "/dynamics/numerator/unit", "the unit \"-\"", "", kHeavy},
      {"TransferFunctionWithoutSource", erase(kT200 + "/dynamics", "source"),
       kT200 + "/dynamics/source", required, "", kHeavy},

      // Thrust curves.
      {"CurveNotIncreasing",
       set(kT200 + "/curve/thrust/value", json::parse("[-39.9079290382, -1, -1, 51.4362273207]")),
       kT200 + "/curve/thrust/value", "strictly increasing thrusts [N]", "", kHeavy},
      {"CurveNotSpanningTheLimits", set(kT200 + "/curve/thrust/value/0", -39.0),
       kT200 + "/curve/thrust/value",
       "thrusts spanning the thrust limits [-39.9079290382, 51.4362273207] [N]", "", kHeavy},
      {"CurveNegativePower", set(kT200 + "/curve/power/value/3", -1.0),
       kT200 + "/curve/power/value/3", "a finite number in [0, 1e+06] [W]", "", kHeavy},
      {"CurveColumnsOfDifferentLengths",
       [kT200](json& d) { d[Pointer(kT200 + "/curve/command/value")].erase(0); },
       kT200 + "/curve/command/value",
       "an array of 39 numbers, each a finite number in [-1000, 1000] [V]", "", kHeavy},
      {"CurveCommandWrongUnit", set(kT200 + "/curve/command/unit", "us"),
       kT200 + "/curve/command/unit", "the unit \"V\"", "", kHeavy},

      // Joint actuators.
      {"JointActuatorsOnePerJoint", [](json& d) { d["joint_actuators"].erase(1); },
       "/joint_actuators", "an array of 2 elements, one per joint"},
      {"JointActuatorsNotAnArray", set("/joint_actuators", json::object()), "/joint_actuators",
       "an array of 2 elements, one per joint"},
      {"JointActuatorZeroTorque", set("/joint_actuators/0/max_torque/value", 0.0),
       "/joint_actuators/0/max_torque/value", "a finite number in (0, 1e+06] [N m]"},
      {"JointActuatorOutOfOrder", set("/joint_actuators/1/joint", "q1"), "/joint_actuators/1/joint",
       "the name of joint 2, \"q2\" (one entry per joint, in order)"},
      {"JointActuatorTransferFunction",
       set("/joint_actuators/0/dynamics/kind", "transfer_function"),
       "/joint_actuators/0/dynamics/kind", "one of: none, first_order"},

      // The links' strips and the water density (issue 13).
      {"WaterDensityZero", set("/water_density/value", 0.0), "/water_density/value",
       "a finite number in (0, 2000] [kg/m^3]"},
      {"WaterDensityUnit", set("/water_density/unit", "kg/m3"), "/water_density/unit",
       "the unit \"kg/m^3\""},
      {"StripZeroDiameter", set("/links/1/strip/diameter/value", 0.0),
       "/links/1/strip/diameter/value", "a finite number in (0, 10] [m]"},
      {"StripNegativeLength", set("/links/1/strip/length/value", -0.3),
       "/links/1/strip/length/value", "a finite number in (0, 100] [m]"},
      {"StripAxisNotUnit", set("/links/1/strip/axis/value", json::array({1.0, 1.0, 0.0})),
       "/links/1/strip/axis/value", "a unit vector"},
      {"StripNegativeDragCoefficient", set("/links/1/strip/drag_coefficient/value", -1.0),
       "/links/1/strip/drag_coefficient/value", "a finite number in [0, 100] [-]"},
      {"StripAddedMassCoefficientUnit", set("/links/0/strip/added_mass_coefficient/unit", "kg"),
       "/links/0/strip/added_mass_coefficient/unit", "the unit \"-\""},
      {"StripAxialDragWithoutSource", erase("/links/1/strip/axial_drag_coefficient", "source"),
       "/links/1/strip/axial_drag_coefficient/source", required},
      {"StripNoGaussPoints", set("/links/1/strip/gauss_points/value", 0),
       "/links/1/strip/gauss_points/value", "an integer in [1, 16] [-]"},
      {"StripTooManyGaussPoints", set("/links/1/strip/gauss_points/value", 17),
       "/links/1/strip/gauss_points/value", "an integer in [1, 16] [-]"},
      {"StripFractionalGaussPoints", set("/links/1/strip/gauss_points/value", 2.5),
       "/links/1/strip/gauss_points/value", "an integer in [1, 16] [-]"},
      {"UnknownStripKey", set("/links/1/strip/diameters", 0.1), "/links/1/strip/diameters",
       "one of the keys: diameter, length, start, axis, drag_coefficient, axial_drag_coefficient, "
       "added_mass_coefficient, gauss_points, note; did you mean \"diameter\"?"},
      {"StripMissingDiameter", erase("/links/1/strip", "diameter"), "/links/1/strip/diameter",
       required},
  };
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, RefusedWithFilePathValueAndBound) {
  json document = ModelDocument(GetParam().model);
  GetParam().edit(document);
  // "FILE: PATH: VALUE: expected BOUND" on one line, VALUE as the edited document holds it.
  const json::json_pointer pointer = Pointer(GetParam().path);
  const std::string value = !GetParam().shown_value.empty() ? GetParam().shown_value
                            : document.contains(pointer)    ? ShowJson(document[pointer])
                                                            : "missing";
  try {
    ParseModelParameters(document, "test.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.json: " + GetParam().path + ": " + value + ": expected " + GetParam().expected);
  }
}

INSTANTIATE_TEST_SUITE_P(ModelFile, BadInputTest, ::testing::ValuesIn(BadInputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

TEST(ModelParametersTest, FourLinksWithNamedJointsParse) {
  const json document = FourLinkDocument();
  const ModelParameters p = ParseModelParameters(document, "test.json");
  EXPECT_EQ(p.num_joints(), 4);
  EXPECT_EQ(p.num_dof(), 10);
  ASSERT_EQ(p.links.size(), 4u);
  ASSERT_EQ(p.joints.size(), 4u);
  EXPECT_EQ(p.joints[0].name, "pan");
  EXPECT_EQ(p.joints[1].name, "shoulder");
  EXPECT_EQ(p.joints[2].name, "elbow");
  EXPECT_EQ(p.joints[3].name, "wrist");
  // The copies are the paper's link 2, read in full.
  const ModelParameters paper = testing::PaperParameters();
  for (int i = 2; i < 4; ++i) EXPECT_EQ(p.links[i], paper.links[1]) << "link " << i;
  EXPECT_EQ(p.joints[3].axis, Vector3::UnitX());
  EXPECT_EQ(p.joints[2].origin_m, paper.joints[1].origin_m);
  EXPECT_EQ(DofVocabulary::Of(p).Order(), "x y z phi theta psi pan shoulder elbow wrist");
  // A model of it has 6 + 4 DOF.
  const UvmsModel model(p);
  EXPECT_EQ(model.num_dof(), 10);
  EXPECT_EQ(model.num_bodies(), 5);
  EXPECT_EQ(model.MassMatrix(DofVector::Zero(10)).rows(), 10);
}

TEST(ModelParametersTest, JointsWithoutNamesAreNamedQ1ToQn) {
  json document = PaperDocument();
  ExtendToLinks(document, kMaxJoints);
  const ModelParameters p = ParseModelParameters(document, "test.json");
  ASSERT_EQ(p.num_joints(), kMaxJoints);
  EXPECT_EQ(p.num_dof(), kMaxDof);
  std::string expected = "x y z phi theta psi";
  for (int i = 1; i <= kMaxJoints; ++i) expected += " q" + std::to_string(i);
  EXPECT_EQ(DofVocabulary::Of(p).Order(), expected);
}

std::string LoadError(const std::string& path) {
  try {
    LoadModelParameters(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ModelParametersTest, UnreadableFileNamesTheFile) {
  EXPECT_EQ(LoadError("/nonexistent/model.json"),
            "/nonexistent/model.json: /: unreadable (No such file or directory): expected a "
            "readable model file");
}

// The same refusal read from a file: the message names the file by its path.
TEST(ModelParametersTest, LinksAboveTheCapacityInAFileAreRefusedWithItsPath) {
  const std::string path =
      (std::filesystem::path(::testing::TempDir()) / "model_parameters_test_too_many_links.json")
          .string();
  json document = PaperDocument();
  ExtendToLinks(document, kMaxJoints + 1);
  std::ofstream(path) << document.dump(2);
  EXPECT_EQ(LoadError(path), path + ": /links: " + ShowJson(document["links"]) +
                                 ": expected an array of 1 to " + std::to_string(kMaxJoints) +
                                 " elements");
  std::filesystem::remove(path);
}

TEST(ModelParametersTest, MalformedFileNamesLineAndColumn) {
  const std::string path =
      (std::filesystem::path(::testing::TempDir()) / "model_parameters_test_malformed.json")
          .string();
  std::ofstream(path) << "{\n  \"schema\": \"uvmsbench.model/1\",\n}\n";  // trailing comma
  const std::string message = LoadError(path);
  EXPECT_EQ(message.rfind(path + ": /: not JSON at line 3, column 1: expected valid JSON (", 0), 0u)
      << message;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace model_parameters_test
}  // namespace uvms
