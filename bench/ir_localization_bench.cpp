// Accuracy and speed of the ceiling-landmark localization, with its peers measured in the same
// run. ir3x3: AprilTag 3 (tag36h11, decimation 2), OpenCV's connectedComponentsWithStats on the
// same binary frame, and reading the frame from memory. circle4x4: OpenCV's ArUco (4x4
// dictionary), with and without its sub-pixel corner refinement.
//
// Usage: ir_localization_bench [--frames N] [--quick]
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "bench_stats.hpp"
#include "ir_fixtures.hpp"

extern "C" {  // libapriltag's common/ headers lack C++ guards
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace apscr;
using Clock = std::chrono::steady_clock;
constexpr double kCameraZ = 1.2;

using bench::quantile;

struct Condition {
  const char* name;
  localization::LandmarkFamily family = localization::LandmarkFamily::Ir3x3;
  double min_distance_m, max_distance_m;
  double max_tilt_deg;
  sim::IrRenderOptions render;
  bool mapped = true;  ///< false: the map lacks the landmark in view (no pose may come out)
};

// Robot poses drawn at random under one landmark: accuracy of the least-squares pose and the
// source's centroid-and-azimuth pose.
void accuracy(const Condition& c, int frames, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const localization::CameraModel camera = test::testCamera(1.0);
  sim::IrCameraRenderer renderer(camera, localization::LandmarkMap{});
  localization::IrLandmarkDetector detector(camera);
  localization::IrDetectorResult det;
  localization::CircleMarkerDetector circle_detector(camera);
  localization::CircleDetectorResult circle_det;
  std::vector<double> pos_mm, yaw_deg, src_pos_mm;
  int detected = 0, wrong_id = 0, in_view = 0, false_pose = 0;
  for (int k = 0; k < frames; ++k) {
    const bool circle = c.family == localization::LandmarkFamily::Circle4x4;
    const int id = static_cast<int>(rng() % (circle ? 4096 : 512));
    const double distance = c.min_distance_m + (c.max_distance_m - c.min_distance_m) * uni(rng);
    localization::MapLandmark lm =
        test::irLandmark(id, 20.0, 3.0, kCameraZ + distance, (uni(rng) - 0.5) * 2.0 * M_PI);
    if (circle) {
      lm.family = localization::LandmarkFamily::Circle4x4;
      lm.size_m = 0.30;
    }
    renderer.setMap(localization::LandmarkMap({lm}));
    // The landmark anywhere in the central part of the view.
    const double reach = 0.25 * distance;
    const core::Pose2 truth{20.0 + (uni(rng) - 0.5) * reach, 3.0 + (uni(rng) - 0.5) * reach,
                            (uni(rng) - 0.5) * 2.0 * M_PI};
    const double tilt = core::degToRad(c.max_tilt_deg) * uni(rng);
    const double dir = 2.0 * M_PI * uni(rng);
    const localization::Attitude attitude{tilt * std::cos(dir), tilt * std::sin(dir)};
    sim::IrRenderOptions render = c.render;
    render.seed = seed * 100003u + static_cast<std::uint64_t>(k);
    const cv::Mat image = renderer.render(truth, attitude, kCameraZ, render);
    ++in_view;
    std::vector<localization::LandmarkObservation> seen;
    if (circle) {
      circle_detector.detect(sim::grayView(image), circle_det);
      seen = localization::observationsOf(circle_det);
    } else {
      detector.detect(sim::grayView(image), det);
      seen = localization::observationsOf(det);
    }
    localization::PoseSolverOptions so;
    so.camera_z_m = kCameraZ;
    localization::MapLandmark other_lm = lm;  // the same landmark under another ID
    other_lm.id = (id + 1) % (circle ? 4096 : 512);
    const localization::LandmarkMap other({other_lm});
    const auto result = localization::localizeLandmarks(seen, c.mapped ? renderer.map() : other,
                                                        camera, attitude, so);
    bool found = false;
    for (const auto& d : seen) {
      if (d.id == id) {
        found = true;
      } else {
        ++wrong_id;
      }
    }
    if (found) ++detected;
    if (!result.ok) continue;
    const double e = std::hypot(result.pose.pose.x_m - truth.x_m, result.pose.pose.y_m - truth.y_m);
    if (!found || !c.mapped) ++false_pose;
    pos_mm.push_back(1e3 * e);
    yaw_deg.push_back(
        std::abs(core::radToDeg(core::wrapAngleRad(result.pose.pose.yaw_rad - truth.yaw_rad))));
    src_pos_mm.push_back(1e3 * std::hypot(result.centroid_azimuth.x_m - truth.x_m,
                                          result.centroid_azimuth.y_m - truth.y_m));
  }
  std::printf(
      "{\"bench\":\"%s_accuracy\",\"condition\":\"%s\",\"frames\":%d,\"detection_rate\":%.4f,"
      "\"wrong_ids\":%d,\"poses\":%zu,\"false_poses\":%d,"
      "\"position_mm\":{\"median\":%.3f,\"p95\":%.3f,\"max\":%.3f},"
      "\"heading_deg\":{\"median\":%.4f,\"p95\":%.4f,\"max\":%.4f},"
      "\"source_method_position_mm\":{\"median\":%.2f,\"max\":%.2f}}\n",
      std::string(localization::familyName(c.family)).c_str(), c.name, frames,
      static_cast<double>(detected) / in_view, wrong_id, pos_mm.size(), false_pose,
      quantile(pos_mm, 0.5), quantile(pos_mm, 0.95), quantile(pos_mm, 1.0), quantile(yaw_deg, 0.5),
      quantile(yaw_deg, 0.95), quantile(yaw_deg, 1.0), quantile(src_pos_mm, 0.5),
      quantile(src_pos_mm, 1.0));
}

// Median time of `fn` over `reps` runs, microseconds.
template <typename F>
double medianMicros(int reps, F&& fn) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps));
  for (int i = 0; i < reps; ++i) {
    const auto a = Clock::now();
    fn();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  return quantile(t, 0.5);
}

