// Figure 13 of the source (Huang, Tsai and Lin, "Mobile Robot Localization using Ceiling
// Landmarks and Images Captured from an RGB-D Camera", AIM 2012, section IV.B) beside ours: a
// closed loop driven in front of the forward RGB-D camera, and how far from its start the
// odometry ends, for the keyframe thresholds the source compares and frame to frame, all on the
// same rendered frames and on one thread.
//
//   vo_loop_bench [--quick] [--straight-m L] [--rate-hz F] [--speed-mps V]
//
// The loop. The source drives a circle in an indoor room and back to where it started
// (Fig. 13(a)). Our robot drives in the lane between the guide fence and the hall's side wall,
// which is all the forward camera's scene has (sim/src/rgbd_renderer.cpp: floor, fence,
// conveyor and strip, side wall with columns, far and end walls). A circle as large as the
// source's plot does not fit that lane with the body (robot_length_m x robot_width_m about O)
// clear of the fence and the wall, so the loop is a stadium centred on the lane: out along the
// fence (heading +x) for a straight of L metres, a U-turn of kTurnRadiusM towards the wall, back
// along the wall, a U-turn back to the start, turning one way all the time (the truth's last
// pose is the first). The body stays clear of the fence and the wall, the camera further off
// (the first line printed gives both closest approaches), so every frame has textured
// surfaces with depth in view: the wall and the floor in the first U-turn, the fence,
// conveyor and far wall in the second. `--straight-m 0` drives the source's shape, a circle of
// kTurnRadiusM; `--quick` does that at half the frame rate. Frames come at the rate the onboard
// loop triggers the forward camera (kForwardCameraHz) and the robot drives at the cut plan's
// travel speed (CutPlanOptions::travel_speed_mps), each frame rendered once and kept.
//
// The threshold. The source keeps a keyframe while enough SURF points match; ours counts ORB
// matches that are RANSAC inliers (RgbdOdometryOptions::keyframe_min_inliers; 0 = frame to
// frame), with the odometry options the onboard camera worker uses on this camera.
//
// Prints a markdown table (one row per threshold and the source's row), then one JSON line per
// threshold ("bench":"vo_loop"), the source's line ("bench":"vo_loop_source") and a summary
// ("bench":"vo_loop_summary"). Deterministic: the renderer's noise is seeded per frame, and the
// odometry's RANSAC is seeded; only the times vary.
#include "apscr/behaviors/cut_plan.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/localization/rgbd_odometry.hpp"
#include "apscr/localization/tum_dataset.hpp"
#include "apscr/sim/rgbd_renderer.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace apscr;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

/// Frame to frame first, then the source's four thresholds (Fig. 13(b)-(e)).
constexpr std::array<int, 5> kThresholds{0, 30, 50, 75, 100};
constexpr double kTurnRadiusM = 1.0;
constexpr double kStraightM = 3.0;
constexpr double kStartXm = 10.0;  ///< far from both ends of the conveyor
/// The onboard loop's forward camera rate: OnboardLoopOptions' loop_period times
/// forward_camera_every_loops (apscr::onboard is not linked here, so it is restated).
constexpr double kForwardCameraHz = 10.0;
/// rgbd_renderer.cpp draws the hall's side wall this far across the lane from the robot's line.
constexpr double kWallFromLaneM = 3.0;
constexpr std::uint64_t kRenderSeed = 1;

/// The source's words about Fig. 13, printed beside our figures.
constexpr const char* kSourceLoop =
    "\"A mobile robot moves along a circular path and returns back to its original location. "
    "The path is shown in Fig. 13(a). We chose different threshold values for keyframe "
    "extraction for comparison of the associated results.\"";
constexpr const char* kSourceResult =
    "\"It can be seen that some sudden changes occurred during the motion, but the path leads to "
    "the original location in the end.\"";
constexpr const char* kSourceFrameToFrame =
    "\"If the consecutive frames are processed sequentially, it is generally not possible to "
    "compensate the errors introduced in the frame-by-frame basis.\"";
constexpr const char* kSourceFigure =
    "Fig. 13 plots paths only: (a) the motion path, (b)-(e) the estimates at thresholds 30, 50, "
    "75, 100 (axes of (a): x -3500..500, z -2000..3000, units not stated). No return error, no "
    "path length, no frame-to-frame path, no timing.";

