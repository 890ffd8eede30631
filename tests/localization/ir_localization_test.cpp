#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "ir_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace apscr::localization {
namespace {

using test::irLandmark;
using test::testCamera;

constexpr double kCameraZ = 1.2;

struct Frame {
  cv::Mat image;
  IrDetectorResult detections;
  LocalizationResult result;
};

Frame detectAndLocalize(const sim::IrCameraRenderer& renderer, const core::Pose2& pose,
                        const Attitude& attitude = {},
                        const sim::IrRenderOptions& render = sim::standardIrRenderOptions(),
                        const IrDetectorOptions& detector_options = {}) {
  Frame f;
  f.image = renderer.render(pose, attitude, kCameraZ, render);
  IrLandmarkDetector detector(renderer.camera(), detector_options);
  detector.detect(sim::grayView(f.image), f.detections);
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  f.result = localizeIr(f.detections, renderer.map(), renderer.camera(), attitude, so);
  return f;
}

double positionError(const LocalizationResult& r, const core::Pose2& truth) {
  return std::hypot(r.pose.pose.x_m - truth.x_m, r.pose.pose.y_m - truth.y_m);
}
double headingErrorDeg(const LocalizationResult& r, const core::Pose2& truth) {
  return std::abs(core::radToDeg(core::wrapAngleRad(r.pose.pose.yaw_rad - truth.yaw_rad)));
}

TEST(IrLocalization, SingleLandmarkGivesAccuratePose) {
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({irLandmark(337, 12.0, 3.5, 5.7, 0.4)}));
  const core::Pose2 truth{12.13, 3.41, 0.9};
  const Frame f = detectAndLocalize(renderer, truth);
  ASSERT_EQ(f.detections.landmarks.size(), 1u);
  EXPECT_EQ(f.detections.landmarks[0].id, 337);
  ASSERT_TRUE(f.result.ok) << f.result.error;
  EXPECT_LT(positionError(f.result, truth), 0.005);
  EXPECT_LT(headingErrorDeg(f.result, truth), 0.1);
  // The source's centroid-and-azimuth method is close too, if less accurate.
  EXPECT_NEAR(f.result.centroid_azimuth.x_m, truth.x_m, 0.05);
  EXPECT_NEAR(f.result.centroid_azimuth.yaw_rad, truth.yaw_rad, core::degToRad(2.0));
  EXPECT_GT(f.result.pose.covariance(0, 0), 0.0);
  EXPECT_LT(std::sqrt(f.result.pose.covariance(0, 0)), 0.01);
  EXPECT_EQ(f.result.marks_used, 3 + 4);  // B, C, A and the four ID marks of 337
}

// Step 1 and Steps 2-4 on a rendered frame: the threshold lies between background and marks,
// every disc becomes one candidate, and centroids are sub-pixel accurate.
TEST(IrDetectorStages, ThresholdCandidatesAndSubPixelCentroids) {
  const MapLandmark lm = irLandmark(0b111111111, 3.0, 1.0, 5.0, 0.0);
  const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({lm}));
  const core::Pose2 pose{2.93, 1.08, 0.2};
  const Frame f = detectAndLocalize(renderer, pose);
  EXPECT_GT(f.detections.threshold, f.detections.background + 40);
  EXPECT_LT(f.detections.threshold, 200);
  EXPECT_EQ(f.detections.candidates.size(), 12u);  // 3 position + 9 ID discs
  ASSERT_EQ(f.detections.landmarks.size(), 1u);
  double worst = 0.0;
  for (const auto& mark : f.detections.landmarks[0].marks) {
    const auto truth = renderer.projectWorld(lm.ir3x3Point(mark.i, mark.j), pose, {}, kCameraZ);
    ASSERT_TRUE(truth.has_value());
    worst = std::max(worst, (*truth - mark.pixel).norm());
  }
  EXPECT_LT(worst, 0.2) << "worst centroid error, pixels";
  EXPECT_GT(f.detections.times.total().count(), 0);

  IrDetectorOptions fixed;
  fixed.threshold_mode = IrDetectorOptions::Threshold::Fixed;
  fixed.fixed_threshold = 250;  // above every mark: nothing is bright
  const Frame dark = detectAndLocalize(renderer, pose, {}, sim::standardIrRenderOptions(), fixed);
  EXPECT_EQ(dark.detections.threshold, 250);
  EXPECT_TRUE(dark.detections.candidates.empty());
  EXPECT_FALSE(dark.result.ok);
}