volatile std::uint64_t g_sink = 0;

// AprilTag 3 (tag36h11, decimation 2, one thread) on a frame of the given size holding one tag:
// median microseconds per frame, and how many tags it found.
double aprilTagMicros(int rows, int cols, int reps, int& tags_found) {
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, family);
  td->quad_decimate = 2.0f;
  td->nthreads = 1;
  image_u8_t* tag = apriltag_to_image(family, 7);
  cv::Mat tag_frame(rows, cols, CV_8U, cv::Scalar(200));
  const int cell = cols / 40;
  for (int y = 0; y < tag->height; ++y) {
    for (int x = 0; x < tag->width; ++x) {
      cv::rectangle(tag_frame, cv::Rect(cols / 3 + x * cell, rows / 3 + y * cell, cell, cell),
                    cv::Scalar(tag->buf[y * tag->stride + x]), cv::FILLED);
    }
  }
  image_u8_t at_image{tag_frame.cols, tag_frame.rows, static_cast<int32_t>(tag_frame.step),
                      tag_frame.data};
  const double us = medianMicros(reps, [&] {
    zarray_t* found = apriltag_detector_detect(td, &at_image);
    tags_found = zarray_size(found);
    apriltag_detections_destroy(found);
  });
  // image_u8_destroy is not exported by Debian's libapriltag; the image is two callocs.
  std::free(tag->buf);
  std::free(tag);
  apriltag_detector_destroy(td);
  tag36h11_destroy(family);
  return us;
}

void speed(double scale, int reps) {
  const localization::CameraModel camera = test::testCamera(scale);
  const localization::LandmarkMap map({test::irLandmark(337, 20.0, 3.0, kCameraZ + 4.5, 0.5)});
  const sim::IrCameraRenderer renderer(camera, map);
  const core::Pose2 pose{20.05, 2.97, 0.2};
  const cv::Mat image = renderer.render(pose, {}, kCameraZ, sim::standardIrRenderOptions());
  localization::IrLandmarkDetector detector(camera);
  localization::IrDetectorResult det;
  localization::PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  bool ok = true;
  localization::IrStageTimes stages{};
  const double ours = medianMicros(reps, [&] {
    detector.detect(sim::grayView(image), det);
    const auto r = localization::localizeIr(det, map, camera, {}, so);
    ok = ok && r.ok;
    stages = det.times;
  });
  // Reading the frame from memory: sum of every byte, 8 at a time.
  const double read = medianMicros(reps, [&] {
    std::uint64_t acc = 0;
    for (int y = 0; y < image.rows; ++y) {
      const std::uint8_t* row = image.ptr<std::uint8_t>(y);
      for (int x = 0; x + 8 <= image.cols; x += 8) {
        std::uint64_t w;
        std::memcpy(&w, row + x, 8);
        acc += w;
      }
    }
    g_sink = g_sink + acc;
  });
  // OpenCV's labeling (BBDT) of the same binary frame.
  cv::Mat binary;
  cv::threshold(image, binary, det.threshold - 1, 255, cv::THRESH_BINARY);
  cv::Mat labels, stats, centroids;
  const double ccl = medianMicros(reps, [&] {
    g_sink = g_sink + static_cast<std::uint64_t>(cv::connectedComponentsWithStats(
                          binary, labels, stats, centroids, 8, CV_32S));
  });
  int tags_found = 0;
  const double atag = aprilTagMicros(image.rows, image.cols, std::max(5, reps / 20), tags_found);
  std::printf(
      "{\"bench\":\"ir3x3_speed\",\"frame\":\"%dx%d\",\"ok\":%s,\"ours_us\":%.1f,"
      "\"stages_us\":{\"threshold\":%.1f,\"runs\":%.1f,\"labeling\":%.1f,\"candidates\":%.1f,"
      "\"triples\":%.1f,\"decode\":%.1f},"
      "\"read_frame_us\":%.1f,\"ours_over_read\":%.1f,"
      "\"opencv_ccl_us\":%.1f,\"opencv_ccl_over_ours\":%.1f,"
      "\"apriltag_us\":%.1f,\"apriltag_tags\":%d,\"apriltag_over_ours\":%.1f}\n",
      image.cols, image.rows, ok ? "true" : "false", ours, stages.threshold.count() / 1e3,
      stages.runs.count() / 1e3, stages.labeling.count() / 1e3, stages.candidates.count() / 1e3,
      stages.triples.count() / 1e3, stages.decode.count() / 1e3, read, ours / read, ccl, ccl / ours,
      atag, tags_found, atag / ours);
}

