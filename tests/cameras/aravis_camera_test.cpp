// Ceiling camera sources on the real Aravis library: its in-process fake camera (the Fake
// interface only; GigE Vision and USB3 Vision disabled, so no discovery and no network), its
// stream, buffers and features, fed with a test pattern or with the simulator's ceiling.
#include "apscr/cameras/aravis_camera.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/onboard/camera_worker.hpp"
#include "apscr/sim/simulated_cameras.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace apscr::cameras {
namespace {

using std::chrono::milliseconds;

// Frame k: pixel (x, y) = (x + 3 y + 7 k) mod 256, stamped 1000 + k.
class PatternFeed final : public localization::FrameFeed {
 public:
  void trigger(std::int64_t) override { ++triggers; }
  std::optional<std::int64_t> draw(std::uint8_t* pixels, int width, int height,
                                   std::ptrdiff_t stride) override {
    const int k = drawn.fetch_add(1);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        pixels[y * stride + x] = static_cast<std::uint8_t>((x + 3 * y + 7 * k) & 0xff);
      }
    }
    return 1000 + k;
  }
  std::atomic<int> drawn{0};
  std::atomic<int> triggers{0};
};

void expectPattern(const localization::CameraFrame& f) {
  const int k = static_cast<int>(f.stamp_ns - 1000);
  ASSERT_GE(k, 0);
  for (int y = 0; y < f.height; y += 37) {
    for (int x = 0; x < f.width; x += 29) {
      ASSERT_EQ(f.pixels[static_cast<std::size_t>(y) * f.width + x], (x + 3 * y + 7 * k) & 0xff)
          << "frame " << k << " at " << x << ", " << y;
    }
  }
}

TEST(AravisFakeCamera, EveryFrameComesInOrderWithTheFeedsPixelsAndStamps) {
  PatternFeed feed;
  AravisCameraOptions o;
  o.width = 640;
  o.height = 480;
  o.frame_rate_hz = 50.0;
  auto camera = AravisCamera::openFake(o, feed);
  ASSERT_TRUE(camera) << camera.status().message();
  EXPECT_EQ((*camera)->width(), 640);
  EXPECT_EQ((*camera)->height(), 480);
  EXPECT_TRUE((*camera)->freeRunning());
  EXPECT_NE((*camera)->describe().find("Fake"), std::string::npos) << (*camera)->describe();
  std::int64_t last = -1;
  for (int n = 0; n < 20; ++n) {
    const auto frame = (*camera)->grab(milliseconds(1000));
    ASSERT_TRUE(frame) << (*camera)->lastError();
    ASSERT_EQ(frame->width, 640);
    ASSERT_EQ(frame->height, 480);
    expectPattern(*frame);
    EXPECT_GT(frame->stamp_ns, last);  // in order, each once
    last = frame->stamp_ns;
  }
  const AravisStats s = (*camera)->aravisStats();
  EXPECT_EQ(s.frames, 20u);
  // Consecutive frame ids: none lost upstream; any passed over for a newer one (a slow test
  // machine) are counted as ours.
  EXPECT_GE(s.last_frame_id - s.first_frame_id, 19u);
  EXPECT_LE(s.last_frame_id - s.first_frame_id, 19u + s.skipped);  // a skip before the first
  EXPECT_EQ(s.missing_ids, 0u);
  EXPECT_EQ(s.incomplete, 0u);
  (*camera)->trigger(5);
  EXPECT_EQ(feed.triggers.load(), 1);  // the feed hears the robot's clock
  EXPECT_EQ((*camera)->stats().triggers, 1u);
}

// GigE Vision's frame ids are 16 bits and skip 0 (the fake camera's start near the top of
// the range): counted across the wrap, 65535 then 1 is no lost frame, and the ids span the
// frames taken.
TEST(AravisFakeCamera, FrameIdsAreCountedOnAcrossTheSixteenBitWrap) {
  PatternFeed feed;
  AravisCameraOptions o;
  o.width = 64;
  o.height = 48;
  o.frame_rate_hz = 200.0;
  auto camera = AravisCamera::openFake(o, feed);
  ASSERT_TRUE(camera) << camera.status().message();
  std::uint64_t first_raw = 0;
  for (int n = 0; n < 300; ++n) {
    ASSERT_TRUE((*camera)->grab(milliseconds(1000))) << (*camera)->lastError();
    if (n == 0) first_raw = (*camera)->aravisStats().first_frame_id;
  }
  const AravisStats s = (*camera)->aravisStats();
  EXPECT_EQ(s.frames, 300u);
  // Every id between the first and the last frame taken is a frame taken or passed over (one
  // passed over before the first frame taken is not between them).
  EXPECT_GE(s.last_frame_id - s.first_frame_id, 299u);
  EXPECT_LE(s.last_frame_id - s.first_frame_id, 299u + s.skipped);
  EXPECT_EQ(s.missing_ids, 0u);
  // The run crossed the wrap (the fake camera's ids start a few hundred below it), or the
  // test says nothing about it.
  EXPECT_GT(first_raw + 299u + s.skipped, 65535u) << "started at " << first_raw;
}

