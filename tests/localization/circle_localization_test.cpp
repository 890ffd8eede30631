#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "ir_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace apscr::localization {
namespace {

using test::testCamera;

constexpr double kCameraZ = 1.2;

MapLandmark circleMarker(int id, double x, double y, double z, double yaw_rad,
                         double side_m = 0.30) {
  MapLandmark l;
  l.id = id;
  l.family = LandmarkFamily::Circle4x4;
  l.centre_w = {x, y, z};
  l.yaw_rad = yaw_rad;
  l.size_m = side_m;
  return l;
}

struct Frame {
  cv::Mat image;
  CircleDetectorResult detections;
  LocalizationResult result;
};

Frame run(const sim::IrCameraRenderer& renderer, const core::Pose2& pose,
          const Attitude& attitude = {},
          const sim::IrRenderOptions& render = sim::standardCeilingRenderOptions()) {
  Frame f;
  f.image = renderer.render(pose, attitude, kCameraZ, render);
  CircleMarkerDetector detector(renderer.camera());
  detector.detect(sim::grayView(f.image), f.detections);
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  f.result = localizeLandmarks(observationsOf(f.detections), renderer.map(), renderer.camera(),
                               attitude, so);
  return f;
}

double positionError(const LocalizationResult& r, const core::Pose2& truth) {
  return std::hypot(r.pose.pose.x_m - truth.x_m, r.pose.pose.y_m - truth.y_m);
}

TEST(Circle4x4Code, CellsAndDecodeAreInverse) {
  for (int id = 0; id < 4096; ++id) {
    const auto cells = circle4x4Cells(id);
    EXPECT_TRUE(cells[0] && cells[3] && cells[12] && !cells[15]);
    ASSERT_EQ(circle4x4Decode(cells), id);
  }
  auto bad = circle4x4Cells(5);
  bad[15] = true;  // the empty corner holds a disc: not a valid orientation
  EXPECT_EQ(circle4x4Decode(bad), -1);
}

TEST(CircleLocalization, SingleMarkerGivesAccuratePose) {
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({circleMarker(1234, 12.0, 3.5, 5.7, 0.4)}));
  const core::Pose2 truth{12.13, 3.41, 0.9};
  const Frame f = run(renderer, truth);
  ASSERT_EQ(f.detections.markers.size(), 1u)
      << "candidates " << f.detections.candidates << " lines " << f.detections.rejected_lines
      << " code " << f.detections.rejected_code;
  EXPECT_EQ(f.detections.markers[0].id, 1234);
  ASSERT_TRUE(f.result.ok) << f.result.error;
  EXPECT_LT(positionError(f.result, truth), 0.005);
  EXPECT_NEAR(core::radToDeg(core::wrapAngleRad(f.result.pose.pose.yaw_rad - truth.yaw_rad)), 0.0,
              0.1);
  // The source's pixel-size method, without the distortion model, is centimetres off.
  const core::Pose2 source =
      pixelSizePose(f.detections.markers[0], renderer.map().landmarks()[0], renderer.camera());
  EXPECT_LT(std::hypot(source.x_m - truth.x_m, source.y_m - truth.y_m), 0.10);
}

// Step 7: corners to sub-pixel precision on rendered squares, against the projected truth.
TEST(CircleDetectorStages, CornersAreSubPixelAccurate) {
  std::vector<double> refined, subpix;
  for (int k = 0; k < 12; ++k) {
    const MapLandmark m = circleMarker(37 * k + 5, 4.0, 1.0, 5.5, 0.37 * k);
    const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({m}));
    const core::Pose2 pose{4.0 + 0.05 * (k % 4) - 0.1, 1.0 - 0.04 * (k % 3), -0.2 * k};
    const Frame f = run(renderer, pose);
    ASSERT_EQ(f.detections.markers.size(), 1u) << "k " << k;
    const std::array<Eigen::Vector2d, 4> cells{Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 0),
                                               Eigen::Vector2d(4, 4), Eigen::Vector2d(0, 4)};
    for (std::size_t q = 0; q < 4; ++q) {
      const auto truth =
          renderer.projectWorld(m.platePoint(cells[q].x(), cells[q].y()), pose, {}, kCameraZ);
      ASSERT_TRUE(truth.has_value());
      refined.push_back((*truth - f.detections.markers[0].corners_px[q]).norm());
      subpix.push_back((*truth - f.detections.markers[0].corners_subpix_px[q]).norm());
    }
  }
  std::sort(refined.begin(), refined.end());
  std::sort(subpix.begin(), subpix.end());
  const double median = refined[refined.size() / 2];
  std::printf("corner error median %.4f px (cornerSubPix alone %.4f px), max %.4f px\n", median,
              subpix[subpix.size() / 2], refined.back());
  EXPECT_LT(median, 0.05);
  EXPECT_LT(refined.back(), 0.3);
}