// circle4x4 at one frame size against OpenCV's ArUco (4x4 dictionary, one marker in a frame of
// the same size) and AprilTag 3 on the same frame; and the corner accuracy on rendered markers.
void circleSpeed(double scale, int reps) {
  const localization::CameraModel camera = test::testCamera(scale);
  localization::MapLandmark m = test::irLandmark(1234, 20.0, 3.0, kCameraZ + 4.5, 0.5);
  m.family = localization::LandmarkFamily::Circle4x4;
  m.size_m = 0.30;
  const localization::LandmarkMap map({m});
  const sim::IrCameraRenderer renderer(camera, map);
  const core::Pose2 pose{20.05, 2.97, 0.2};
  const cv::Mat image = renderer.render(pose, {}, kCameraZ, sim::standardCeilingRenderOptions());
  localization::CircleMarkerDetector detector(camera);
  localization::CircleDetectorResult det;
  localization::PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  bool ok = true;
  const double ours = medianMicros(reps, [&] {
    detector.detect(sim::grayView(image), det);
    const auto r =
        localization::localizeLandmarks(localization::observationsOf(det), map, camera, {}, so);
    ok = ok && r.ok;
  });
  // ArUco: a 4x4 marker of about the same size in the image, on a white frame.
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Mat marker;
  const int side = static_cast<int>(det.markers.empty() ? 60 : det.markers[0].side_px);
  cv::aruco::drawMarker(dict, 7, std::max(24, side), marker, 1);
  cv::Mat aruco_frame(image.rows, image.cols, CV_8U, cv::Scalar(215));
  marker.copyTo(aruco_frame(cv::Rect(image.cols / 3, image.rows / 3, marker.cols, marker.rows)));
  cv::GaussianBlur(aruco_frame, aruco_frame, cv::Size(0, 0), 0.7);
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  const double aruco = medianMicros(std::max(5, reps / 5), [&] {
    cv::aruco::detectMarkers(aruco_frame, dict, corners, ids, params);
  });
  const std::size_t aruco_found = ids.size();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  const double aruco_subpix = medianMicros(std::max(5, reps / 5), [&] {
    cv::aruco::detectMarkers(aruco_frame, dict, corners, ids, params);
  });
  int tags_found = 0;
  const double atag = aprilTagMicros(image.rows, image.cols, std::max(5, reps / 5), tags_found);
  std::printf(
      "{\"bench\":\"circle4x4_speed\",\"frame\":\"%dx%d\",\"ok\":%s,\"ours_us\":%.1f,"
      "\"stages_us\":{\"binarize\":%.1f,\"morphology\":%.1f,\"edges\":%.1f,\"hough\":%.1f,"
      "\"subpixel\":%.1f,\"decode\":%.1f},"
      "\"aruco_us\":%.1f,\"aruco_found\":%zu,\"aruco_over_ours\":%.2f,"
      "\"aruco_subpix_us\":%.1f,\"aruco_subpix_over_ours\":%.2f,"
      "\"apriltag_us\":%.1f,\"apriltag_tags\":%d,\"apriltag_over_ours\":%.2f}\n",
      image.cols, image.rows, ok ? "true" : "false", ours, det.times.binarize.count() / 1e3,
      det.times.morphology.count() / 1e3, det.times.edges.count() / 1e3,
      det.times.hough.count() / 1e3, det.times.subpixel.count() / 1e3,
      det.times.decode.count() / 1e3, aruco, aruco_found, aruco / ours, aruco_subpix,
      aruco_subpix / ours, atag, tags_found, atag / ours);
}

