#include "apscr/localization/landmark_map.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace apscr::localization {
namespace {

const char* kGoodMap = R"(landmarks:
  - id: 17
    family: ir3x3
    x: 12.0
    y: 3.5
    z: 6.0
    yaw_deg: 90.0
    pitch: 0.10
  - id: 42
    family: circle4x4
    x: 14.0
    y: 3.5
    z: 6.0
    yaw_deg: 0.0
    side: 0.30
)";

TEST(LandmarkMap, ReadsTheContractExample) {
  const LandmarkMap map = parseLandmarkMap(kGoodMap, "map.yaml");
  ASSERT_EQ(map.landmarks().size(), 2u);
  const MapLandmark* ir = map.find(LandmarkFamily::Ir3x3, 17);
  ASSERT_NE(ir, nullptr);
  EXPECT_DOUBLE_EQ(ir->centre_w.z(), 6.0);
  EXPECT_NEAR(ir->yaw_rad, std::numbers::pi / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(ir->size_m, 0.10);
  // Lattice (4, 0) is the landmark's +x axis, rotated by its yaw of 90 deg to world +y.
  const Eigen::Vector3d c = ir->ir3x3Point(4, 0);
  EXPECT_NEAR(c.x(), 12.0 + 0.2, 1e-12);
  EXPECT_NEAR(c.y(), 3.5 + 0.2, 1e-12);
  EXPECT_EQ(map.find(LandmarkFamily::Circle4x4, 17), nullptr);
  ASSERT_NE(map.find(LandmarkFamily::Circle4x4, 42), nullptr);
  EXPECT_DOUBLE_EQ(map.find(LandmarkFamily::Circle4x4, 42)->size_m, 0.30);
}

TEST(LandmarkMap, WriteThenReadIsExact) {
  const LandmarkMap map = parseLandmarkMap(kGoodMap, "map.yaml");
  const auto path = std::filesystem::path(testing::TempDir()) / "map_roundtrip.yaml";
  writeLandmarkMap(path, map);
  const LandmarkMap back = readLandmarkMap(path);
  ASSERT_EQ(back.landmarks().size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.landmarks()[i].id, map.landmarks()[i].id);
    EXPECT_EQ(back.landmarks()[i].family, map.landmarks()[i].family);
    EXPECT_DOUBLE_EQ(back.landmarks()[i].yaw_rad, map.landmarks()[i].yaw_rad);
    EXPECT_EQ(back.landmarks()[i].centre_w, map.landmarks()[i].centre_w);
  }
}

std::string entry(const std::string& body) { return "landmarks:\n  - " + body + "\n"; }

TEST(LandmarkMap, RefusedMapsNameTheEntryAndTheProblem) {
  const std::string base =
      "family: ir3x3\n    x: 1.0\n    y: 2.0\n    z: 5.0\n    yaw_deg: 0.0\n    pitch: 0.1";
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"missing id", entry(base), "landmarks[0]: missing field 'id'"},
      {"missing pitch",
       entry("id: 3\n    family: ir3x3\n    x: 1\n    y: 2\n    z: 5\n    yaw_deg: 0"),
       "landmarks[0] (id 3): missing field 'pitch'"},
      {"missing side",
       entry("id: 3\n    family: circle4x4\n    x: 1\n    y: 2\n    z: 5\n    yaw_deg: 0"),
       "missing field 'side'"},
      {"wrong type",
       entry("id: 3\n    " + std::string("family: ir3x3\n    x: left\n    y: 2.0\n    z: 5.0\n    "
                                         "yaw_deg: 0.0\n    pitch: 0.1")),
       "field 'x' has the wrong type"},
      {"id not integer", entry("id: 2.5\n    " + base), "field 'id' has the wrong type"},
      {"non-finite",
       entry("id: 3\n    family: ir3x3\n    x: .nan\n    y: 2.0\n    z: 5.0\n    yaw_deg: 0.0\n    "
             "pitch: 0.1"),
       "field 'x' is not finite"},
      {"infinite",
       entry("id: 3\n    family: ir3x3\n    x: 1.0\n    y: 2.0\n    z: .inf\n    yaw_deg: 0.0\n    "
             "pitch: 0.1"),
       "field 'z' is not finite"},
      {"unknown family",
       entry("id: 3\n    family: aruco\n    x: 1\n    y: 2\n    z: 5\n    yaw_deg: 0\n    pitch: "
             "0.1"),
       "unknown family 'aruco'"},
      {"id range", entry("id: 512\n    " + base), "id out of range 0..511"},
      {"bad pitch",
       entry("id: 3\n    family: ir3x3\n    x: 1\n    y: 2\n    z: 5\n    yaw_deg: 0\n    pitch: "
             "-0.1"),
       "'pitch' must be positive"},
      {"duplicate", "landmarks:\n  - id: 4\n    " + base + "\n  - id: 4\n    " + base,
       "landmarks[1] (id 4): duplicate"},
      {"no list", "beacons: []\n", "no 'landmarks' list"},
      {"list not a list", "landmarks: 3\n", "'landmarks' must be a list"},
      {"not yaml", "landmarks: [ {id: 1, ", "not valid YAML"},
  };
  for (const auto& c : cases) {
    try {
      (void)parseLandmarkMap(c.text, "plant.yaml");
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const MapFileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("plant.yaml"), std::string::npos) << c.name << ": " << what;
      EXPECT_NE(what.find(c.expected), std::string::npos) << c.name << ": " << what;
    }
  }
}

TEST(LandmarkMap, SameIdInTwoFamiliesIsAllowed) {
  const std::string text =
      "landmarks:\n"
      "  - {id: 4, family: ir3x3, x: 1, y: 2, z: 5, yaw_deg: 0, pitch: 0.1}\n"
      "  - {id: 4, family: circle4x4, x: 3, y: 2, z: 5, yaw_deg: 0, side: 0.3}\n";
  EXPECT_EQ(parseLandmarkMap(text, "m").landmarks().size(), 2u);
}

TEST(LandmarkMap, MissingFileIsNamed) {
  EXPECT_THROW((void)readLandmarkMap("/nonexistent/map.yaml"), MapFileError);
}

}  // namespace
}  // namespace apscr::localization
