// The tum:DIR forward camera: the real frames of tests/data's TUM excerpt, in order at their
// recorded rate, each stamped with the trigger that asked for it.
#include "apscr/cameras/tum_rgbd_camera.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/localization/tum_dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

namespace apscr::cameras {
namespace {

const std::filesystem::path kExcerpt =
    std::filesystem::path(APSCR_SOURCE_DIR) / "tests/data/tum_rgbd_fr1_rpy_excerpt";

localization::CameraModel freiburg1() {
  return localization::readCameraFile(core::findResource("cameras/tum_freiburg1.yml"));
}

Eigen::Isometry3d mount() {
  return localization::forwardCameraMount({0.75, 0.0, 0.65}, 10.0 * std::numbers::pi / 180.0);
}

// The index of the sequence frame whose grey levels these are; -1 when none.
int whichFrame(const std::vector<localization::RgbdImages>& all,
               const localization::RgbdImages& got) {
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].gray == got.gray && all[i].depth == got.depth) return static_cast<int>(i);
  }
  return -1;
}

TEST(TumRgbdCamera, TheSequencesFramesComeInOrderAtTheirRateStampedByTheirTrigger) {
  const localization::TumSequence sequence = localization::readTumSequence(kExcerpt);
  std::vector<localization::RgbdImages> all;
  for (const auto& f : sequence.frames) all.push_back(localization::loadTumFrame(f));
  PlaybackOptions options;
  options.time_scale = 1.0;
  auto camera = TumRgbdCamera::open(kExcerpt, freiburg1(), mount(), options);
  ASSERT_TRUE(camera) << camera.status().message();
  EXPECT_NE((*camera)->describe().find(std::to_string(all.size()) + " RGB-D frames"),
            std::string::npos)
      << (*camera)->describe();
  EXPECT_FALSE((*camera)->grab(std::chrono::milliseconds(20)));  // nothing asked for yet
  // The first trigger starts the sequence: its first frame.
  (*camera)->trigger(7'000'000'000);
  auto frame = (*camera)->grab(std::chrono::milliseconds(100));
  ASSERT_TRUE(frame) << (*camera)->lastError();
  EXPECT_EQ(frame->stamp_ns, 7'000'000'000);
  EXPECT_EQ(whichFrame(all, frame->images), 0);
  EXPECT_DOUBLE_EQ(frame->images.metres_per_unit, localization::kTumDepthMetresPerUnit);
  // A third of a second later: the frame of that moment, those in between passed over.
  std::this_thread::sleep_for(std::chrono::milliseconds(330));
  (*camera)->trigger(7'330'000'000);
  frame = (*camera)->grab(std::chrono::milliseconds(100));
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->stamp_ns, 7'330'000'000);
  const int later = whichFrame(all, frame->images);
  ASSERT_GT(later, 1);
  const double at =
      sequence.frames[static_cast<std::size_t>(later)].rgb_stamp_s - sequence.frames[0].rgb_stamp_s;
  EXPECT_GE(at, 0.25);  // not before its time (a busy machine may make it later)
  // Asked for at once again: nothing before the next frame is due (the sequence never runs
  // ahead of its time), and never one already given.
  (*camera)->trigger(7'331'000'000);
  frame = (*camera)->grab(std::chrono::milliseconds(100));
  if (frame) {
    EXPECT_EQ(whichFrame(all, frame->images), later + 1);  // it fell due in between
  } else {
    EXPECT_NE((*camera)->lastError().find("not due yet"), std::string::npos)
        << (*camera)->lastError();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  (*camera)->trigger(7'381'000'000);
  frame = (*camera)->grab(std::chrono::milliseconds(100));
  ASSERT_TRUE(frame) << (*camera)->lastError();
  EXPECT_GT(whichFrame(all, frame->images), later);
  EXPECT_GE((*camera)->stats().frames, 3U);
  EXPECT_EQ((*camera)->stats().dropped, 0U);
  // The world's up, seen from a camera looking forward and 10 degrees down: mostly image-up.
  const Eigen::Vector3d up = (*camera)->upInCamera();
  EXPECT_NEAR(up.y(), -std::cos(10.0 * std::numbers::pi / 180.0), 1e-9);
  EXPECT_NEAR(up.z(), -std::sin(10.0 * std::numbers::pi / 180.0), 1e-9);  // looks down
  EXPECT_NEAR(up.x(), 0.0, 1e-12);
}

TEST(TumRgbdCamera, PlayedFastItEndsAfterTheLastFrameSayingSo) {
  PlaybackOptions options;
  options.time_scale = 10.0;  // the whole second and a bit in about 130 ms
  auto camera = TumRgbdCamera::open(kExcerpt, freiburg1(), mount(), options);
  ASSERT_TRUE(camera);
  (*camera)->trigger(1);
  ASSERT_TRUE((*camera)->grab(std::chrono::milliseconds(100)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  (*camera)->trigger(2);
  ASSERT_TRUE((*camera)->grab(std::chrono::milliseconds(100)));  // the last one
  (*camera)->trigger(3);
  EXPECT_FALSE((*camera)->grab(std::chrono::milliseconds(100)));
  EXPECT_NE((*camera)->lastError().find("end of the TUM sequence"), std::string::npos)
      << (*camera)->lastError();
}

TEST(TumRgbdCamera, AFolderThatIsNoSequenceOrFramesUnlikeTheLensAreRefused) {
  auto none = TumRgbdCamera::open("/nonexistent-apscr-tum", freiburg1(), mount(), {});
  ASSERT_FALSE(none);
  EXPECT_NE(none.status().message().find("/nonexistent-apscr-tum"), std::string::npos)
      << none.status().message();
  localization::CameraModel small = freiburg1();
  small.width_px = 320;
  small.height_px = 240;
  auto wrong = TumRgbdCamera::open(kExcerpt, small, mount(), {});
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.status().message().find("frames of 640 x 480, but the forward camera file is "
                                          "for 320 x 240"),
            std::string::npos)
      << wrong.status().message();
}

}  // namespace
}  // namespace apscr::cameras