void circleCorners(int frames) {
  const localization::CameraModel camera = test::testCamera(1.0);
  sim::IrCameraRenderer renderer(camera, localization::LandmarkMap{});
  localization::CircleMarkerDetector detector(camera);
  localization::CircleDetectorResult det;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> ours, subpix;
  for (int k = 0; k < frames; ++k) {
    localization::MapLandmark m =
        test::irLandmark(static_cast<int>(rng() % 4096), 20.0, 3.0, kCameraZ + 4.0 + uni(rng),
                         2.0 * M_PI * uni(rng));
    m.family = localization::LandmarkFamily::Circle4x4;
    m.size_m = 0.30;
    renderer.setMap(localization::LandmarkMap({m}));
    const core::Pose2 pose{20.0 + (uni(rng) - 0.5), 3.0 + (uni(rng) - 0.5), 2.0 * M_PI * uni(rng)};
    sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
    render.seed = static_cast<std::uint64_t>(k) + 7;
    detector.detect(sim::grayView(renderer.render(pose, {}, kCameraZ, render)), det);
    if (det.markers.size() != 1) continue;
    const std::array<Eigen::Vector2d, 4> cells{Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 0),
                                               Eigen::Vector2d(4, 4), Eigen::Vector2d(0, 4)};
    for (std::size_t q = 0; q < 4; ++q) {
      const auto truth =
          renderer.projectWorld(m.platePoint(cells[q].x(), cells[q].y()), pose, {}, kCameraZ);
      if (!truth) continue;
      ours.push_back((*truth - det.markers[0].corners_px[q]).norm());
      subpix.push_back((*truth - det.markers[0].corners_subpix_px[q]).norm());
    }
  }
  std::printf(
      "{\"bench\":\"circle4x4_corners\",\"corners\":%zu,\"error_px\":{\"median\":%.4f,\"p95\":%.4f,"
      "\"max\":%.4f},\"cornersubpix_only_px\":{\"median\":%.4f,\"p95\":%.4f}}\n",
      ours.size(), quantile(ours, 0.5), quantile(ours, 0.95), quantile(ours, 1.0),
      quantile(subpix, 0.5), quantile(subpix, 0.95));
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--quick") {
      quick = true;
    } else {
      std::fprintf(stderr,
                   "usage: ir_localization_bench [--frames N] [--quick]\n"
                   "  prints one JSON line per measurement (accuracy sweeps, then speed)\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (quick) frames = std::min(frames, 30);
  sim::IrRenderOptions standard = sim::standardIrRenderOptions();
  sim::IrRenderOptions distractors = standard;
  distractors.lamps = 3;
  distractors.glints = 4;
  // The stronger noise and blur of the "hard" conditions, for either scene.
  const auto roughened = [](sim::IrRenderOptions o) {
    o.noise_sigma = 6.0;
    o.blur_sigma_px = 1.3;
    return o;
  };
  const sim::IrRenderOptions rough = roughened(standard);
  const auto ir = localization::LandmarkFamily::Ir3x3;
  const std::vector<Condition> conditions = {
      {"standard_4-5m", ir, 4.0, 5.0, 0.0, standard},
      {"distractors_4-5m", ir, 4.0, 5.0, 0.0, distractors},
      {"noise_blur_4-5m", ir, 4.0, 5.0, 0.0, rough},
      {"tilt_5deg_given_4-5m", ir, 4.0, 5.0, 5.0, standard},
      {"standard_3-6m", ir, 3.0, 6.0, 0.0, standard},
      {"unmapped_landmark_with_distractors", ir, 3.0, 6.0, 0.0, distractors, false},
  };
  sim::IrRenderOptions ceiling = sim::standardCeilingRenderOptions();
  const sim::IrRenderOptions ceiling_rough = roughened(ceiling);
  sim::IrRenderOptions ceiling_shadow = ceiling;
  ceiling_shadow.shadow_depth = 0.45;
  const auto circle = localization::LandmarkFamily::Circle4x4;
  const std::vector<Condition> circle_conditions = {
      {"standard_4-5m", circle, 4.0, 5.0, 0.0, ceiling},
      {"noise_blur_4-5m", circle, 4.0, 5.0, 0.0, ceiling_rough},
      {"shadow_4-5m", circle, 4.0, 5.0, 0.0, ceiling_shadow},
      {"tilt_5deg_given_4-5m", circle, 4.0, 5.0, 5.0, ceiling},
      {"standard_3-6m", circle, 3.0, 6.0, 0.0, ceiling},
      {"unmapped_marker", circle, 3.0, 6.0, 0.0, ceiling, false},
  };
  std::uint32_t seed = 1;
  for (const auto& c : conditions) accuracy(c, frames, seed++);
  for (const auto& c : circle_conditions) accuracy(c, frames, seed++);
  circleCorners(quick ? 10 : 100);
  speed(0.5, quick ? 50 : 500);
  speed(1.0, quick ? 50 : 300);
  circleSpeed(0.5, quick ? 20 : 200);
  circleSpeed(1.0, quick ? 20 : 100);
  return 0;
}
