// Camera calibration: OpenCV's own sample images against its reference result, rendered
// boards through a known camera, the infrared dot plate, and the target descriptions.
#include "apscr/localization/calibration.hpp"
#include "apscr/sim/target_renderer.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace apscr::localization {
namespace {

namespace fs = std::filesystem;

GrayImageView viewOf(const cv::Mat& m) {
  return {m.data, m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step[0])};
}

CameraModel trueCamera() {
  CameraModel c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx = 525.0;
  c.fy = 522.0;
  c.cx = 322.5;
  c.cy = 236.0;
  c.distortion = {-0.24, 0.09, 0.0012, -0.0008, -0.015};
  return c;
}

/// Poses that cover the image and tilt the board up to 40 degrees in several directions.
std::vector<std::array<double, 6>> poses() {
  return {{0.55, 0, 0, 0, 0, 0},
          {0.5, 30, 0, 5, 0.2, 0.1},
          {0.5, -30, 0, -5, -0.2, 0.1},
          {0.5, 0, 30, 10, 0.1, -0.15},
          {0.5, 0, -30, -10, -0.1, 0.15},
          {0.6, 20, 20, 0, 0.3, 0.2},
          {0.6, -20, 20, 20, -0.3, 0.2},
          {0.6, 20, -20, -20, 0.3, -0.2},
          {0.6, -20, -20, 0, -0.3, -0.2},
          {0.45, 40, 0, 0, 0, 0},
          {0.45, 0, 40, 0, 0, 0},
          {0.7, 10, -10, 30, 0.35, 0.0},
          {0.7, -10, 10, -30, -0.35, 0.0},
          {0.65, 25, 10, 15, 0.0, 0.25},
          {0.65, -25, -10, -15, 0.0, -0.25}};
}

/// The target rendered through the true camera at every pose of poses(), detected.
std::vector<CalibrationView> renderedViews(const TargetSpec& target, int samples) {
  const sim::TargetRenderer renderer(trueCamera(), target, samples);
  std::vector<CalibrationView> views;
  for (const auto& p : poses()) {
    const cv::Mat image = renderer.render(renderer.lookAt(p[0], p[1], p[2], p[3], p[4], p[5]));
    views.push_back({"view" + std::to_string(views.size()), detectTarget(viewOf(image), target)});
  }
  return views;
}

TEST(TargetSpec, ParsesEveryKindAndRefusesBadOnesWithTheReason) {
  const auto c = parseTargetSpec("chessboard:9x6:0.025");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->kind, TargetKind::Chessboard);
  EXPECT_EQ(c->cols, 9);
  EXPECT_EQ(c->rows, 6);
  EXPECT_DOUBLE_EQ(c->spacing_m, 0.025);
  EXPECT_EQ(c->text(), "chessboard:9x6:0.025");
  EXPECT_EQ(parseTargetSpec("acircles:4x11:0.02")->kind, TargetKind::AsymmetricCircles);
  EXPECT_EQ(parseTargetSpec("circles:7x7:0.02")->kind, TargetKind::SymmetricCircles);
  EXPECT_EQ(parseTargetSpec("irdots:7x5:0.03")->kind, TargetKind::IrDots);
  for (const char* bad : {"chessboard", "chessboard:9x6", "board:9x6:0.025", "chessboard:9:0.025",
                          "chessboard:9x1:0.025", "chessboard:9x6:-1", "chessboard:9x6:25mm",
                          "chessboard:7x7:0.02"}) {
    const auto r = parseTargetSpec(bad);
    EXPECT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.status().message().find(bad), std::string::npos) << r.status().message();
  }
}

TEST(JarvisHull, WrapsTheExtremePointsAndLeavesOutInteriorAndCollinearOnes) {
  std::vector<Eigen::Vector2d> p;
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) p.emplace_back(10.0 * x, 10.0 * y);  // a 7 x 5 grid
  }
  p.emplace_back(31.0, 21.0);
  const std::vector<std::size_t> hull = jarvisHull(p);
  ASSERT_EQ(hull.size(), 4u);  // only the corners: edge points are collinear
  std::vector<Eigen::Vector2d> corners;
  for (std::size_t i : hull) corners.push_back(p[i]);
  for (const Eigen::Vector2d& want : {Eigen::Vector2d(0, 0), Eigen::Vector2d(60, 0),
                                      Eigen::Vector2d(60, 40), Eigen::Vector2d(0, 40)}) {
    EXPECT_NE(std::find(corners.begin(), corners.end(), want), corners.end()) << want.transpose();
  }
}

