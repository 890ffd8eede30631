// Figure 12 of 001_ebc308bbc40e22a7.txt beside ours: the robot drives a U-shaped path under
// circle4x4 markers on a white ceiling. At every sample of the path the simulator renders the
// upward camera's frame at the true pose, the circle detector reads it, and two methods give
// the pose: the source's pixel-size method (Eqs. 1-3, one pose per mapped marker in view,
// averaged as its section IV-A says) and our joint least-squares solve over every corner and
// disc of every marker in view. Errors are against the pose the frame was rendered at.
//
//   circle_path_bench [--step-m S] [--quick] [--csv FILE]
//
// The paper plots the estimated path of Fig. 12 and states no path size, marker height or
// error figure, so the path and the ceiling here are ours (the constants below) and the paper's
// rows read "not reported". Prints markdown tables, then one JSON line per method
// ("bench":"circle_path") and a summary ("bench":"circle_path_summary").
#include "apscr/core/pose2.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "bench_stats.hpp"
#include "ir_fixtures.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace apscr;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;  // keys in the order written (the test's regex relies on it)

// The path. Fig. 12 has no scale in the paper's text; these are ours.
constexpr double kLegLengthM = 4.0;   // each of the two parallel legs
constexpr double kTurnRadiusM = 1.0;  // the half circle joining them; the legs are 2 R apart
constexpr double kDefaultStepM = 0.05;
constexpr double kQuickStepM = 0.25;

// The ceiling: the circle tests' scene (circle_localization_test.cpp), markers on a grid that
// reaches kGridMarginM beyond the path's box on every side, so the whole view is over markers.
constexpr double kCameraZM = 1.2;  // optical centre above the robot origin
constexpr double kMarkerZM = 5.5;  // marker plane above the floor
constexpr double kMarkerSideM = 0.30;
constexpr double kGridPitchM = 1.5;
constexpr double kGridMarginM = 2.0;
constexpr int kMinIdDistance = 4;    // bits between any two mapped IDs (no weak flip joins two)
constexpr std::uint64_t kSeed = 22;  // render noise; frame k uses kSeed * 100003 + k

constexpr std::size_t kSegments = 3;
constexpr std::array<const char*, kSegments> kSegmentNames{"first leg", "turn", "second leg"};
constexpr std::array<const char*, kSegments> kSegmentKeys{"first_leg", "turn", "second_leg"};

constexpr const char* kNotReported = "not reported";

double turnLengthM() { return std::numbers::pi * kTurnRadiusM; }
double pathLengthM() { return 2.0 * kLegLengthM + turnLengthM(); }
double segmentLengthM(std::size_t segment) { return segment == 1 ? turnLengthM() : kLegLengthM; }

struct PathSample {
  double s_m = 0.0;  ///< arc length from the start
  core::Pose2 pose;  ///< the true pose, heading along the path
  std::size_t segment = 0;
};

// The U: the first leg from (0, 0) along +x, a counter-clockwise half circle about
// (kLegLengthM, kTurnRadiusM), the second leg back along y = 2 kTurnRadiusM.
PathSample pathAt(double s_m) {
  if (s_m <= kLegLengthM) return {s_m, {s_m, 0.0, 0.0}, 0};
  if (s_m <= kLegLengthM + turnLengthM()) {
    const double theta = -0.5 * std::numbers::pi + (s_m - kLegLengthM) / kTurnRadiusM;
    return {s_m,
            {kLegLengthM + kTurnRadiusM * std::cos(theta),
             kTurnRadiusM + kTurnRadiusM * std::sin(theta),
             core::wrapAngleRad(theta + 0.5 * std::numbers::pi)},
            1};
  }
  const double along_m = s_m - kLegLengthM - turnLengthM();
  return {s_m, {kLegLengthM - along_m, 2.0 * kTurnRadiusM, std::numbers::pi}, 2};
}

// Distinct circle4x4 IDs at least kMinIdDistance bits apart, drawn in a fixed order.
std::vector<int> spreadIds(std::size_t count) {
  std::vector<int> ids;
  for (int k = 0; k < 4096 && ids.size() < count; ++k) {
    const int id = (k * 1031 + 77) % 4096;  // 1031 is odd: a permutation of 0..4095
    const bool far = std::all_of(ids.begin(), ids.end(), [id](int other) {
      return std::popcount(static_cast<unsigned>(id ^ other)) >= kMinIdDistance;
    });
    if (far) ids.push_back(id);
  }
  if (ids.size() < count) throw std::runtime_error("not enough circle4x4 IDs for the grid");
  return ids;
}

