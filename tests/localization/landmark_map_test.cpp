#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/landmark_ids.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// Every pair of proposed IDs differs in at least the distance reported, which for a plant's
// few dozen landmarks is at least 3 (a misread of 1 or 2 bits never gives another of them).
void expectCode(const IdSuggestion& s, LandmarkFamily family, std::size_t count,
                const std::vector<int>& keep = {}) {
  ASSERT_EQ(s.ids.size(), count);
  std::vector<int> all = keep;
  all.insert(all.end(), s.ids.begin(), s.ids.end());
  int closest = idBits(family);  // over pairs with a new ID in them
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_GT(all[i], 0);
    EXPECT_LT(all[i], 1 << idBits(family));
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      EXPECT_NE(all[i], all[j]);
      if (j >= keep.size()) closest = std::min(closest, hammingDistance(all[i], all[j]));
    }
  }
  EXPECT_EQ(closest, s.min_distance);
  EXPECT_TRUE(std::is_sorted(s.ids.begin(), s.ids.end()));
}

TEST(LandmarkIds, SuggestedIdsKeepTheirDistanceFromEachOtherAndFromTheKeptOnes) {
  const IdSuggestion ir = suggestIds(LandmarkFamily::Ir3x3, 24);
  expectCode(ir, LandmarkFamily::Ir3x3, 24);
  EXPECT_GE(ir.min_distance, 3);
  const IdSuggestion few = suggestIds(LandmarkFamily::Ir3x3, 2);
  expectCode(few, LandmarkFamily::Ir3x3, 2);
  EXPECT_EQ(few.min_distance, 9);  // two IDs can differ in every bit
  const IdSuggestion circle = suggestIds(LandmarkFamily::Circle4x4, 100);
  expectCode(circle, LandmarkFamily::Circle4x4, 100);
  EXPECT_GE(circle.min_distance, 3);
  const std::vector<int> keep{17, 42, 300};
  const IdSuggestion more = suggestIds(LandmarkFamily::Ir3x3, 10, keep);
  expectCode(more, LandmarkFamily::Ir3x3, 10, keep);
  EXPECT_GE(more.min_distance, 3);
  for (const int k : keep) EXPECT_EQ(std::count(more.ids.begin(), more.ids.end(), k), 0);
  // Beside a map whose own IDs are 1 bit apart, the new ones still keep 3 bits from them and
  // from each other.
  const std::vector<int> legacy{1, 2, 3, 4, 5};
  const IdSuggestion beside = suggestIds(LandmarkFamily::Ir3x3, 8, legacy);
  expectCode(beside, LandmarkFamily::Ir3x3, 8, legacy);
  EXPECT_GE(beside.min_distance, 3);
  EXPECT_EQ(suggestIds(LandmarkFamily::Circle4x4, 1).min_distance, 12);  // no pair at all
  // More than the family can tell apart at any distance: nothing.
  EXPECT_TRUE(suggestIds(LandmarkFamily::Ir3x3, 512).ids.empty());
  EXPECT_EQ(suggestIds(LandmarkFamily::Ir3x3, 511).min_distance, 1);
}

TEST(LandmarkIds, CloseIdPairsAreFoundWithinAFamilyClosestFirst) {
  std::vector<MapLandmark> ls;
  const auto add = [&](int id, LandmarkFamily f) {
    MapLandmark l;
    l.id = id;
    l.family = f;
    l.size_m = 0.1;
    ls.push_back(l);
  };
  add(0b000010001, LandmarkFamily::Ir3x3);
  add(0b000010011, LandmarkFamily::Ir3x3);  // 1 bit from the first
  add(0b111100000, LandmarkFamily::Ir3x3);
  add(0b111100110, LandmarkFamily::Ir3x3);      // 2 bits from the third
  add(0b000010011, LandmarkFamily::Circle4x4);  // another family: no conflict
  const auto pairs = closeIdPairs(LandmarkMap(ls));
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].distance, 1);
  EXPECT_EQ(pairs[0].a, 0b000010001);
  EXPECT_EQ(pairs[0].b, 0b000010011);
  EXPECT_EQ(pairs[1].distance, 2);
  EXPECT_EQ(pairs[1].family, LandmarkFamily::Ir3x3);
  EXPECT_TRUE(closeIdPairs(LandmarkMap(ls), 1).empty());
}

}  // namespace
}  // namespace apscr::localization