// OpenCV's sample images and its own result for them (Debian's opencv-doc).
TEST(Calibration, OpenCvSampleChessboardsMatchTheReferenceWithin1Percent) {
  const fs::path dir = APSCR_OPENCV_SAMPLES_DIR;
  ASSERT_TRUE(fs::exists(dir / "left01.jpg"))
      << dir << ": OpenCV's sample images are missing (scripts/bootstrap.sh installs opencv-doc)";
  const cv::FileStorage reference((dir / "left_intrinsics.yml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(reference.isOpened());
  cv::Mat k_ref;
  reference["camera_matrix"] >> k_ref;
  const auto target = parseTargetSpec("chessboard:9x6:0.025");
  std::vector<CalibrationView> views;
  for (int i = 1; i <= 14; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    if (!fs::exists(dir / name)) continue;  // the set has no left10
    const cv::Mat image = cv::imread((dir / name).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty()) << name;
    views.push_back({name, detectTarget(viewOf(image), *target)});
    EXPECT_TRUE(views.back().detection.found) << name;
  }
  ASSERT_EQ(views.size(), 13u);
  // The reference was made with a fixed aspect ratio (its flags: 2).
  CalibrationOptions options;
  options.fix_aspect_ratio = true;
  const auto result = calibrate(views, *target, 640, 480, options);
  ASSERT_TRUE(result.ok()) << result.status().message();
  const CameraModel& c = result->camera;
  EXPECT_NEAR(c.fx, k_ref.at<double>(0, 0), 0.01 * k_ref.at<double>(0, 0));
  EXPECT_NEAR(c.fy, k_ref.at<double>(1, 1), 0.01 * k_ref.at<double>(1, 1));
  EXPECT_NEAR(c.cx, k_ref.at<double>(0, 2), 0.01 * k_ref.at<double>(0, 2));
  EXPECT_NEAR(c.cy, k_ref.at<double>(1, 2), 0.01 * k_ref.at<double>(1, 2));
  EXPECT_LT(result->rms_px, 0.5);
  std::printf(
      "opencv samples: rms %.3f px, fx %.2f fy %.2f cx %.2f cy %.2f (reference %.2f %.2f "
      "%.2f %.2f), %zu used, %zu rejected\n",
      result->rms_px, c.fx, c.fy, c.cx, c.cy, k_ref.at<double>(0, 0), k_ref.at<double>(1, 1),
      k_ref.at<double>(0, 2), k_ref.at<double>(1, 2), result->used.size(), result->rejected.size());
}

TEST(Calibration, RenderedChessboardsGiveBackTheTrueCamera) {
  const CameraModel truth = trueCamera();
  const auto target = parseTargetSpec("chessboard:9x6:0.03");
  const std::vector<CalibrationView> views = renderedViews(*target, 3);
  for (const auto& v : views) ASSERT_TRUE(v.detection.found) << v.name;
  const auto result = calibrate(views, *target, truth.width_px, truth.height_px);
  ASSERT_TRUE(result.ok()) << result.status().message();
  const CameraModel& c = result->camera;
  std::printf(
      "rendered chessboards: rms %.3f px; fx %+.3f fy %+.3f cx %+.3f cy %+.3f px; "
      "k1 %+.5f k2 %+.5f p1 %+.6f p2 %+.6f k3 %+.5f from the truth\n",
      result->rms_px, c.fx - truth.fx, c.fy - truth.fy, c.cx - truth.cx, c.cy - truth.cy,
      c.distortion[0] - truth.distortion[0], c.distortion[1] - truth.distortion[1],
      c.distortion[2] - truth.distortion[2], c.distortion[3] - truth.distortion[3],
      c.distortion[4] - truth.distortion[4]);
  EXPECT_LT(result->rms_px, 0.1);
  EXPECT_NEAR(c.fx, truth.fx, 0.002 * truth.fx);
  EXPECT_NEAR(c.fy, truth.fy, 0.002 * truth.fy);
  EXPECT_NEAR(c.cx, truth.cx, 1.0);
  EXPECT_NEAR(c.cy, truth.cy, 1.0);
  EXPECT_NEAR(c.distortion[0], truth.distortion[0], 0.01);
  EXPECT_NEAR(c.distortion[1], truth.distortion[1], 0.05);
  EXPECT_NEAR(c.distortion[2], truth.distortion[2], 0.0005);
  EXPECT_NEAR(c.distortion[3], truth.distortion[3], 0.0005);
  // Where the views saw the board, every pixel maps to the true ray within a small fraction
  // of a pixel; k2 and k3 trade off against each other, so their values alone say less.
  double worst_px = 0.0;
  for (const CalibrationView& v : views) {
    for (const Eigen::Vector2d& px : v.detection.points_px) {
      worst_px = std::max(
          worst_px,
          (truth.undistortToNormalized(px) - c.undistortToNormalized(px)).norm() * truth.fx);
    }
  }
  std::printf("rendered chessboards: worst ray error at the board points %.3f px\n", worst_px);
  EXPECT_LT(worst_px, 1.0);
  EXPECT_TRUE(result->warnings.empty()) << result->warnings.front();
}

TEST(Calibration, TheInfraredDotPlateIsFoundOrderedAndCalibrates) {
  const CameraModel truth = trueCamera();
  const auto target = parseTargetSpec("irdots:7x5:0.04");
  const sim::TargetRenderer renderer(truth, *target, 3);
  std::vector<CalibrationView> views;
  for (const auto& p : poses()) {
    const Eigen::Isometry3d pose = renderer.lookAt(p[0] * 1.3, p[1], p[2], p[3], p[4], p[5]);
    const cv::Mat image = renderer.render(pose);
    const TargetDetection d = detectTarget(viewOf(image), *target);
    ASSERT_TRUE(d.found) << d.why_not;
    // In grid order: each detected dot is the projection of the plate's dot of that index.
    const auto model = targetPoints(*target);
    for (std::size_t i = 0; i < model.size(); ++i) {
      const auto projected = truth.project(pose * model[i]);
      ASSERT_TRUE(projected.has_value());
      ASSERT_LT((*projected - d.points_px[i]).norm(), 0.5) << "dot " << i;
    }
    views.push_back({"dots" + std::to_string(views.size()), d});
  }
  const auto result = calibrate(views, *target, truth.width_px, truth.height_px);
  ASSERT_TRUE(result.ok()) << result.status().message();
  const CameraModel& c = result->camera;
  std::printf(
      "rendered IR dot plates: rms %.3f px; fx %+.3f fy %+.3f cx %+.3f cy %+.3f px; k1 "
      "%+.5f from the truth\n",
      result->rms_px, c.fx - truth.fx, c.fy - truth.fy, c.cx - truth.cx, c.cy - truth.cy,
      c.distortion[0] - truth.distortion[0]);
  EXPECT_LT(result->rms_px, 0.15);
  EXPECT_NEAR(c.fx, truth.fx, 0.005 * truth.fx);
  EXPECT_NEAR(c.fy, truth.fy, 0.005 * truth.fy);
  EXPECT_NEAR(c.cx, truth.cx, 2.0);
  EXPECT_NEAR(c.cy, truth.cy, 2.0);
  EXPECT_NEAR(c.distortion[0], truth.distortion[0], 0.02);
}

TEST(Calibration, AViewFarWorseThanTheRestIsDroppedAndTheCalibrationRerun) {
  const CameraModel truth = trueCamera();
  const auto target = parseTargetSpec("chessboard:9x6:0.03");
  std::vector<CalibrationView> views = renderedViews(*target, 2);
  // One view's corners are off by a few pixels (a board that bent, a frame that smeared).
  for (std::size_t i = 0; i < views[4].detection.points_px.size(); ++i) {
    views[4].detection.points_px[i] += Eigen::Vector2d(i % 2 ? 3.0 : -3.0, i % 3 ? 2.0 : -2.0);
  }
  views.push_back({"blank", TargetDetection{false, {}, "no 9 x 6 chessboard found"}});
  const auto result = calibrate(views, *target, truth.width_px, truth.height_px);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result->rejected.size(), 2u);
  EXPECT_EQ(result->rejected[0].name, "blank");
  EXPECT_EQ(result->rejected[1].name, "view4");
  EXPECT_NE(result->rejected[1].reason.find("rerun"), std::string::npos);
  EXPECT_EQ(result->used.size(), poses().size() - 1);
  EXPECT_LT(result->rms_px, 0.15);
  EXPECT_NEAR(result->camera.fx, truth.fx, 0.002 * truth.fx);
}

TEST(Calibration, FewViewsOrNarrowCoverageAreReported) {
  const CameraModel truth = trueCamera();
  const auto target = parseTargetSpec("chessboard:9x6:0.02");
  const sim::TargetRenderer renderer(truth, *target, 2);
  std::vector<CalibrationView> views;
  for (double roll : {0.0, 5.0, 10.0, 15.0}) {  // all frontal, all in the middle
    const cv::Mat image = renderer.render(renderer.lookAt(0.6, 2.0, 0.0, roll, 0.0, 0.0));
    views.push_back({"v", detectTarget(viewOf(image), *target)});
  }
  const auto result = calibrate(views, *target, truth.width_px, truth.height_px);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result->warnings.size(), 2u);
  EXPECT_NE(result->warnings[0].find("cover"), std::string::npos);
  EXPECT_NE(result->warnings[1].find("tilt"), std::string::npos);
  views.resize(2);
  const auto refused = calibrate(views, *target, truth.width_px, truth.height_px);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("at least 3"), std::string::npos);
}