struct Ceiling {
  localization::LandmarkMap map;
  int columns = 0;
  int rows = 0;
};

Ceiling ceilingOverPath() {
  const double x_min = -kGridMarginM;
  const double x_max = kLegLengthM + kTurnRadiusM + kGridMarginM;
  const double y_min = -kGridMarginM;
  const double y_max = 2.0 * kTurnRadiusM + kGridMarginM;
  Ceiling c;
  c.columns = static_cast<int>(std::floor((x_max - x_min) / kGridPitchM + 1e-9)) + 1;
  c.rows = static_cast<int>(std::floor((y_max - y_min) / kGridPitchM + 1e-9)) + 1;
  const std::vector<int> ids = spreadIds(static_cast<std::size_t>(c.columns * c.rows));
  std::vector<localization::MapLandmark> landmarks;
  for (int j = 0; j < c.rows; ++j) {
    for (int i = 0; i < c.columns; ++i) {
      const int index = j * c.columns + i;
      localization::MapLandmark l;
      l.id = ids[static_cast<std::size_t>(index)];
      l.family = localization::LandmarkFamily::Circle4x4;
      l.centre_w = {x_min + kGridPitchM * static_cast<double>(i),
                    y_min + kGridPitchM * static_cast<double>(j), kMarkerZM};
      l.yaw_rad = core::degToRad(static_cast<double>((37 * index) % 360));  // every orientation
      l.size_m = kMarkerSideM;
      landmarks.push_back(l);
    }
  }
  c.map = localization::LandmarkMap(std::move(landmarks));
  return c;
}

// The source's method for one frame: Eqs. 1-3 on each mapped marker, positions averaged and
// headings averaged as angles. nullopt when no mapped marker was read.
std::optional<core::Pose2> sourcePose(const localization::CircleDetectorResult& detections,
                                      const localization::LandmarkMap& map,
                                      const localization::CameraModel& camera, int& markers_used) {
  markers_used = 0;
  double sum_x = 0.0, sum_y = 0.0, sum_sin = 0.0, sum_cos = 0.0;
  for (const auto& marker : detections.markers) {
    const localization::MapLandmark* l =
        map.find(localization::LandmarkFamily::Circle4x4, marker.id);
    if (l == nullptr) continue;
    const core::Pose2 p = localization::pixelSizePose(marker, *l, camera);
    sum_x += p.x_m;
    sum_y += p.y_m;
    sum_sin += std::sin(p.yaw_rad);
    sum_cos += std::cos(p.yaw_rad);
    ++markers_used;
  }
  if (markers_used == 0) return std::nullopt;
  const double n = static_cast<double>(markers_used);
  return core::Pose2{sum_x / n, sum_y / n, std::atan2(sum_sin, sum_cos)};
}

using bench::quantile;

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// One method's errors along the path.
struct Tally {
  Tally(const char* key_in, const char* label_in) : key(key_in), label(label_in) {}
  const char* key;
  const char* label;
  int frames = 0;
  int no_pose = 0;
  std::vector<double> position_m;
  std::vector<double> heading_deg;
  std::array<double, kSegments> segment_max_m{};
  std::array<int, kSegments> segment_poses{};

  // Scores one frame; returns the position error, metres, when there is a pose.
  std::optional<double> add(const std::optional<core::Pose2>& estimate, const PathSample& truth) {
    ++frames;
    if (!estimate) {
      ++no_pose;
      return std::nullopt;
    }
    const double e_m = std::hypot(estimate->x_m - truth.pose.x_m, estimate->y_m - truth.pose.y_m);
    position_m.push_back(e_m);
    heading_deg.push_back(
        std::abs(core::radToDeg(core::wrapAngleRad(estimate->yaw_rad - truth.pose.yaw_rad))));
    segment_max_m[truth.segment] = std::max(segment_max_m[truth.segment], e_m);
    ++segment_poses[truth.segment];
    return e_m;
  }
  [[nodiscard]] bool any() const { return !position_m.empty(); }
  [[nodiscard]] double maxM() const { return quantile(position_m, 1.0); }
};

