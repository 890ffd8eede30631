// Ceiling camera sources through OpenCV: a folder of images and a video file, written by the
// test (the simulator's rendered ceiling at known poses), read back through the cameras' worker
// into fixes; bad files reported by name; a V4L2 device that is not there refused.
#include "apscr/cameras/opencv_cameras.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/onboard/camera_worker.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <thread>

namespace apscr::cameras {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

class OpenCvCameras : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("apscr-cameras-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    lens_ = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
    map_ = localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  core::Pose2 truth(int k) const {
    return {10.0 + 0.25 * k, core::defaultPlantLayout().robot_lane_y_m + 0.01 * k, 0.002 * k};
  }
  cv::Mat render(int k) const {
    sim::IrCameraRenderer renderer(lens_, map_);
    sim::IrRenderOptions o = sim::standardIrRenderOptions();
    o.seed = static_cast<std::uint64_t>(k) + 1;
    return renderer.render(truth(k), {}, 1.2, o);
  }
  // Every ceiling result the worker gives from `camera` until `count` frames came or 10 s.
  std::vector<onboard::CeilingResult> run(localization::CeilingCameraSource& camera,
                                          std::size_t count) const {
    onboard::CameraWorkerOptions w;
    w.camera = lens_;
    w.landmarks = map_;
    onboard::CameraWorker worker(w, &camera, nullptr);
    worker.requestCeiling(1'000'000'000);  // the robot's clock
    std::vector<onboard::CeilingResult> frames;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (frames.size() < count && std::chrono::steady_clock::now() < deadline) {
      for (auto& r : worker.takeCeiling()) {
        if (r.frame) frames.push_back(std::move(r));
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    return frames;
  }

  fs::path dir_;
  localization::CameraModel lens_;
  localization::LandmarkMap map_;
};

TEST_F(OpenCvCameras, AFolderGivesItsImagesInNameOrderAndPassesOverABadOne) {
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(cv::imwrite((dir_ / ("frame_" + std::to_string(k) + ".png")).string(), render(k)));
  }
  std::ofstream(dir_ / "frame_1b.png") << "not an image";
  std::ofstream(dir_ / "notes.txt") << "not a frame either, and not taken for one";
  PlaybackOptions o;
  o.frame_rate_hz = 40.0;
  auto camera = FolderCamera::open(dir_, o);
  ASSERT_TRUE(camera) << camera.status().message();
  EXPECT_EQ((*camera)->size(), 5u);
  EXPECT_TRUE((*camera)->freeRunning());

  // Straight from the source: the bad file is named and counted, the rest come in order.
  std::vector<std::string> errors;
  std::vector<localization::CameraFrame> frames;
  (*camera)->trigger(5'000);
  for (int n = 0; n < 6; ++n) {
    if (auto f = (*camera)->grab(milliseconds(500))) {
      frames.push_back(std::move(*f));
    } else {
      errors.push_back((*camera)->lastError());
    }
  }
  ASSERT_EQ(frames.size(), 4u);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("frame_1b.png: not an image"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("end of the folder"), std::string::npos) << errors[1];
  EXPECT_EQ((*camera)->stats().dropped, 1u);
  EXPECT_EQ((*camera)->stats().frames, 4u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].width, lens_.width_px);
    EXPECT_GE(frames[k].stamp_ns, 5'000);  // on the robot's clock, after the trigger
    if (k > 0) {
      EXPECT_GT(frames[k].stamp_ns, frames[k - 1].stamp_ns);
    }
  }

  // Through the cameras' worker: each image's fix at the pose it was rendered at.
  auto again = FolderCamera::open(dir_, o);
  ASSERT_TRUE(again);
  const auto results = run(**again, 4);
  ASSERT_EQ(results.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(results[k].fix.ok) << results[k].fix.error;
    EXPECT_NEAR(results[k].fix.pose.pose.x_m, truth(k).x_m, 0.005) << k;
    EXPECT_NEAR(results[k].fix.pose.pose.y_m, truth(k).y_m, 0.005) << k;
  }
}

TEST_F(OpenCvCameras, AFolderWithoutImagesOrNoFolderIsRefusedNamingIt) {
  auto camera = FolderCamera::open(dir_, {});
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.status().message().find("no image in it"), std::string::npos);
  camera = FolderCamera::open(dir_ / "missing", {});
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.status().message().find("missing: no such folder"), std::string::npos);
}

TEST_F(OpenCvCameras, AVideoFileIsPlayedAtItsOwnRateToItsEnd) {
  const fs::path file = dir_ / "ceiling.avi";
  {
    cv::VideoWriter writer(file.string(), cv::CAP_OPENCV_MJPEG,
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                           cv::Size(lens_.width_px, lens_.height_px), true);
    ASSERT_TRUE(writer.isOpened());
    writer.set(cv::VIDEOWRITER_PROP_QUALITY, 100);
    for (int k = 0; k < 4; ++k) {
      cv::Mat bgr;
      cv::cvtColor(render(k), bgr, cv::COLOR_GRAY2BGR);
      writer.write(bgr);
    }
  }
  auto camera = VideoCaptureCamera::openFile(file, {});
  ASSERT_TRUE(camera) << camera.status().message();
  EXPECT_NE((*camera)->describe().find("at 25 frames/s"), std::string::npos)
      << (*camera)->describe();
  const auto results = run(**camera, 4);
  ASSERT_EQ(results.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(results[k].fix.ok) << results[k].fix.error;
    EXPECT_NEAR(results[k].fix.pose.pose.x_m, truth(k).x_m, 0.005) << k;
  }
  auto replay = VideoCaptureCamera::openFile(file, {});
  ASSERT_TRUE(replay);
  // Before the robot's clock is known no frame is spent (it could not be stamped).
  EXPECT_FALSE((*replay)->grab(milliseconds(50)));
  EXPECT_NE((*replay)->lastError().find("waiting for the first trigger"), std::string::npos);
  (*replay)->trigger(7);
  for (int k = 0; k < 4; ++k) ASSERT_TRUE((*replay)->grab(milliseconds(500)));
  EXPECT_FALSE((*replay)->grab(milliseconds(500)));
  EXPECT_NE((*replay)->lastError().find("end of the video"), std::string::npos)
      << (*replay)->lastError();
  EXPECT_NE((*replay)->lastError().find("after 4 frames"), std::string::npos);
}

TEST_F(OpenCvCameras, WhatIsNotAVideoOrADeviceIsRefusedSayingWhy) {
  std::ofstream(dir_ / "notes.avi") << "this is no video";
  auto file = VideoCaptureCamera::openFile(dir_ / "notes.avi", {});
  ASSERT_FALSE(file);
  EXPECT_NE(file.status().message().find("not a video OpenCV can read"), std::string::npos);
  file = VideoCaptureCamera::openFile(dir_ / "none.avi", {});
  ASSERT_FALSE(file);
  EXPECT_NE(file.status().message().find("no such file"), std::string::npos);
  const auto device = VideoCaptureCamera::openDevice((dir_ / "video9").string(), {});
  ASSERT_FALSE(device);
  EXPECT_NE(device.status().message().find("cannot be opened"), std::string::npos);
}

}  // namespace
}  // namespace apscr::cameras
