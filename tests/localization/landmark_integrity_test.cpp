// Landmark integrity on stress frames (tests/localization/integrity_stress.hpp): streaks and
// glints across the landmarks, lamps, distractor discs, landmarks cut by the border, two close
// together, blur, noise and tilt. The figures over 10 000 frames per family come from
// landmark_integrity_bench; this keeps a few hundred of them in every test run.
#include "integrity_stress.hpp"

#include <gtest/gtest.h>

namespace apscr {
namespace {

std::string summary(const test::IntegrityTally& t) {
  std::string s = std::to_string(t.wrong_id) + " wrong IDs, " + std::to_string(t.shown_id) +
                  " IDs the frame shows, " + std::to_string(t.phantom) + " phantoms, " +
                  std::to_string(t.clean_detected) + " of " + std::to_string(t.clean_visible) +
                  " clean landmarks detected";
  for (const std::string& e : t.examples) s += "\n  " + e;
  return s;
}

TEST(LandmarkIntegrity, Ir3x3StressFramesGiveNoWrongIdAndNoPhantom) {
  const test::IntegrityTally t = test::runIntegrityStress(false, 500, 11);
  EXPECT_EQ(t.wrong_id, 0) << summary(t);
  EXPECT_EQ(t.shown_id, 0) << summary(t);
  EXPECT_EQ(t.phantom, 0) << summary(t);
  ASSERT_GT(t.clean_visible, 250) << summary(t);
  EXPECT_GE(t.clean_detected, t.clean_visible - t.clean_visible / 100) << summary(t);
  EXPECT_GT(t.rejected, 20) << "the frames hold uncertain landmarks: " << summary(t);
  EXPECT_LT(t.mark_error_max_px, 0.5) << summary(t);
}

// circle4x4: dark cables across the white ceiling, dark dots, a second marker close by, blur
// to 1.5 px on markers 28 px across. A dot lying wholly over a disc makes the frame show
// another ID (shown_id): no detector can tell, and such a misread is at most 2 bits from the
// truth, which a map whose IDs differ in 3 bits or more never takes (apscr map check).
TEST(LandmarkIntegrity, Circle4x4StressFramesGiveNoWrongIdAndNoPhantom) {
  const test::IntegrityTally t = test::runIntegrityStress(true, 600, 11);
  EXPECT_EQ(t.wrong_id, 0) << summary(t);
  EXPECT_EQ(t.phantom, 0) << summary(t);
  EXPECT_EQ(t.shown_id, t.shown_id_within_2_flips) << summary(t);
  EXPECT_EQ(t.shown_id, t.shown_id_flips_weak)
      << "a misread in a strongly read bit: " << summary(t);
  ASSERT_GT(t.clean_visible, 300) << summary(t);
  EXPECT_GE(t.clean_detected, t.clean_visible - t.clean_visible / 100) << summary(t);
  EXPECT_GT(t.rejected, 5) << "the frames hold uncertain markers: " << summary(t);
}

}  // namespace
}  // namespace apscr