TEST(IrLocalization, DecodesAll512Ids) {
  sim::IrRenderOptions render = sim::standardIrRenderOptions();
  // A small frame (320x240) with the landmark near: marks as large in pixels as at VGA and
  // 4.5 m, at a quarter of the rendering cost (this test also runs under the sanitizers).
  sim::IrCameraRenderer renderer(testCamera(0.25), LandmarkMap{});
  int wrong = 0;
  int missed = 0;
  for (int id = 0; id < 512; ++id) {
    renderer.setMap(LandmarkMap({irLandmark(id, 0.0, 0.0, kCameraZ + 2.2, 0.3 * id)}));
    render.seed = static_cast<std::uint64_t>(id) + 1;
    const Frame f = detectAndLocalize(renderer, {0.05, -0.03, 0.0}, {}, render);
    if (f.detections.landmarks.size() != 1) {
      ++missed;
    } else if (f.detections.landmarks[0].id != id) {
      ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(missed, 0);
}

TEST(IrLocalization, SeveralLandmarksAreSolvedJointly) {
  const LandmarkMap map({irLandmark(17, 10.0, 3.0, 5.5, 0.0), irLandmark(300, 11.2, 3.3, 5.6, 1.5),
                         irLandmark(45, 10.6, 2.3, 5.4, -2.0)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const core::Pose2 truth{10.55, 2.95, -0.4};
  const Frame f = detectAndLocalize(renderer, truth);
  ASSERT_EQ(f.detections.landmarks.size(), 3u);
  std::vector<int> ids;
  for (const auto& d : f.detections.landmarks) ids.push_back(d.id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<int>{17, 45, 300}));
  ASSERT_TRUE(f.result.ok) << f.result.error;
  for (const auto& rep : f.result.landmarks) EXPECT_TRUE(rep.used) << rep.id << ": " << rep.note;
  EXPECT_LT(positionError(f.result, truth), 0.004);
  EXPECT_LT(headingErrorDeg(f.result, truth), 0.05);
}

// A landmark whose marks disagree with all the others (its ID misread into another mapped
// landmark, here the map's entry moved 2 m): with three in view the other two agree without
// it, and it is left out saying why; with two there is no telling which is wrong: no pose.
TEST(IrLocalization, OneLandmarkDisagreeingWithTheOthersIsLeftOutAndWithTwoNoPoseIsGiven) {
  const LandmarkMap truth_map({irLandmark(17, 10.0, 3.0, 5.5, 0.0),
                               irLandmark(300, 11.2, 3.3, 5.6, 1.5),
                               irLandmark(45, 10.6, 2.3, 5.4, -2.0)});
  const sim::IrCameraRenderer renderer(testCamera(), truth_map);
  const core::Pose2 truth{10.55, 2.95, -0.4};
  const Frame f = detectAndLocalize(renderer, truth);
  ASSERT_EQ(f.detections.landmarks.size(), 3u);
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  const LandmarkMap wrong({irLandmark(17, 10.0, 3.0, 5.5, 0.0),
                           irLandmark(300, 11.2, 3.3, 5.6, 1.5),
                           irLandmark(45, 12.6, 2.3, 5.4, -2.0)});
  const LocalizationResult r = localizeIr(f.detections, wrong, renderer.camera(), {}, so);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(positionError(r, truth), 0.004);
  for (const auto& rep : r.landmarks) {
    EXPECT_EQ(rep.used, rep.id != 45) << rep.id << ": " << rep.note;
    if (rep.id == 45) {
      EXPECT_NE(rep.note.find("left out"), std::string::npos) << rep.note;
    }
  }
  std::size_t others = 0;  // every mark of the two landmarks kept
  for (const auto& d : f.detections.landmarks) others += d.id == 45 ? 0 : d.marks.size();
  EXPECT_EQ(r.marks_used, static_cast<int>(others));
  // Two in view, one of them wrong: refused.
  const LandmarkMap two(
      {irLandmark(17, 10.0, 3.0, 5.5, 0.0), irLandmark(45, 12.6, 2.3, 5.4, -2.0)});
  const LocalizationResult r2 = localizeIr(f.detections, two, renderer.camera(), {}, so);
  EXPECT_FALSE(r2.ok);
  EXPECT_NE(r2.error.find("reprojection RMS"), std::string::npos) << r2.error;
}

TEST(IrLocalization, BrightDistractorsDoNotChangeTheAnswer) {
  const LandmarkMap map({irLandmark(201, 5.0, 2.0, 5.0, 0.7)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const core::Pose2 truth{5.1, 2.1, 0.1};
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    sim::IrRenderOptions render = sim::standardIrRenderOptions();
    render.lamps = 3;
    render.glints = 4;
    render.seed = seed;
    const Frame f = detectAndLocalize(renderer, truth, {}, render);
    for (const auto& d : f.detections.landmarks) EXPECT_EQ(d.id, 201) << "seed " << seed;
    if (f.result.ok) {
      ++solved;
      EXPECT_LT(positionError(f.result, truth), 0.008) << "seed " << seed;
    } else {
      ADD_FAILURE() << "seed " << seed << ": " << f.result.error;
    }
  }
  EXPECT_EQ(solved, 8);
}

TEST(IrLocalization, TiltGivenByTheInclinometerIsCorrected) {
  const LandmarkMap map({irLandmark(99, 5.0, 2.0, 5.5, 0.2)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const core::Pose2 truth{5.2, 1.9, 2.0};
  const Attitude tilt{core::degToRad(3.0), core::degToRad(-4.0)};
  const Frame f = detectAndLocalize(renderer, truth, tilt);
  ASSERT_TRUE(f.result.ok) << f.result.error;
  EXPECT_LT(positionError(f.result, truth), 0.008);
  // The same frame believed level is wrong by centimetres: the correction matters.
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  const LocalizationResult level = localizeIr(f.detections, map, renderer.camera(), {}, so);
  if (level.ok) {
    EXPECT_GT(positionError(level, truth), 0.05);
  }
}

TEST(IrLocalization, TiltBeyondTheLimitIsRefused) {
  const LandmarkMap map({irLandmark(99, 5.0, 2.0, 5.5, 0.2)});
  const sim::IrCameraRenderer renderer(testCamera(), map);
  const Frame f =
      detectAndLocalize(renderer, {5.0, 2.0, 0.0}, {core::degToRad(4.5), core::degToRad(4.5)});
  EXPECT_FALSE(f.result.ok);
  EXPECT_NE(f.result.error.find("tilt"), std::string::npos) << f.result.error;
  EXPECT_EQ(f.detections.landmarks.size(), 1u);  // seen, but the frame is refused
}

TEST(IrLocalization, LandmarkCutByTheBorderGivesNoWrongPose) {
  const MapLandmark lm = irLandmark(0b101101101, 5.0, 2.0, 5.0, 0.0);
  const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({lm}));
  // Slide the landmark out of view across the right border, a few pixels at a time.
  int cut_reported = 0;
  for (int k = 0; k < 40; ++k) {
    const core::Pose2 truth{5.0 - 2.2 - 0.006 * k, 2.0, 0.0};
    const Frame f = detectAndLocalize(renderer, truth);
    for (const auto& d : f.detections.landmarks) EXPECT_EQ(d.id, lm.id) << "step " << k;
    if (f.result.ok) {
      EXPECT_LT(positionError(f.result, truth), 0.008) << "step " << k;
    }
    cut_reported += f.detections.cut_by_border;
    // A cut landmark is reported as not certain, never decoded.
    for (const IrRejected& r : f.detections.rejected) {
      if (r.reason.find("border") != std::string::npos) {
        EXPECT_EQ(f.detections.landmarks.size(), 0u);
      }
    }
  }
  EXPECT_GT(cut_reported, 0) << "the sweep never cut the landmark: move it";
}

// A thin bright streak (a tube lamp's reflection, a glinting pipe) crossing the landmark at
// every angle: the landmark is either read with its own ID or refused as uncertain with the
// reason, never read with another ID, and never gives a wrong pose.
TEST(IrIntegrity, AStreakAcrossTheLandmarkAtAnyAngleNeverGivesAnotherId) {
  const MapLandmark lm = irLandmark(0b100101011, 12.0, 3.5, 5.7, 0.3);
  const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({lm}));
  const core::Pose2 truth{12.03, 3.47, 0.1};
  const cv::Mat clean = renderer.render(truth, {}, kCameraZ, sim::standardIrRenderOptions());
  IrLandmarkDetector detector(renderer.camera());
  IrDetectorResult out;
  detector.detect(sim::grayView(clean), out);
  ASSERT_EQ(out.landmarks.size(), 1u);
  ASSERT_EQ(out.landmarks[0].id, lm.id);
  const Eigen::Vector2d b = out.landmarks[0].position_px[0];
  const Eigen::Vector2d c = out.landmarks[0].position_px[1];
  const Eigen::Vector2d a = out.landmarks[0].position_px[2];
  int refused = 0;
  int read = 0;
  for (int k = 0; k < 36; ++k) {
    // Through an ID cell of the lattice, or beside it, at 36 angles.
    const double u = 1.0 + (k % 3);
    const double v = 1.0 + (k / 3) % 3 + (k % 2 == 0 ? 0.0 : 0.4);
    const Eigen::Vector2d through = b + (c - b) * (u / 4.0) + (a - b) * (v / 4.0);
    const double angle = std::numbers::pi * k / 36.0;
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    cv::Mat frame = clean.clone();
    const Eigen::Vector2d p0 = through - 60.0 * dir;
    const Eigen::Vector2d p1 = through + 60.0 * dir;
    cv::line(frame, cv::Point(static_cast<int>(p0.x()), static_cast<int>(p0.y())),
             cv::Point(static_cast<int>(p1.x()), static_cast<int>(p1.y())), cv::Scalar(200), 2,
             cv::LINE_AA);
    detector.detect(sim::grayView(frame), out);
    for (const IrDetection& d : out.landmarks) EXPECT_EQ(d.id, lm.id) << "angle " << k;
    if (out.landmarks.empty()) {
      // Refused with its reason, or not found at all (the streak took a position mark).
      for (const IrRejected& r : out.rejected) EXPECT_FALSE(r.reason.empty());
      ++refused;
    } else {
      ++read;
    }
    PoseSolverOptions so;
    so.camera_z_m = kCameraZ;
    const LocalizationResult r = localizeIr(out, renderer.map(), renderer.camera(), {}, so);
    if (r.ok) {
      EXPECT_LT(positionError(r, truth), 0.005) << "angle " << k;
    }
  }
  EXPECT_GT(refused, 18) << "a streak through the plate makes its ID uncertain";
  std::printf("streaks: %d refused as uncertain, %d read (the streak off the plate's marks)\n",
              refused, read);
}

// A blurred frame where the ID discs fall below the frame's threshold but stay clearly lit on
// the plate: the ID is read from the plate's pixels (each cell lit or dark), not from the
// blobs alone, which would read it with missing bits.
TEST(IrIntegrity, IdDiscsFaintUnderBlurAreReadFromThePlateNotLost) {
  const MapLandmark lm = irLandmark(0b111000101, 12.0, 3.5, 8.5, 0.3);
  const sim::IrCameraRenderer renderer(testCamera(), LandmarkMap({lm}));
  sim::IrRenderOptions blurred = sim::standardIrRenderOptions();
  blurred.blur_sigma_px = 2.0;
  const core::Pose2 truth{12.03, 3.47, 0.1};
  IrDetectorOptions high;  // a threshold this high leaves some ID discs out of the blobs
  high.auto_fraction = 0.6;
  const Frame f = detectAndLocalize(renderer, truth, {}, blurred, high);
  ASSERT_EQ(f.detections.landmarks.size(), 1u);
  EXPECT_EQ(f.detections.landmarks[0].id, lm.id);
  // None of its five ID discs was a blob: read from the plate alone.
  EXPECT_EQ(f.detections.landmarks[0].marks.size(), 3u);
  ASSERT_TRUE(f.result.ok) << f.result.error;
  EXPECT_LT(positionError(f.result, truth), 0.01);
}

TEST(IrLocalization, NoLandmarkGivesNoPoseAndSaysWhy) {
  const LandmarkMap map({irLandmark(7, 50.0, 2.0, 5.0, 0.0)});  // far out of view
  const sim::IrCameraRenderer renderer(testCamera(), map);
  sim::IrRenderOptions render = sim::standardIrRenderOptions();
  render.lamps = 2;
  render.glints = 3;
  const Frame f = detectAndLocalize(renderer, {5.0, 2.0, 0.0}, {}, render);
  EXPECT_FALSE(f.result.ok);
  EXPECT_EQ(f.result.error, "no landmark in view");
  EXPECT_TRUE(f.detections.landmarks.empty());
}

// The detections of one standard, level frame (for tests that then solve against other maps).
IrDetectorResult detectLevelFrame(const sim::IrCameraRenderer& renderer, const core::Pose2& pose) {
  const cv::Mat image = renderer.render(pose, {}, kCameraZ, sim::standardIrRenderOptions());
  IrDetectorResult det;
  IrLandmarkDetector(renderer.camera()).detect(sim::grayView(image), det);
  return det;
}

TEST(IrLocalization, UnmappedIdIsReportedAndNotUsed) {
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({irLandmark(123, 5.0, 2.0, 5.0, 0.0)}));
  const IrDetectorResult det = detectLevelFrame(renderer, {5.0, 2.0, 0.0});
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  const LandmarkMap other({irLandmark(124, 5.0, 2.0, 5.0, 0.0)});
  const LocalizationResult r = localizeIr(det, other, renderer.camera(), {}, so);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "no mapped landmark in view");
  ASSERT_EQ(r.landmarks.size(), 1u);
  EXPECT_EQ(r.landmarks[0].id, 123);
  EXPECT_FALSE(r.landmarks[0].in_map);
  EXPECT_FALSE(r.landmarks[0].used);
}

// A mapped ID that flipping only its weakly read bits turns into another mapped ID is not used,
// however many bits that takes; a flip that needs a strongly read bit is no doubt.
TEST(IrLocalization, AMappedIdWhoseWeakBitsGiveAnotherMappedIdIsNotUsed) {
  const int id = 0b000010001;
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({irLandmark(id, 5.0, 2.0, 5.0, 0.0)}));
  const IrDetectorResult det = detectLevelFrame(renderer, {5.0, 2.0, 0.0});
  std::vector<LandmarkObservation> seen = observationsOf(det);
  ASSERT_EQ(seen.size(), 1u);
  ASSERT_EQ(seen[0].weak_bits, 0u) << "a clean frame has no weak bit";
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  const int other = id ^ 0b100000100;  // bits 2 and 8
  const LandmarkMap map(
      {irLandmark(id, 5.0, 2.0, 5.0, 0.0), irLandmark(other, 30.0, 2.0, 5.0, 0.0)});
  EXPECT_TRUE(localizeLandmarks(seen, map, renderer.camera(), {}, so).ok);
  seen[0].weak_bits = 0b100000100;
  LocalizationResult r = localizeLandmarks(seen, map, renderer.camera(), {}, so);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.landmarks.size(), 1u);
  EXPECT_TRUE(r.landmarks[0].id_uncertain);
  EXPECT_FALSE(r.landmarks[0].used);
  EXPECT_NE(r.landmarks[0].note.find("2 flips (bits 2, 8) from mapped ID " + std::to_string(other)),
            std::string::npos)
      << r.landmarks[0].note;
  seen[0].weak_bits = 0b000000100;  // bit 8 read strongly: the other ID is not in reach
  r = localizeLandmarks(seen, map, renderer.camera(), {}, so);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.landmarks[0].id_uncertain);
}

TEST(IrLocalization, AMapLandmarkOfTheWrongSizeIsNotUsed) {
  const sim::IrCameraRenderer renderer(testCamera(),
                                       LandmarkMap({irLandmark(5, 5.0, 2.0, 5.0, 0.0)}));
  const IrDetectorResult det = detectLevelFrame(renderer, {5.0, 2.0, 0.0});
  PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  const LandmarkMap wrong_pitch({irLandmark(5, 5.0, 2.0, 5.0, 0.0, 0.2)});
  const LocalizationResult r = localizeIr(det, wrong_pitch, renderer.camera(), {}, so);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.landmarks.size(), 1u);
  EXPECT_NE(r.landmarks[0].note.find("size in the image"), std::string::npos)
      << r.landmarks[0].note;
}

}  // namespace
}  // namespace apscr::localization