struct BenchOptions {
  double straight_m = kStraightM;
  double rate_hz = kForwardCameraHz;
  double speed_mps = behaviors::CutPlanOptions{}.travel_speed_mps;
};

/// The closed loop, robot origin O in the plant frame, by arc length: a straight along +x from
/// the start, a right U-turn, the straight back along -x, a right U-turn to the start.
class StadiumLoop {
 public:
  StadiumLoop(const core::PlantLayout& layout, double straight_m, double radius_m)
      : straight_m_(straight_m),
        radius_m_(radius_m),
        centre_y_m_(0.5 * (layout.fence_y_m + layout.robot_lane_y_m - kWallFromLaneM)) {}

  [[nodiscard]] double lengthM() const {
    return 2.0 * straight_m_ + 2.0 * std::numbers::pi * radius_m_;
  }

  [[nodiscard]] core::Pose2 poseAt(double s_m) const {
    const double turn_m = std::numbers::pi * radius_m_;
    const double x0 = kStartXm;
    if (s_m <= straight_m_) return {x0 + s_m, centre_y_m_ + radius_m_, 0.0};
    if (s_m <= straight_m_ + turn_m) {
      const double a = (s_m - straight_m_) / radius_m_;
      return {x0 + straight_m_ + radius_m_ * std::sin(a), centre_y_m_ + radius_m_ * std::cos(a),
              core::wrapAngleRad(-a)};
    }
    if (s_m <= 2.0 * straight_m_ + turn_m) {
      const double u = s_m - straight_m_ - turn_m;
      return {x0 + straight_m_ - u, centre_y_m_ - radius_m_, std::numbers::pi};
    }
    const double a = std::min(s_m - 2.0 * straight_m_ - turn_m, turn_m) / radius_m_;
    return {x0 - radius_m_ * std::sin(a), centre_y_m_ - radius_m_ * std::cos(a),
            core::wrapAngleRad(-std::numbers::pi - a)};
  }

  [[nodiscard]] const char* shape() const { return straight_m_ > 0.0 ? "stadium" : "circle"; }

 private:
  double straight_m_;
  double radius_m_;
  double centre_y_m_;
};

struct Frame {
  core::Pose2 truth;
  localization::RgbdImages images;
};

/// The camera in the plant frame for the robot at `pose`, as the renderer places it.
Eigen::Isometry3d worldFromCamera(const core::Pose2& pose, const sim::RgbdMount& mount) {
  Eigen::Isometry3d world_from_robot = Eigen::Isometry3d::Identity();
  world_from_robot.linear() =
      Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_robot.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  return world_from_robot * mount.robotFromCamera();
}

/// Step 1. The loop's frames, 0..n with the last at the start again, grey and depth kept.
std::vector<Frame> renderLoop(const sim::RgbdRenderer& renderer, const StadiumLoop& loop,
                              int intervals) {
  sim::RgbdRenderOptions render_options;
  render_options.seed = kRenderSeed;
  const double ds_m = loop.lengthM() / intervals;
  std::vector<Frame> frames;
  frames.reserve(static_cast<std::size_t>(intervals) + 1);
  for (int k = 0; k <= intervals; ++k) {
    Frame f;
    f.truth = loop.poseAt(ds_m * k);
    f.images = renderer.render(f.truth, static_cast<std::uint64_t>(k), render_options);
    f.images.rgb.clear();  // the odometry reads grey and depth only
    f.images.rgb.shrink_to_fit();
    frames.push_back(std::move(f));
  }
  return frames;
}

struct RunResult {
  int threshold = 0;
  double return_error_mm = 0.0;
  double return_error_deg = 0.0;
  double worst_on_the_way_mm = 0.0;  ///< position against the truth, any frame
  int keyframes = 0;                 ///< references taken, the first frame included
  int failed_frames = 0;
  double ms_per_frame_mean = 0.0;  ///< track(), the first frame (no motion) excluded
  double ms_per_frame_max = 0.0;
};

