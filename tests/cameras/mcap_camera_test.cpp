// The mcap: ceiling camera: a recording of full-resolution frames played as a camera, at the
// recorded times, stamped on the robot's clock, to its end.
#include "apscr/cameras/mcap_camera.hpp"
#include "apscr/link/frame_recording.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace apscr::cameras {
namespace {

// A recording of `n` 64 x 48 frames `period_ms` apart, frame i filled with the value i + 1.
std::string record(const test::ScratchDir& dir, int n, int period_ms) {
  link::FrameRecorderOptions o;
  o.path = (dir / "frames.mcap").string();
  auto recorder = link::FrameRecorder::create(o);
  EXPECT_TRUE(recorder);
  for (int i = 0; i < n; ++i) {
    link::FullCeilingFrame f;
    f.stamp_ns = 5'000'000'000LL + static_cast<std::int64_t>(i) * period_ms * 1'000'000LL;
    f.frame_index = static_cast<std::uint64_t>(i);
    f.width = 64;
    f.height = 48;
    f.pixels = std::make_shared<const std::vector<std::uint8_t>>(64 * 48,
                                                                 static_cast<std::uint8_t>(i + 1));
    EXPECT_TRUE((*recorder)->post(f));
    EXPECT_TRUE(test::waitFor([&] { return (*recorder)->stats().ceiling_frames == i + 1U; },
                              std::chrono::seconds(10)));
  }
  EXPECT_TRUE((*recorder)->close().ok());
  return o.path;
}

TEST(McapCamera, TheRecordedFramesComeAtTheirRecordedTimesOnTheRobotsClockToTheEnd) {
  test::ScratchDir dir("mcap-camera");
  const std::string path = record(dir, 4, 150);
  PlaybackOptions options;
  options.time_scale = 1.0;
  auto camera = McapCamera::open(path, options);
  ASSERT_TRUE(camera) << camera.status().message();
  EXPECT_TRUE((*camera)->freeRunning());
  EXPECT_NE((*camera)->describe().find("64 x 48"), std::string::npos) << (*camera)->describe();
  // Before the robot's clock is known, no frame is spent.
  EXPECT_FALSE((*camera)->grab(std::chrono::milliseconds(30)));
  EXPECT_NE((*camera)->lastError().find("first trigger"), std::string::npos);
  (*camera)->trigger(1'000'000'000);
  std::vector<std::int64_t> stamps;
  std::vector<std::chrono::steady_clock::time_point> arrived;
  for (int tries = 0; tries < 100 && stamps.size() < 4; ++tries) {
    const auto frame = (*camera)->grab(std::chrono::milliseconds(100));
    if (!frame) continue;
    arrived.push_back(std::chrono::steady_clock::now());
    ASSERT_EQ(frame->width, 64);
    ASSERT_EQ(frame->height, 48);
    ASSERT_EQ(frame->pixels.size(), 64U * 48U);
    EXPECT_EQ(frame->pixels[100], stamps.size() + 1);  // in order, none skipped
    stamps.push_back(frame->stamp_ns);
  }
  ASSERT_EQ(stamps.size(), 4U);
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    // Each frame no sooner than its recorded distance from the one before (less a little for
    // the sleep's granularity); stamped on the robot's clock from the trigger on.
    const double gap_ms =
        std::chrono::duration<double, std::milli>(arrived[i] - arrived[0]).count();
    EXPECT_GE(gap_ms, 150.0 * static_cast<double>(i) - 5.0) << "frame " << i;
    EXPECT_GT(stamps[i], stamps[i - 1]);
    EXPECT_GE(stamps[i], 1'000'000'000);
  }
  EXPECT_FALSE((*camera)->grab(std::chrono::milliseconds(50)));
  EXPECT_NE((*camera)->lastError().find("end of the recording"), std::string::npos)
      << (*camera)->lastError();
  EXPECT_NE((*camera)->lastError().find("after 4 frames"), std::string::npos)
      << (*camera)->lastError();
  const localization::CameraSourceStats st = (*camera)->stats();
  EXPECT_EQ(st.frames, 4U);
  EXPECT_EQ(st.dropped, 0U);
}

TEST(McapCamera, AFileThatIsNotARecordingOfFramesIsRefusedSayingWhy) {
  test::ScratchDir dir("mcap-camera");
  const auto not_mcap = dir / "notes.mcap";
  std::ofstream(not_mcap) << "not a recording";
  auto refused = McapCamera::open(not_mcap, {});
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.status().message().find("notes.mcap"), std::string::npos)
      << refused.status().message();
  // A recording without one ceiling frame in it (the forward camera's only).
  link::FrameRecorderOptions o;
  o.path = (dir / "empty.mcap").string();
  auto recorder = link::FrameRecorder::create(o);
  ASSERT_TRUE(recorder);
  ASSERT_TRUE((*recorder)->close().ok());
  auto empty = McapCamera::open(o.path, {});
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.status().message().find("holds no frame"), std::string::npos)
      << empty.status().message();
}

}  // namespace
}  // namespace apscr::cameras
