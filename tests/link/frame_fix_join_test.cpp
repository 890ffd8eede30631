// The one join of a ceiling frame with its landmark fix, by the robot's stamp.
#include "apscr/link/frame_fix_join.hpp"

#include <gtest/gtest.h>

namespace apscr::link {
namespace {

core::LocalizationFix fixAt(std::int64_t robot_ns, double rms_px = 0.5) {
  core::LocalizationFix f;
  f.robot_ns = robot_ns;
  f.ok = true;
  f.rms_px = rms_px;
  return f;
}

TEST(FrameFixJoin, AFrameGetsTheFixOfItsOwnStampNeverANewerOne) {
  FrameFixJoin join;
  EXPECT_FALSE(join.fixOf(100).has_value()) << "nothing before any fix";
  // Fixes at the camera's rate; the frame stamped 200 comes after newer fixes.
  for (std::int64_t t = 100; t <= 500; t += 100) join.addFix(fixAt(t));
  ASSERT_TRUE(join.fixOf(200).has_value());
  EXPECT_EQ(join.fixOf(200)->robot_ns, 200);
  EXPECT_FALSE(join.fixOf(250).has_value()) << "a frame with no fix of its own gets none";
  // The same capture's fix sent again replaces the one kept.
  join.addFix(fixAt(300, 2.0));
  EXPECT_EQ(join.fixOf(300)->rms_px, 2.0);
}

TEST(FrameFixJoin, KeepsTheNewestFixesOnly) {
  FrameFixJoin join;
  const auto n = static_cast<std::int64_t>(FrameFixJoin::kKept);
  for (std::int64_t t = 1; t <= n + 10; ++t) join.addFix(fixAt(t));
  EXPECT_FALSE(join.fixOf(10).has_value()) << "dropped past kKept";
  EXPECT_TRUE(join.fixOf(11).has_value()) << "the oldest still kept";
  EXPECT_TRUE(join.fixOf(n + 10).has_value());
}

}  // namespace
}  // namespace apscr::link