/// Step 2. One odometry over the frames; the error of its loop against the truth's.
RunResult runOdometry(const std::vector<Frame>& frames, const sim::RgbdRenderer& renderer,
                      int threshold) {
  // As the onboard camera worker sets it up for this camera (onboard/src/camera_worker.cpp).
  localization::RgbdOdometryOptions options;
  options.max_features = 600;
  options.icp_stride_px = 2;
  options.vertical_axis_camera = renderer.mount().upInCamera();
  options.keyframe_min_inliers = threshold;
  localization::RgbdOdometry odometry(renderer.camera(), options);

  const Eigen::Isometry3d first_world_from_camera =
      worldFromCamera(frames.front().truth, renderer.mount());
  RunResult r;
  r.threshold = threshold;
  Eigen::Isometry3d first_estimate = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_estimate = Eigen::Isometry3d::Identity();
  double total_ms = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto start = Clock::now();
    const localization::OdometryStep step =
        odometry.track(frames[i].images.grayView(), frames[i].images.depthView());
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (i > 0) {
      total_ms += ms;
      r.ms_per_frame_max = std::max(r.ms_per_frame_max, ms);
      r.failed_frames += step.ok ? 0 : 1;
    }
    r.keyframes += step.new_keyframe ? 1 : 0;
    if (i == 0) first_estimate = step.world_from_camera;
    last_estimate = step.world_from_camera;
    // The truth in the odometry's world (the first camera frame).
    const Eigen::Isometry3d truth_motion =
        first_world_from_camera.inverse() * worldFromCamera(frames[i].truth, renderer.mount());
    const Eigen::Isometry3d estimate_motion = first_estimate.inverse() * step.world_from_camera;
    r.worst_on_the_way_mm =
        std::max(r.worst_on_the_way_mm,
                 (estimate_motion.translation() - truth_motion.translation()).norm() * 1e3);
  }
  if (frames.size() > 1) total_ms /= static_cast<double>(frames.size() - 1);
  r.ms_per_frame_mean = total_ms;
  // The return: the last pose against the first, as measured and as driven (identity for the
  // closed loop, up to rounding), and the one against the other.
  const Eigen::Isometry3d measured_return = first_estimate.inverse() * last_estimate;
  const Eigen::Isometry3d true_return =
      first_world_from_camera.inverse() * worldFromCamera(frames.back().truth, renderer.mount());
  const Eigen::Isometry3d error = true_return.inverse() * measured_return;
  r.return_error_mm = error.translation().norm() * 1e3;
  const Eigen::Matrix3d error_rotation = error.rotation();
  r.return_error_deg = core::radToDeg(Eigen::AngleAxisd(error_rotation).angle());
  return r;
}

/// The camera's and the body's closest approach to the fence or the wall over the loop, metres.
struct Clearance {
  double camera_m = std::numeric_limits<double>::infinity();
  double body_m = std::numeric_limits<double>::infinity();
};
Clearance clearance(const std::vector<Frame>& frames, const core::PlantLayout& layout,
                    const sim::RgbdMount& mount) {
  const double wall_y_m = layout.robot_lane_y_m - kWallFromLaneM;
  const auto gap = [&](double y_m) { return std::min(layout.fence_y_m - y_m, y_m - wall_y_m); };
  Clearance c;
  for (const Frame& f : frames) {
    c.camera_m = std::min(c.camera_m, gap(worldFromCamera(f.truth, mount).translation().y()));
    for (const double along : {-0.5, 0.5}) {
      for (const double across : {-0.5, 0.5}) {
        const Eigen::Vector2d corner =
            f.truth.transformPoint({along * layout.robot_length_m, across * layout.robot_width_m});
        c.body_m = std::min(c.body_m, gap(corner.y()));
      }
    }
  }
  return c;
}

/// For the JSON lines: `decimals` places, the nearest double to that decimal.
double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

void printUsage(std::FILE* to) {
  std::fprintf(
      to,
      "usage: vo_loop_bench [--quick] [--straight-m L] [--rate-hz F] [--speed-mps V]\n"
      "  A closed loop in the lane in front of the simulated forward RGB-D camera (out along\n"
      "  the fence L m (default %.1f), a U-turn of %.1f m radius, back, a U-turn to the start;\n"
      "  L = 0: a circle, the source's shape), rendered at F frames/s (default %.0f) at V m/s\n"
      "  (default %.2f); RGB-D odometry frame to frame and with keyframe thresholds 30, 50, 75,\n"
      "  100 on the same frames: the return-to-start error beside the source's Fig. 13.\n"
      "  --quick: the circle at half the frame rate.\n"
      "  Example: build/default/bin/vo_loop_bench --straight-m 3 --rate-hz 10\n",
      kStraightM, kTurnRadiusM, kForwardCameraHz, behaviors::CutPlanOptions{}.travel_speed_mps);
}