TEST(Calibration, TheCameraFileIsReadBackByTheCameraReader) {
  const CameraModel truth = trueCamera();
  const auto target = parseTargetSpec("chessboard:9x6:0.03");
  const std::vector<CalibrationView> views = renderedViews(*target, 2);
  const auto result = calibrate(views, *target, truth.width_px, truth.height_px);
  ASSERT_TRUE(result.ok());
  const fs::path file =
      fs::temp_directory_path() / ("apscr-calib-" + std::to_string(getpid()) + ".yml");
  writeCalibrationFile(file, *result);
  const CameraModel back = readCameraFile(file);
  EXPECT_DOUBLE_EQ(back.fx, result->camera.fx);
  EXPECT_DOUBLE_EQ(back.cy, result->camera.cy);
  EXPECT_DOUBLE_EQ(back.distortion[0], result->camera.distortion[0]);
  const cv::FileStorage fs(file.string(), cv::FileStorage::READ);
  EXPECT_EQ(static_cast<int>(fs["nframes"]), static_cast<int>(result->used.size()));
  EXPECT_NEAR(static_cast<double>(fs["avg_reprojection_error"]), result->rms_px, 1e-12);
  cv::Mat per_view;
  fs["per_view_reprojection_errors"] >> per_view;
  EXPECT_EQ(per_view.rows, static_cast<int>(result->used.size()));
  fs::remove(file);
}

