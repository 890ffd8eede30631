#include "apscr/localization/camera_model.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace apscr::localization {
namespace {

CameraModel sampleCamera() {
  CameraModel c;
  c.width_px = 1280;
  c.height_px = 960;
  c.fx = 900.0;
  c.fy = 905.0;
  c.cx = 641.5;
  c.cy = 478.25;
  c.distortion = {-0.28, 0.09, 0.0011, -0.0007, -0.012};
  return c;
}

std::string cameraYaml(const std::string& matrix_data,
                       const std::string& dist = "[ 0., 0., 0., 0., 0. ]",
                       const std::string& width = "640") {
  return "%YAML:1.0\n---\nimage_width: " + width +
         "\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n"
         "   rows: 3\n   cols: 3\n   dt: d\n   data: " +
         matrix_data +
         "\ndistortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n   data: " +
         dist + "\n";
}

TEST(CameraModel, ProjectThenUndistortReturnsTheRay) {
  const CameraModel c = sampleCamera();
  for (double x : {-0.6, -0.2, 0.0, 0.3, 0.55}) {
    for (double y : {-0.45, 0.0, 0.1, 0.4}) {
      const auto px = c.project({x * 4.0, y * 4.0, 4.0});
      ASSERT_TRUE(px.has_value());
      const Eigen::Vector2d n = c.undistortToNormalized(*px);
      EXPECT_NEAR(n.x(), x, 1e-9) << x << "," << y;
      EXPECT_NEAR(n.y(), y, 1e-9) << x << "," << y;
    }
  }
}

TEST(CameraModel, CentreProjectsToThePrincipalPointAndBehindIsRefused) {
  const CameraModel c = sampleCamera();
  const auto px = c.project({0.0, 0.0, 3.0});
  ASSERT_TRUE(px.has_value());
  EXPECT_DOUBLE_EQ(px->x(), c.cx);
  EXPECT_DOUBLE_EQ(px->y(), c.cy);
  EXPECT_FALSE(c.project({0.0, 0.0, -1.0}).has_value());
  EXPECT_FALSE(c.project({1.0, 0.0, 0.0}).has_value());
}

TEST(CameraFile, WriteThenReadIsExact) {
  const CameraModel c = sampleCamera();
  const auto path = std::filesystem::path(testing::TempDir()) / "camera_roundtrip.yml";
  writeCameraFile(path, c);
  const CameraModel r = readCameraFile(path);
  EXPECT_EQ(r.width_px, c.width_px);
  EXPECT_EQ(r.height_px, c.height_px);
  EXPECT_DOUBLE_EQ(r.fx, c.fx);
  EXPECT_DOUBLE_EQ(r.fy, c.fy);
  EXPECT_DOUBLE_EQ(r.cx, c.cx);
  EXPECT_DOUBLE_EQ(r.cy, c.cy);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(r.distortion[i], c.distortion[i]);
}

TEST(CameraFile, ReadsOpenCvSampleFormWithExtraKeys) {
  const std::string text = cameraYaml("[ 500., 0., 320., 0., 510., 240., 0., 0., 1. ]") +
                           "avg_reprojection_error: 0.25\n";
  const CameraModel c = parseCameraYaml(text, "inline");
  EXPECT_EQ(c.width_px, 640);
  EXPECT_DOUBLE_EQ(c.fy, 510.0);
  EXPECT_DOUBLE_EQ(c.cy, 240.0);
}

struct RefusedCase {
  const char* name;
  std::string text;
  const char* expected;  // part of the message
};

TEST(CameraFile, RefusedFilesNameTheKey) {
  const std::string good_k = "[ 500., 0., 320., 0., 510., 240., 0., 0., 1. ]";
  const std::vector<RefusedCase> cases = {
      {"missing width", "%YAML:1.0\n---\nimage_height: 480\n", "'image_width'"},
      {"width not int", cameraYaml(good_k, "[ 0., 0., 0., 0., 0. ]", "wide"), "'image_width'"},
      {"negative width", cameraYaml(good_k, "[ 0., 0., 0., 0., 0. ]", "-4"), "'image_width'"},
      {"nan in matrix", cameraYaml("[ .Nan, 0., 320., 0., 510., 240., 0., 0., 1. ]"),
       "'camera_matrix'"},
      {"zero focal", cameraYaml("[ 0., 0., 320., 0., 510., 240., 0., 0., 1. ]"), "focal"},
      {"inf distortion", cameraYaml(good_k, "[ 0., .Inf, 0., 0., 0. ]"),
       "'distortion_coefficients'"},
      {"not yaml", "this is not: [ a camera", "inline"},
      // Found by fuzz_camera: a declared shape of gigabytes made OpenCV allocate it.
      {"huge shape",
       "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n"
       "   rows: 100000000\n   cols: 3\n   dt: d\n   data: [ 1., 2. ]\n",
       "malformed shape"},
      // Found by fuzz_camera: a top-level sequence made OpenCV assert (std::terminate).
      {"top-level sequence", "%YAML:1.0\n- 1\n- 2\n", "not a mapping"},
      {"top-level sequence with matrix", std::string("%YAML:1.0\n-m-0.1, 0.01, 0., ") + "0 0. ]\n",
       "inline"},
  };
  for (const auto& c : cases) {
    try {
      (void)parseCameraYaml(c.text, "inline");
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const CameraFileError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos)
          << c.name << ": " << e.what();
    }
  }
}

TEST(CameraFile, MissingFileIsNamed) {
  try {
    (void)readCameraFile("/nonexistent/cam.yml");
    FAIL() << "accepted";
  } catch (const CameraFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cam.yml"), std::string::npos);
  }
}

}  // namespace
}  // namespace apscr::localization

namespace apscr::localization {
namespace {

// OpenCV's own calibration result for its sample images (Debian's opencv-doc, installed by
// scripts/bootstrap.sh): the reader takes the file cv::FileStorage wrote.
TEST(CameraFile, ReadsOpenCvsSampleCalibration) {
  const std::filesystem::path sample =
      "/usr/share/doc/opencv-doc/examples/data/left_intrinsics.yml";
  if (!std::filesystem::exists(sample)) GTEST_SKIP() << "opencv-doc is not installed";
  const CameraModel c = readCameraFile(sample);
  EXPECT_EQ(c.width_px, 640);
  EXPECT_EQ(c.height_px, 480);
  EXPECT_NEAR(c.fx, 535.9157, 1e-3);
  EXPECT_NEAR(c.cx, 342.2832, 1e-3);
  EXPECT_NEAR(c.cy, 235.5708, 1e-3);
  EXPECT_LT(c.distortion[0], 0.0);
}

}  // namespace
}  // namespace apscr::localization