std::string cell(double v, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

void printTable(const std::vector<RunResult>& runs, double path_m) {
  std::printf(
      "\n| run | keyframe threshold | return error (mm) | return error (deg) | path (m) | "
      "error %% of path | keyframes | failed frames | ms per frame (mean / max) | worst on the "
      "way (mm) | source, Fig. 13 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const RunResult& r : runs) {
    const bool frame_to_frame = r.threshold == 0;
    std::printf("| ours, %s | %s | %s | %s | %s | %s | %d | %d | %s / %s | %s | %s |\n",
                frame_to_frame ? "frame to frame" : "keyframes",
                frame_to_frame ? "0 (frame to frame)" : std::to_string(r.threshold).c_str(),
                cell(r.return_error_mm, "%.1f").c_str(), cell(r.return_error_deg, "%.2f").c_str(),
                cell(path_m, "%.2f").c_str(),
                cell(100.0 * r.return_error_mm / (path_m * 1e3), "%.2f").c_str(), r.keyframes,
                r.failed_frames, cell(r.ms_per_frame_mean, "%.1f").c_str(),
                cell(r.ms_per_frame_max, "%.1f").c_str(),
                cell(r.worst_on_the_way_mm, "%.1f").c_str(),
                frame_to_frame ? "not reported (no frame-to-frame path shown)"
                               : "not reported (path plotted only)");
  }
  std::printf(
      "| source, Fig. 13(b)-(e) | 30, 50, 75, 100 | not reported | not reported | not reported "
      "(a circle; plot axes x -3500..500, z -2000..3000, units not stated) | not reported | "
      "not reported | not reported | not reported | not reported | \"the path leads to the "
      "original location in the end\" |\n\n");
  std::printf("Source, section IV.B: %s\n  %s\n  %s\n%s\n\n", kSourceLoop, kSourceResult,
              kSourceFrameToFrame, kSourceFigure);
}

int run(const BenchOptions& o, bool quick) {
  cv::setNumThreads(1);  // every run on one thread, as rgbd_odometry_bench
  const core::PlantLayout layout = core::defaultPlantLayout();
  const sim::RgbdMount mount;
  const sim::RgbdRenderer renderer(sim::RgbdRenderer::defaultCamera(), layout, mount);
  const StadiumLoop loop(layout, o.straight_m, kTurnRadiusM);
  const double path_m = loop.lengthM();
  const int intervals =
      std::max(8, static_cast<int>(std::lround(path_m / (o.speed_mps / o.rate_hz))));
  const double speed_mps = path_m / intervals * o.rate_hz;  // what the rounding leaves

  const auto render_start = Clock::now();
  const std::vector<Frame> frames = renderLoop(renderer, loop, intervals);
  const double render_s = std::chrono::duration<double>(Clock::now() - render_start).count();
  const Clearance clear = clearance(frames, layout, mount);
  std::printf(
      "vo_loop: %s loop of %.2f m (straights %.2f m, U-turns of %.2f m radius) from x = %.1f m, "
      "%zu frames of %dx%d at %.1f Hz, %.3f m/s; camera at least %.2f m and body %.2f m from "
      "the fence and the wall; rendered in %.1f s%s\n",
      loop.shape(), path_m, o.straight_m, kTurnRadiusM, kStartXm, frames.size(),
      renderer.camera().width_px, renderer.camera().height_px, o.rate_hz, speed_mps, clear.camera_m,
      clear.body_m, render_s, quick ? " (--quick)" : "");
  std::fflush(stdout);

  std::vector<RunResult> runs;
  for (const int threshold : kThresholds) {
    runs.push_back(runOdometry(frames, renderer, threshold));
    const RunResult& r = runs.back();
    std::fprintf(stderr, "threshold %d: return %.1f mm %.2f deg, %d keyframes, %d failed\n",
                 threshold, r.return_error_mm, r.return_error_deg, r.keyframes, r.failed_frames);
  }
  printTable(runs, path_m);

  for (const RunResult& r : runs) {
    const Json line{
        {"bench", "vo_loop"},
        {"keyframe_min_inliers", r.threshold},
        {"return_error_mm", rounded(r.return_error_mm, 2)},
        {"return_error_deg", rounded(r.return_error_deg, 3)},
        {"mode", r.threshold == 0 ? "frame_to_frame" : "keyframes"},
        {"path_m", rounded(path_m, 3)},
        {"return_error_pct_of_path", rounded(100.0 * r.return_error_mm / (path_m * 1e3), 3)},
        {"keyframes", r.keyframes},
        {"failed_frames", r.failed_frames},
        {"frames", frames.size()},
        {"ms_per_frame_mean", rounded(r.ms_per_frame_mean, 2)},
        {"ms_per_frame_max", rounded(r.ms_per_frame_max, 2)},
        {"worst_on_the_way_mm", rounded(r.worst_on_the_way_mm, 2)},
        {"source_return_error", "not reported"}};
    std::printf("%s\n", line.dump().c_str());
  }
  const Json source{{"bench", "vo_loop_source"},
                    {"figure", "13"},
                    {"loop", "circle, back to the start"},
                    {"thresholds", {30, 50, 75, 100}},
                    {"return_error_mm", nullptr},
                    {"frame_to_frame_return_error_mm", nullptr},
                    {"note", "not reported: the figure plots the paths only"}};
  std::printf("%s\n", source.dump().c_str());

  const RunResult* best = &runs.front();
  const RunResult* best_keyframes = nullptr;
  for (const RunResult& r : runs) {
    if (r.return_error_mm < best->return_error_mm) best = &r;
    if (r.threshold > 0 &&
        (best_keyframes == nullptr || r.return_error_mm < best_keyframes->return_error_mm)) {
      best_keyframes = &r;
    }
  }
  const RunResult& frame_to_frame = runs.front();
  const Json summary{{"bench", "vo_loop_summary"},
                     {"best_threshold", best->threshold},
                     {"frame_to_frame_return_error_mm", rounded(frame_to_frame.return_error_mm, 2)},
                     {"best_return_error_mm", rounded(best->return_error_mm, 2)},
                     {"best_keyframe_threshold", best_keyframes->threshold},
                     {"best_keyframe_return_error_mm", rounded(best_keyframes->return_error_mm, 2)},
                     {"keyframes_beat_frame_to_frame",
                      best_keyframes->return_error_mm < frame_to_frame.return_error_mm},
                     {"loop", loop.shape()},
                     {"path_m", rounded(path_m, 3)},
                     {"frames", frames.size()},
                     {"rate_hz", o.rate_hz},
                     {"speed_mps", rounded(speed_mps, 4)},
                     {"quick", quick},
                     {"source_return_error", "not reported"}};
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions options;
  bool quick = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        printUsage(stdout);
        return 0;
      }
      if (a == "--quick") {
        quick = true;
        options.straight_m = 0.0;
        options.rate_hz = 0.5 * kForwardCameraHz;
      } else if (a == "--straight-m" && i + 1 < argc) {
        options.straight_m = std::stod(argv[++i]);
      } else if (a == "--rate-hz" && i + 1 < argc) {
        options.rate_hz = std::stod(argv[++i]);
      } else if (a == "--speed-mps" && i + 1 < argc) {
        options.speed_mps = std::stod(argv[++i]);
      } else {
        printUsage(stderr);
        return 2;
      }
    }
    if (!(options.straight_m >= 0.0 && options.straight_m <= 20.0) ||
        !(options.rate_hz > 0.0 && options.rate_hz <= 100.0) ||
        !(options.speed_mps > 0.0 && options.speed_mps <= 2.0)) {
      throw std::invalid_argument(
          "--straight-m must be in [0, 20], --rate-hz in (0, 100], --speed-mps in (0, 2]");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vo_loop_bench: %s\n", e.what());
    printUsage(stderr);
    return 2;
  }
  try {
    return run(options, quick);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vo_loop_bench: %s\n", e.what());
    return 1;
  }
}
