// Model files: the shipped ones parse, and a bad one is refused with an InputError whose one-line
// message names the file, the JSON path (RFC 6901 pointer) and the bound it violates.

#include "plant/model_parameters.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "plant/input_error.h"
#include "tests/plant/plant_testing.h"

namespace uvms {
namespace {

using nlohmann::json;

json PaperDocument() {
  std::ifstream file(DefaultModelPath());
  return json::parse(file);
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

TEST(ModelParametersTest, RealisticModelParses) {
  const std::string path =
      (std::filesystem::path(DefaultModelPath()).parent_path() / "realistic_uvms.json").string();
  EXPECT_NO_THROW(LoadModelParameters(path));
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
  for (int i = 0; i < kNumJoints; ++i) {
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

struct BadInput {
  std::string name;
  std::function<void(json&)> edit;
  std::string path;   ///< JSON pointer the message must name
  std::string bound;  ///< what the message must say was expected
};

std::ostream& operator<<(std::ostream& os, const BadInput& c) { return os << c.name; }

json::json_pointer Pointer(const std::string& path) { return json::json_pointer(path); }

std::vector<BadInput> BadInputs() {
  const auto set = [](const std::string& path, json value) {
    return [path, value](json& d) { d[Pointer(path)] = value; };
  };
  const auto erase = [](const std::string& parent, const std::string& key) {
    return [parent, key](json& d) { d[Pointer(parent)].erase(key); };
  };
  return {
      {"MissingVehicleMass", erase("/vehicle", "mass"), "/vehicle/mass", "required"},
      {"MissingLinkMass", erase("/links/1", "mass"), "/links/1/mass", "required"},
      {"MissingMassValue", erase("/vehicle/mass", "value"), "/vehicle/mass/value", "required"},
      {"NegativeMass", set("/links/1/mass/value", -1.0), "/links/1/mass/value", "(0, "},
      {"ZeroMass", set("/vehicle/mass/value", 0.0), "/vehicle/mass/value", "(0, "},
      {"NonPositiveDefiniteInertia",
       set("/vehicle/inertia/value", json::parse("[[1, 2, 0], [2, 1, 0], [0, 0, 1]]")),
       "/vehicle/inertia/value", "positive-definite"},
      {"NegativeInertia",
       set("/links/0/inertia/value", json::parse("[[-1, 0, 0], [0, 1, 0], [0, 0, 1]]")),
       "/links/0/inertia/value", "positive-definite"},
      {"AsymmetricInertia",
       set("/vehicle/inertia/value", json::parse("[[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]")),
       "/vehicle/inertia/value", "symmetric"},
      // Positive definite, but no rigid body has it: 3 > 1 + 1.
      {"InertiaBreakingTriangleInequality",
       set("/links/1/inertia/value", json::parse("[[1, 0, 0], [0, 1, 0], [0, 0, 3]]")),
       "/links/1/inertia/value", "triangle inequality"},
      {"InertiaRowTooShort", set("/vehicle/inertia/value/2", json::parse("[0, 1]")),
       "/vehicle/inertia/value/2", "array of 3"},
      {"AddedMassTooShort", set("/vehicle/added_mass/value", json::parse("[1, 2, 3, 4, 5]")),
       "/vehicle/added_mass/value", "array of 6"},
      {"DragTooLong", set("/vehicle/quadratic_drag/value", json::parse("[1, 2, 3, 4, 5, 6, 7]")),
       "/vehicle/quadratic_drag/value", "array of 6"},
      {"CenterOfMassTooShort", set("/links/1/center_of_mass/value", json::parse("[0, 0]")),
       "/links/1/center_of_mass/value", "array of 3"},
      {"TooManyLinks", [](json& d) { d["links"].push_back(d["links"][1]); }, "/links",
       "array of 2"},
      {"UnknownTopLevelKey", set("/massx", 1.0), "/massx", "no such key"},
      {"UnknownVehicleKey", set("/vehicle/mass_kg", 85.2), "/vehicle/mass_kg", "no such key"},
      {"UnknownQuantityKey", set("/links/0/mass/valeu", 2.6), "/links/0/mass/valeu", "no such key"},
      {"WrongUnit", set("/vehicle/mass/unit", "g"), "/vehicle/mass/unit", "\"kg\""},
      {"NegativeDrag", set("/vehicle/quadratic_drag/value/3", -0.01),
       "/vehicle/quadratic_drag/value/3", "[0, "},
      {"MassNotANumber", set("/vehicle/mass/value", "heavy"), "/vehicle/mass/value", "a number"},
      {"NonUnitAxis", set("/links/1/joint/axis/value", json::parse("[0, 0.5, 0]")),
       "/links/1/joint/axis/value", "unit vector"},
      {"MissingSource", erase("/gravity", "source"), "/gravity/source", "required"},
  };
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, RefusedWithFilePathAndBound) {
  json document = PaperDocument();
  GetParam().edit(document);
  try {
    ParseModelParameters(document, "test.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    // "FILE: PATH: VALUE: expected BOUND" on one line.
    EXPECT_EQ(message.rfind("test.json: " + GetParam().path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("expected"), std::string::npos) << message;
    EXPECT_NE(message.find(GetParam().bound), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(ModelFile, BadInputTest, ::testing::ValuesIn(BadInputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

TEST(ModelParametersTest, UnreadableFileNamesTheFile) {
  try {
    LoadModelParameters("/nonexistent/model.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace uvms
