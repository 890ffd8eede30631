// The Kinect backend on libfreenect's own playback: this test runs with fakenect (Debian's
// libfreenect0.5 ships it: the same API, a recorded directory played as the device) in place
// of libfreenect, and writes the recording itself in fakenect's format (INDEX.txt listing
// d-TIME-TIMESTAMP-*.pgm raw 11-bit disparity and r-TIME-TIMESTAMP-*.ppm colour frames) from
// the real TUM excerpt. Each test is a process of its own (fakenect is one device per
// process).
#include "apscr/cameras/freenect_camera.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/localization/rgbd_odometry.hpp"
#include "apscr/localization/tum_dataset.hpp"
#include "fakenect_writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <fstream>

namespace apscr::cameras {
namespace {

const std::filesystem::path kExcerpt =
    std::filesystem::path(APSCR_SOURCE_DIR) / "tests/data/tum_rgbd_fr1_rpy_excerpt";

localization::CameraModel freiburg1() {
  return localization::readCameraFile(core::findResource("cameras/tum_freiburg1.yml"));
}

std::unique_ptr<FreenectRgbdCamera> openPlayback(const std::filesystem::path& dir,
                                                 const FreenectOptions& options) {
  ::setenv("FAKENECT_PATH", dir.c_str(), 1);
  auto camera = FreenectRgbdCamera::open(options);
  EXPECT_TRUE(camera) << camera.status().message();
  return camera ? std::move(*camera) : nullptr;
}

TEST(FreenectCamera, DisparityAndMetresAreEachOthersInverseOverTheSensorsRange) {
  for (double z = 0.5; z < 8.0; z += 0.25) {
    const unsigned raw = kinectMetresToDisparity(z);
    ASSERT_LT(raw, 2047u) << z;
    // One disparity step is about 3 mm at 1 m and 10 cm at 8 m: rounding moves z by half.
    const double step = kinectDisparityToMetres(raw + 1) - kinectDisparityToMetres(raw);
    EXPECT_NEAR(kinectDisparityToMetres(raw), z, 0.5 * step + 1e-9) << z;
  }
  EXPECT_EQ(kinectDisparityToMetres(2047), 0.0);  // no reading
  EXPECT_EQ(kinectMetresToDisparity(0.0), 2047u);
  EXPECT_EQ(kinectMetresToDisparity(std::nan("")), 2047u);
}

// The TUM excerpt played through libfreenect: its frames come as a Kinect's would, grey from
// the colour, depth in millimetres registered to the colour camera (here the recording's depth
// is already the colour camera's, so the registration must leave every pixel where it is), and
// the visual odometry tracks them.
TEST(FreenectCamera, TheTumExcerptPlayedAsAKinectGivesItsFramesAndTheOdometryTracksThem) {
  test::ScratchDir dir("fakenect");
  const localization::TumSequence sequence = localization::readTumSequence(kExcerpt);
  FakenectWriter writer(dir.path());
  std::vector<std::vector<double>> depths;
  std::vector<std::vector<std::uint8_t>> grays;
  const std::size_t n = std::min<std::size_t>(sequence.frames.size(), 12);
  for (std::size_t i = 0; i < n; ++i) {
    const localization::RgbdImages images = localization::loadTumFrame(sequence.frames[i]);
    std::vector<double> z(images.depth.size());
    for (std::size_t k = 0; k < z.size(); ++k) z[k] = images.depth[k] * images.metres_per_unit;
    cv::Mat rgb;
    cv::cvtColor(cv::imread(sequence.frames[i].rgb_path.string(), cv::IMREAD_COLOR), rgb,
                 cv::COLOR_BGR2RGB);
    // A frame every 0.4 s (not the recorded 30 a second): a slow machine takes every one.
    (void)writer.add(0.4 * static_cast<double>(i), z, rgb);
    cv::Mat gray;
    cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
    grays.emplace_back(gray.datastart, gray.dataend);
    depths.push_back(std::move(z));
  }
  writer.close();
  FreenectOptions o;
  o.color_lens = freiburg1();
  o.depth_in_color_m = Eigen::Vector3d::Zero();  // the recording's depth is registered already
  auto camera = openPlayback(dir.path(), o);
  ASSERT_TRUE(camera);
  EXPECT_NE(camera->describe().find("libfreenect"), std::string::npos);
  localization::RgbdOdometry odometry(o.color_lens, {});
  int tracked = 0;
  int compared = 0;
  std::set<std::size_t> seen;
  for (int k = 0; k < static_cast<int>(n) - 1; ++k) {
    camera->trigger(1000 + k);
    const auto frame = camera->grab(std::chrono::milliseconds(2000));
    if (!frame) break;  // the playback's end
    ASSERT_EQ(frame->stamp_ns, 1000 + k);
    ASSERT_EQ(frame->images.width, 640);
    ASSERT_EQ(frame->images.gray.size(), 640U * 480U);
    // Which recorded frame it is: by its grey levels.
    std::size_t which = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (grays[i] == frame->images.gray) which = i;
    }
    ASSERT_LT(which, n) << "a frame that is none of the recording's";
    EXPECT_TRUE(seen.insert(which).second) << "frame " << which << " twice";
    // Every pixel's depth: the recorded one through the Kinect's 11-bit disparity, in mm.
    int wrong = 0;
    for (std::size_t p = 0; p < depths[which].size(); ++p) {
      const double expect = kinectDisparityToMetres(kinectMetresToDisparity(depths[which][p]));
      const double got = frame->images.depth[p] * frame->images.metres_per_unit;
      if (std::abs(got - expect) > 0.0011) ++wrong;
    }
    EXPECT_EQ(wrong, 0) << "frame " << which;
    ++compared;
    const localization::OdometryStep step =
        odometry.track(frame->images.grayView(), frame->images.depthView());
    if (step.ok) ++tracked;
  }
  EXPECT_GE(compared, 8);
  EXPECT_GE(tracked, compared - 2);  // the first frame starts the odometry
  EXPECT_EQ(camera->stats().frames, static_cast<std::uint64_t>(compared));
}

// A wall 2 m away seen by a depth camera 2.5 cm to the left of the colour camera: registered,
// its depth moves 6.6 pixels left in the colour image (525 px x 0.025 m / 2 m), leaving the
// colour image's right edge without depth.
TEST(FreenectCamera, DepthIsRegisteredToTheColourCameraByTheBaseline) {
  test::ScratchDir dir("fakenect");
  FakenectWriter writer(dir.path());
  const cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
  for (int i = 0; i < 3; ++i) {
    (void)writer.add(1.0 + 0.033 * i, std::vector<double>(640 * 480, 2.0), rgb);
  }
  writer.close();
  FreenectOptions o;
  o.color_lens.width_px = 640;
  o.color_lens.height_px = 480;
  o.color_lens.fx = o.color_lens.fy = 525.0;
  o.color_lens.cx = 319.5;
  o.color_lens.cy = 239.5;
  o.depth_in_color_m = {-0.025, 0.0, 0.0};
  auto camera = openPlayback(dir.path(), o);
  ASSERT_TRUE(camera);
  camera->trigger(1);
  const auto frame = camera->grab(std::chrono::milliseconds(2000));
  ASSERT_TRUE(frame) << camera->lastError();
  const auto at = [&](int u, int v) {
    return frame->images.depth[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)];
  };
  const double z = kinectDisparityToMetres(kinectMetresToDisparity(2.0));
  for (int v = 10; v < 470; v += 50) {
    EXPECT_NEAR(at(320, v) * 0.001, z, 0.0011) << v;
    EXPECT_NEAR(at(0, v) * 0.001, z, 0.0011) << v;
    EXPECT_NE(at(631, v), 0) << v;
    for (int u = 634; u < 640; ++u) EXPECT_EQ(at(u, v), 0) << u << ", " << v;
  }
}

}  // namespace
}  // namespace apscr::cameras