// Every ID's cell pattern is decoded above; here rendered markers of the twelve single-bit IDs,
// all-ones, and 200 more drawn at random, each at its own yaw.
TEST(CircleLocalization, DecodesRenderedIds) {
  sim::IrCameraRenderer renderer(testCamera(0.5), LandmarkMap{});
  std::vector<int> ids{0, 4095};
  for (int bit = 0; bit < 12; ++bit) ids.push_back(1 << bit);
  std::uint32_t x = 12345;
  for (int k = 0; k < 200; ++k) {
    x = x * 1664525u + 1013904223u;
    ids.push_back(static_cast<int>(x >> 20) % 4096);
  }
  int wrong = 0, missed = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    renderer.setMap(LandmarkMap(
        {circleMarker(ids[k], 0.0, 0.0, kCameraZ + 3.2, 0.7 * static_cast<double>(k))}));
    sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
    render.seed = k + 1;
    const Frame f = run(renderer, {0.04, -0.02, 0.1}, {}, render);
    if (f.detections.markers.size() != 1) {
      ++missed;
    } else if (f.detections.markers[0].id != ids[k]) {
      ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(missed, 0);
}

TEST(CircleLocalization, SeveralMarkersAreSolvedJointly) {
  const LandmarkMap map({circleMarker(17, 10.0, 3.0, 5.5, 0.0),
                         circleMarker(3000, 11.3, 3.4, 5.6, 1.5),
                         circleMarker(45, 10.5, 2.2, 5.4, -2.0)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const core::Pose2 truth{10.55, 2.95, -0.4};
  const Frame f = run(renderer, truth);
  ASSERT_EQ(f.detections.markers.size(), 3u);
  ASSERT_TRUE(f.result.ok) << f.result.error;
  int expected_points = 0;  // four corners and every disc found, of each marker
  for (const auto& m : f.detections.markers) {
    expected_points += 4 + static_cast<int>(m.discs.size());
    const auto cells = circle4x4Cells(m.id);
    EXPECT_EQ(m.discs.size(),
              static_cast<std::size_t>(std::count(cells.begin(), cells.end(), true)));
  }
  EXPECT_EQ(f.result.marks_used, expected_points);
  for (const auto& rep : f.result.landmarks) EXPECT_TRUE(rep.used) << rep.id << ": " << rep.note;
  EXPECT_LT(positionError(f.result, truth), 0.004);
}

TEST(CircleLocalization, BlurNoiseAndAPartialShadow) {
  const LandmarkMap map({circleMarker(2021, 5.0, 2.0, 5.0, 0.7)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const core::Pose2 truth{5.1, 2.1, 0.1};
  for (const double offset :
       {-300.0, -40.0, 0.0, 40.0, 300.0}) {  // the shadow's edge across the view
    sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
    render.blur_sigma_px = 1.3;
    render.noise_sigma = 5.0;
    render.shadow_depth = 0.45;
    render.shadow_offset_px = offset;
    const Frame f = run(renderer, truth, {}, render);
    ASSERT_EQ(f.detections.markers.size(), 1u)
        << "shadow at " << offset << ": candidates " << f.detections.candidates
        << ", lines rejected " << f.detections.rejected_lines << ", code rejected "
        << f.detections.rejected_code << ", uncertain: "
        << (f.detections.rejected.empty() ? "none" : f.detections.rejected[0].reason);
    EXPECT_EQ(f.detections.markers[0].id, 2021);
    ASSERT_TRUE(f.result.ok) << f.result.error;
    EXPECT_LT(positionError(f.result, truth), 0.008) << "shadow at " << offset;
  }
}

TEST(CircleLocalization, TiltGivenByTheInclinometerIsCorrected) {
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({circleMarker(99, 5.0, 2.0, 5.5, 0.2)}));
  const core::Pose2 truth{5.2, 1.9, 2.0};
  const Attitude tilt{core::degToRad(-3.5), core::degToRad(3.0)};
  const Frame f = run(renderer, truth, tilt);
  ASSERT_TRUE(f.result.ok) << f.result.error;
  EXPECT_LT(positionError(f.result, truth), 0.008);
}

TEST(CircleLocalization, MarkerCutByTheBorderGivesNoWrongPose) {
  const MapLandmark m = circleMarker(0b101101101101, 5.0, 2.0, 5.0, 0.3);
  const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({m}));
  int cut = 0;
  int seen = 0;
  for (int k = 0; k < 60; ++k) {
    const core::Pose2 truth{5.0 - 2.0 - 0.01 * k, 2.0, 0.0};
    const Frame f = run(renderer, truth);
    for (const auto& d : f.detections.markers) EXPECT_EQ(d.id, m.id) << "step " << k;
    if (f.result.ok) {
      EXPECT_LT(positionError(f.result, truth), 0.008) << "step " << k;
    }
    cut += f.detections.cut_by_border;
    seen += static_cast<int>(f.detections.markers.size());
  }
  EXPECT_GT(seen, 0) << "the sweep never saw the whole marker: move it";
  EXPECT_GT(cut, 0) << "the sweep never cut the marker: move it";
}

// A dark cable that crosses the square's border and ends over a disc hides that disc: the
// marker then shows another ID. The ring of white round the square, sampled a pixel apart,
// sees the cable where it crosses (between the samples a cell apart that the border check
// once took), and the marker is refused, never read with that bit lost.
TEST(CircleIntegrity, ACableAcrossTheBorderHidingADiscIsRefusedNotReadAsAnotherId) {
  const int id = 0b100100100101 | (1 << 5);  // bit 5: cell (3, 1)
  const MapLandmark m = circleMarker(id, 5.0, 2.0, 5.0, 0.4);
  const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({m}));
  for (const double enter_v : {0.95, 1.0, 1.05}) {
    const core::Pose2 pose{5.02, 1.97, 0.1};
    sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
    cv::Mat image = renderer.render(pose, {}, kCameraZ, render);
    const auto px = [&](double u, double v) {
      const auto p = renderer.projectWorld(m.platePoint(u, v), pose, {}, kCameraZ);
      EXPECT_TRUE(p.has_value());
      return cv::Point(static_cast<int>(std::lround(p->x())),
                       static_cast<int>(std::lround(p->y())));
    };
    const double cell_px = cv::norm(px(4.0, 0.0) - px(0.0, 0.0)) / 4.0;
    ASSERT_GT(image.at<std::uint8_t>(px(3.5, 1.5)), 150) << "no disc where the cable ends";
    ASSERT_LT(image.at<std::uint8_t>(px(3.5, 2.5)), 100) << "a disc beside it";
    // From the disc's centre out through (4.3, enter_v), on the ring's line 0.3 cells outside
    // the square, between two of its old samples; a cable as dark as the square.
    const Eigen::Vector2d disc(3.5, 1.5);
    const Eigen::Vector2d out = disc + 2.5 * (Eigen::Vector2d(4.3, enter_v) - disc);
    cv::line(image, px(out.x(), out.y()), px(disc.x(), disc.y()), cv::Scalar(30),
             static_cast<int>(std::lround(0.65 * cell_px)), cv::LINE_AA);
    CircleDetectorResult det;
    CircleMarkerDetector(renderer.camera()).detect(sim::grayView(image), det);
    for (const auto& d : det.markers) {
      EXPECT_NE(d.id, id & ~(1 << 5)) << "read with the hidden disc's bit lost";
    }
    EXPECT_TRUE(det.markers.empty())
        << "cable entering at v " << enter_v << ": read as "
        << (det.markers.empty() ? -1 : det.markers[0].id) << ", the marker is " << id;
    ASSERT_EQ(det.rejected.size(), 1u) << "cable entering at v " << enter_v;
    EXPECT_NE(det.rejected[0].reason.find("border"), std::string::npos) << det.rejected[0].reason;
  }
}

// At 640 x 480, 4.8 m below the ceiling, a marker is 28 px across and its discs 4 px; under a
// blur of 1.5 px its border discs run into the white ceiling and notch its edges. The square
// is still found (from its outline where its lines fail) and its cells read about the discs'
// bright cores.
TEST(CircleLocalization, ASmallBlurredMarkerIsFoundAndReadWithItsId) {
  const localization::CameraModel camera = test::testCamera(0.5);
  int found = 0;
  int tries = 0;
  for (int k = 0; k < 24; ++k) {
    const int id = (k * 977 + 311) % 4096;
    const MapLandmark m = circleMarker(id, 5.0, 2.0, 6.0, 0.26 * k);
    const sim::IrCameraRenderer renderer(camera, LandmarkMap({m}));
    sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
    render.blur_sigma_px = 1.5;
    render.noise_sigma = 3.0;
    render.seed = static_cast<std::uint64_t>(k);
    const core::Pose2 truth{5.0 + 0.05 * (k % 5), 2.0 - 0.04 * (k % 3), 0.1 * k};
    const Frame f = run(renderer, truth, {}, render);
    ++tries;
    for (const auto& d : f.detections.markers) EXPECT_EQ(d.id, id) << "pose " << k;
    if (f.detections.markers.size() == 1 && f.result.ok) {
      ++found;
      EXPECT_LT(positionError(f.result, truth), 0.02) << "pose " << k;
    }
  }
  EXPECT_GE(found, tries - 1) << found << " of " << tries << " small blurred markers found";
}

TEST(CircleLocalization, NoMarkerGivesNoPose) {
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({circleMarker(7, 50.0, 2.0, 5.0, 0.0)}));
  sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
  render.shadow_depth = 0.4;
  const Frame f = run(renderer, {5.0, 2.0, 0.0}, {}, render);
  EXPECT_TRUE(f.detections.markers.empty());
  EXPECT_FALSE(f.result.ok);
  EXPECT_EQ(f.result.error, "no landmark in view");
}

// A map with both families: an IR frame and a white-ceiling frame of the same instant are
// solved together, and each family's landmark is looked up in its own family.
TEST(CircleLocalization, MixedFamilyMapIsSolvedJointly) {
  const LandmarkMap map(
      {test::irLandmark(42, 8.0, 1.0, 5.6, 0.5), circleMarker(42, 8.6, 1.3, 5.6, -0.4)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const core::Pose2 truth{8.3, 1.1, 0.25};
  const cv::Mat ir = renderer.render(truth, {}, kCameraZ, sim::standardIrRenderOptions());
  const cv::Mat white = renderer.render(truth, {}, kCameraZ, sim::standardCeilingRenderOptions());
  IrDetectorResult ir_det;
  IrLandmarkDetector(renderer.camera()).detect(sim::grayView(ir), ir_det);
  CircleDetectorResult circle_det;
  CircleMarkerDetector(renderer.camera()).detect(sim::grayView(white), circle_det);
  ASSERT_EQ(ir_det.landmarks.size(), 1u);  // each camera sees only its own family
  ASSERT_EQ(circle_det.markers.size(), 1u);
  std::vector<LandmarkObservation> seen = observationsOf(ir_det);
  const auto circles = observationsOf(circle_det);
  seen.insert(seen.end(), circles.begin(), circles.end());
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  const LocalizationResult r = localizeLandmarks(seen, map, renderer.camera(), {}, so);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.landmarks.size(), 2u);
  EXPECT_TRUE(r.landmarks[0].used);
  EXPECT_TRUE(r.landmarks[1].used);
  EXPECT_EQ(r.marks_used, static_cast<int>(ir_det.landmarks[0].marks.size()) + 4 +
                              static_cast<int>(circle_det.markers[0].discs.size()));
  EXPECT_LT(positionError(r, truth), 0.004);
  // The circle marker's ID 42 must not be taken for the IR landmark 42, or the reverse.
  const LandmarkMap ir_only({test::irLandmark(42, 8.0, 1.0, 5.6, 0.5)});
  const LocalizationResult r2 = localizeLandmarks(circles, ir_only, renderer.camera(), {}, so);
  EXPECT_FALSE(r2.ok);
  EXPECT_EQ(r2.error, "no mapped landmark in view");
}

}  // namespace
}  // namespace apscr::localization