TEST(Calibration, SymmetricAndAsymmetricCircleGridsAreFoundInOrder) {
  const CameraModel truth = trueCamera();
  for (const char* text : {"circles:7x6:0.03", "acircles:4x11:0.02"}) {
    const auto target = parseTargetSpec(text);
    ASSERT_TRUE(target.ok()) << text;
    const sim::TargetRenderer renderer(truth, *target, 2);
    const auto model = targetPoints(*target);
    for (const auto& p : {std::array<double, 6>{0.6, 0, 0, 0, 0, 0},
                          std::array<double, 6>{0.6, 25, -15, 10, 0.1, 0.05}}) {
      const Eigen::Isometry3d pose = renderer.lookAt(p[0], p[1], p[2], p[3], p[4], p[5]);
      const TargetDetection d = detectTarget(viewOf(renderer.render(pose)), *target);
      ASSERT_TRUE(d.found) << text << ": " << d.why_not;
      ASSERT_EQ(d.points_px.size(), model.size());
      for (std::size_t i = 0; i < model.size(); ++i) {
        const auto projected = truth.project(pose * model[i]);
        ASSERT_TRUE(projected.has_value());
        EXPECT_LT((*projected - d.points_px[i]).norm(), 1.0) << text << " point " << i;
      }
    }
  }
}

}  // namespace
}  // namespace apscr::localization