TEST(AravisFakeCamera, SixteenBitFramesAreScaledToEightBits) {
  for (const char* format : {"Mono16"}) {
    PatternFeed feed;
    AravisCameraOptions o;
    o.width = 320;
    o.height = 240;
    o.frame_rate_hz = 50.0;
    o.pixel_format = format;
    auto camera = AravisCamera::openFake(o, feed);
    ASSERT_TRUE(camera) << format << ": " << camera.status().message();
    const auto frame = (*camera)->grab(milliseconds(1000));
    ASSERT_TRUE(frame) << (*camera)->lastError();
    expectPattern(*frame);
  }
}

TEST(AravisFakeCamera, AConfigurationTheCameraCannotTakeIsRefusedSayingWhy) {
  PatternFeed feed;
  AravisCameraOptions big;
  big.width = 5000;
  big.height = 480;
  auto camera = AravisCamera::openFake(big, feed);
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.status().message().find("5000 x 480 region does not fit the"), std::string::npos)
      << camera.status().message();
  AravisCameraOptions format;
  format.pixel_format = "BayerRG8";
  camera = AravisCamera::openFake(format, feed);
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.status().message().find("pixel format 'BayerRG8'"), std::string::npos);
  // A format the camera does not offer (the fake camera has no Mono12): the camera's own answer.
  AravisCameraOptions twelve;
  twelve.pixel_format = "Mono12";
  camera = AravisCamera::openFake(twelve, feed);
  ASSERT_FALSE(camera);
  EXPECT_NE(
      camera.status().message().find("pixel format Mono12: [PixelFormat] 'Mono12' not an entry"),
      std::string::npos)
      << camera.status().message();
  AravisCameraOptions missing;
  missing.device_id = "Fake_9";
  camera = AravisCamera::openFake(missing, feed);
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.status().message().find("Fake_9"), std::string::npos)
      << camera.status().message();
}

// The whole path a robot's ceiling camera takes: Aravis's fake camera draws the simulated
// ceiling where the robot is at the trigger, the cameras' worker takes every frame on its own
// thread, detects and solves: fixes stamped at the trigger, at the true pose.
TEST(AravisFakeCamera, TheSimulatedCeilingThroughAravisGivesFixesAtTheTruePose) {
  core::Pose2 truth{14.0, core::defaultPlantLayout().robot_lane_y_m - 0.02, -0.003};
  sim::SimulatedCeilingCameraOptions ceiling;
  ceiling.lens = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  ceiling.ceiling = localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  sim::RenderedCeilingFeed feed([&truth] { return truth; }, ceiling);
  AravisCameraOptions o;
  o.width = ceiling.lens.width_px;
  o.height = ceiling.lens.height_px;
  o.frame_rate_hz = 10.0;
  auto camera = AravisCamera::openFake(o, feed);
  ASSERT_TRUE(camera) << camera.status().message();
  onboard::CameraWorkerOptions w;
  w.camera = ceiling.lens;
  w.landmarks = ceiling.ceiling;
  onboard::CameraWorker worker(w, camera->get(), nullptr);
  // Three triggers at three places: each frame is drawn where the robot was at its trigger and
  // stamped then; each instant once.
  std::vector<onboard::CeilingResult> results;
  for (int k = 0; k < 3; ++k) {
    const std::int64_t stamp = 100'000'000 * (k + 1);
    worker.requestCeiling(stamp);  // the loop's trigger: the robot's clock and its pose
    const core::Pose2 there = truth;
    truth.x_m += 0.3;  // the robot moves on at once: the frame must still be of `there`
    std::optional<onboard::CeilingResult> got;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!got && std::chrono::steady_clock::now() < deadline) {
      for (auto& r : worker.takeCeiling()) {
        if (!r.frame) continue;
        EXPECT_EQ(r.fix.robot_ns, stamp) << "a frame of another instant, or one drawn twice";
        got = std::move(r);
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    ASSERT_TRUE(got) << "no frame from Aravis's fake camera in 5 s for trigger " << k;
    ASSERT_TRUE(got->fix.ok) << got->fix.error;
    EXPECT_NEAR(got->fix.pose.pose.x_m, there.x_m, 0.005);
    EXPECT_NEAR(got->fix.pose.pose.y_m, there.y_m, 0.005);
    results.push_back(std::move(*got));
  }
  EXPECT_EQ(feed.drawn(), 3u);  // once per instant
  EXPECT_EQ((*camera)->aravisStats().missing_ids, 0u);
}

}  // namespace
}  // namespace apscr::cameras