std::string number(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

void printMethodRow(const Tally& t) {
  const auto mm = [&t](double q) {
    return t.any() ? number(1e3 * quantile(t.position_m, q), 2) : std::string("-");
  };
  std::printf("| %s | %d | %d | %s | %s | %s | %s | %s |\n", t.label, t.frames, t.no_pose,
              t.any() ? number(1e3 * mean(t.position_m), 2).c_str() : "-", mm(0.95).c_str(),
              mm(1.0).c_str(), t.any() ? number(mean(t.heading_deg), 3).c_str() : "-",
              t.any() ? number(quantile(t.heading_deg, 1.0), 3).c_str() : "-");
}

Json methodJson(const Tally& t, double step_m) {
  const auto or_null = [&t](double value) { return t.any() ? Json(value) : Json(nullptr); };
  Json segments = Json::object();
  for (std::size_t k = 0; k < kSegments; ++k) {
    segments[kSegmentKeys[k]] =
        t.segment_poses[k] > 0 ? Json(1e3 * t.segment_max_m[k]) : Json(nullptr);
  }
  return Json{
      {"bench", "circle_path"},
      {"method", t.key},
      {"step_m", step_m},
      {"frames", t.frames},
      {"no_pose", t.no_pose},
      {"position_mm",
       {{"mean", or_null(1e3 * mean(t.position_m))},
        {"p95", or_null(1e3 * quantile(t.position_m, 0.95))},
        {"max", or_null(1e3 * t.maxM())}}},
      {"heading_deg",
       {{"mean", or_null(mean(t.heading_deg))}, {"max", or_null(quantile(t.heading_deg, 1.0))}}},
      {"segment_max_position_mm", segments}};
}

void printUsage(std::FILE* to) {
  std::fprintf(to,
               "usage: circle_path_bench [--step-m S] [--quick] [--csv FILE]\n"
               "  the robot drives a U-shaped path under circle4x4 markers (Fig. 12 of\n"
               "  001_ebc308bbc40e22a7.txt); at every S metres of the path (default %.2f, --quick\n"
               "  %.2f) the ceiling frame is rendered and read, and the source's pixel-size\n"
               "  method (Eqs. 1-3, mean over the markers in view) and the apscr joint solve\n"
               "  are scored against the true pose. --csv writes the error along the path.\n"
               "  Example:\n"
               "  build/ci/bin/circle_path_bench --step-m 0.05 --csv /tmp/circle_path.csv\n",
               kDefaultStepM, kQuickStepM);
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<double> step_arg;
  bool quick = false;
  std::string csv_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      printUsage(stdout);
      return 0;
    }
    if (a == "--quick") {
      quick = true;
    } else if (a == "--step-m" && i + 1 < argc) {
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !std::isfinite(v) || v < 0.001 || v > pathLengthM()) {
        std::fprintf(stderr, "circle_path_bench: --step-m wants metres in [0.001, %.2f], got %s\n",
                     pathLengthM(), argv[i]);
        return 2;
      }
      step_arg = v;
    } else if (a == "--csv" && i + 1 < argc) {
      csv_path = argv[++i];
    } else {
      printUsage(stderr);
      return 2;
    }
  }
  const double step_m = step_arg ? *step_arg : (quick ? kQuickStepM : kDefaultStepM);

  const localization::CameraModel camera = test::testCamera(1.0);
  const Ceiling ceiling = ceilingOverPath();
  const sim::IrCameraRenderer renderer(camera, ceiling.map);
  localization::CircleMarkerDetector detector(camera);
  localization::CircleDetectorResult detections;
  localization::PoseSolverOptions solver;
  solver.camera_z_m = kCameraZM;
  const localization::Attitude level{};

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) {
      std::fprintf(stderr, "circle_path_bench: cannot write %s\n", csv_path.c_str());
      return 1;
    }
    csv << "s_m,x_m,y_m,source_err_m,ours_err_m\n";
  }

  Tally source{"source_pixel_size", "source's pixel-size method (Eqs. 1-3, mean over markers)"};
  Tally ours{"apscr_joint_solve", "apscr joint solve"};
  std::array<int, kSegments> segment_frames{};
  std::vector<double> markers_per_frame;
  const int frames = static_cast<int>(std::floor(pathLengthM() / step_m + 1e-9)) + 1;
  const auto start = Clock::now();
  for (int k = 0; k < frames; ++k) {
    const PathSample truth = pathAt(step_m * static_cast<double>(k));
    ++segment_frames[truth.segment];
    sim::IrRenderOptions render = sim::standardCeilingRenderOptions();
    render.seed = kSeed * 100003u + static_cast<std::uint64_t>(k);
    // Step 1. The frame the upward camera takes at the true pose, level floor.
    const cv::Mat image = renderer.render(truth.pose, level, kCameraZM, render);
    // Step 2. The circle detector.
    detector.detect(sim::grayView(image), detections);
    // Step 3. The source's method: each mapped marker on its own, averaged.
    int markers_used = 0;
    const std::optional<core::Pose2> source_pose =
        sourcePose(detections, ceiling.map, camera, markers_used);
    markers_per_frame.push_back(static_cast<double>(markers_used));
    // Step 4. Ours: every corner and disc of every marker, solved jointly.
    const localization::LocalizationResult result = localization::localizeLandmarks(
        localization::observationsOf(detections), ceiling.map, camera, level, solver);
    const std::optional<core::Pose2> ours_pose =
        result.ok ? std::optional<core::Pose2>(result.pose.pose) : std::nullopt;
    // Step 5. Scores against the truth.
    const std::optional<double> source_err = source.add(source_pose, truth);
    const std::optional<double> ours_err = ours.add(ours_pose, truth);
    if (csv.is_open()) {
      csv << number(truth.s_m, 3) << ',' << number(truth.pose.x_m, 4) << ','
          << number(truth.pose.y_m, 4) << ',' << (source_err ? number(*source_err, 5) : "") << ','
          << (ours_err ? number(*ours_err, 5) : "") << '\n';
    }
  }
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();

  std::printf(
      "## circle_path: Fig. 12 of 001_ebc308bbc40e22a7.txt (U-shaped path, circle markers)\n\n"
      "Path (ours; the paper gives no size): two legs of %.2f m, %.2f m apart, joined by a half "
      "circle of radius %.2f m, %.2f m in all, a frame every %.3f m (%d frames), heading along "
      "the path.\n"
      "Ceiling (ours; the paper gives no height): %d circle4x4 markers of side %.2f m on a %.2f m "
      "grid (%d x %d) at %.2f m, the camera %.2f m above the floor (%.2f m below the markers), "
      "%dx%d, level floor. Mapped markers read per frame: mean %.2f, min %.0f, max %.0f. "
      "Run time %.1f s.\n\n",
      kLegLengthM, 2.0 * kTurnRadiusM, kTurnRadiusM, pathLengthM(), step_m, frames,
      ceiling.columns * ceiling.rows, kMarkerSideM, kGridPitchM, ceiling.columns, ceiling.rows,
      kMarkerZM, kCameraZM, kMarkerZM - kCameraZM, camera.width_px, camera.height_px,
      mean(markers_per_frame), quantile(markers_per_frame, 0.0), quantile(markers_per_frame, 1.0),
      elapsed_s);
  std::printf(
      "| method | frames | no pose | position mean (mm) | position p95 (mm) | position max (mm) "
      "| heading mean (deg) | heading max (deg) |\n"
      "|---|---|---|---|---|---|---|---|\n");
  printMethodRow(source);
  printMethodRow(ours);
  std::printf(
      "| source's reported figure (Fig. 12, path plot only) | %s | %s | %s | %s | %s | %s "
      "| %s |\n\n",
      kNotReported, kNotReported, kNotReported, kNotReported, kNotReported, kNotReported,
      kNotReported);
  std::printf(
      "| segment | length (m) | frames | source's method max (mm) | apscr joint solve max (mm) "
      "| source's reported (Fig. 12) |\n"
      "|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < kSegments; ++k) {
    std::printf(
        "| %s | %.2f | %d | %s | %s | %s |\n", kSegmentNames[k], segmentLengthM(k),
        segment_frames[k],
        source.segment_poses[k] > 0 ? number(1e3 * source.segment_max_m[k], 2).c_str() : "-",
        ours.segment_poses[k] > 0 ? number(1e3 * ours.segment_max_m[k], 2).c_str() : "-",
        kNotReported);
  }
  std::printf("\n");

  std::printf("%s\n", methodJson(source, step_m).dump().c_str());
  std::printf("%s\n", methodJson(ours, step_m).dump().c_str());
  const bool ratio_defined = source.any() && ours.any() && ours.maxM() > 0.0;
  const Json summary{{"bench", "circle_path_summary"},
                     {"ratio_max_error_source_over_ours",
                      ratio_defined ? Json(source.maxM() / ours.maxM()) : Json(nullptr)},
                     {"step_m", step_m},
                     {"frames", frames},
                     {"source_no_pose", source.no_pose},
                     {"ours_no_pose", ours.no_pose},
                     {"markers_per_frame_mean", mean(markers_per_frame)},
                     {"paper_figure_12", kNotReported},
                     {"elapsed_s", elapsed_s}};
  std::printf("%s\n", summary.dump().c_str());
  std::fflush(stdout);
  return ratio_defined ? 0 : 1;
}
