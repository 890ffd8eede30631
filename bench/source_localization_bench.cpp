// The source's localization result against ours, per condition (000_fc2c378f6c45abd1.txt,
// section 6, Figures 16-17: "In results of evaluation, the peak error is less than 3 cm").
// ir3x3 landmarks on a ceiling grid, the upward camera of the tests (1280 x 960, mild barrel
// distortion) rendered by the simulator at random robot poses under it; each frame detected
// once and solved twice: the source's method (the centre of gravity of the three position
// marks and the azimuth of B->A + B->C, corrected for the inclinometer's attitude, on the
// first landmark used) and ours (every mark of every landmark in view, least squares through
// the camera model). Conditions: the landmarks' height above the camera, the camera's tilt
// within the limit (given by the inclinometer), and lamps and glints on the ceiling.
//
//   source_localization_bench [--frames N] [--quick]
//
// Prints a markdown table and one JSON line per condition and method
// ("bench":"source_localization"), then a summary line.
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_ids.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "bench_stats.hpp"
#include "ir_fixtures.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace apscr;
constexpr double kCameraZ = 1.2;

struct Condition {
  std::string name;
  double height_m = 4.3;  ///< the landmarks above the camera
  double tilt_deg = 0.0;  ///< the base's roll and pitch, each up to this, random
  int lamps = 0;
  int glints = 0;
  /// The frames solved with a lens calibrated a little wrong (the source's Figure 16 is its
  /// camera calibration's error): focal lengths 0.3 % long, the centre 1.5 px off, k1 +0.005.
  bool calibration_error = false;
};

struct Errors {
  std::vector<double> position_m;
  std::vector<double> heading_deg;
  int no_pose = 0;
};

using bench::quantile;

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

// A grid of ir3x3 landmarks at `z`, spaced as a ceiling is laid out for that height (about two
// landmarks across the camera's view: 0.55 x the height above the camera), 9 x 5 of them, with
// IDs apart by the family's best distance and yaws in steps of 30 degrees.
localization::LandmarkMap ceiling(double z, double spacing_m) {
  const localization::IdSuggestion ids =
      localization::suggestIds(localization::LandmarkFamily::Ir3x3, 9 * 5);
  std::vector<localization::MapLandmark> marks;
  int k = 0;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 5; ++j, ++k) {
      marks.push_back(test::irLandmark(ids.ids.at(static_cast<std::size_t>(k)), spacing_m * i,
                                       spacing_m * j, z, core::degToRad(30.0 * (k % 12))));
    }
  }
  return localization::LandmarkMap(std::move(marks));
}

void add(Errors& e, const core::Pose2& estimate, const core::Pose2& truth) {
  e.position_m.push_back(std::hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m));
  e.heading_deg.push_back(
      std::abs(core::radToDeg(core::wrapAngleRad(estimate.yaw_rad - truth.yaw_rad))));
}

std::pair<Errors, Errors> run(const Condition& c, int frames) {
  const localization::CameraModel camera = test::testCamera();
  const double spacing = 0.55 * c.height_m;
  const sim::IrCameraRenderer renderer(camera, ceiling(kCameraZ + c.height_m, spacing));
  localization::CameraModel believed = camera;
  if (c.calibration_error) {
    believed.fx *= 1.003;
    believed.fy *= 1.003;
    believed.cx += 1.5;
    believed.cy -= 1.5;
    believed.distortion[0] += 0.005;
  }
  localization::IrLandmarkDetector detector(believed);
  localization::PoseSolverOptions so;
  so.camera_z_m = kCameraZ;
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> x(spacing, 7.0 * spacing);  // inside the grid
  std::uniform_real_distribution<double> y(spacing, 3.0 * spacing);
  std::uniform_real_distribution<double> yaw(-3.14159, 3.14159);
  std::uniform_real_distribution<double> tilt(-c.tilt_deg, c.tilt_deg);
  Errors source;
  Errors ours;
  localization::IrDetectorResult detections;
  for (int f = 0; f < frames; ++f) {
    const core::Pose2 truth{x(rng), y(rng), yaw(rng)};
    const localization::Attitude attitude{core::degToRad(tilt(rng)), core::degToRad(tilt(rng))};
    sim::IrRenderOptions render = sim::standardIrRenderOptions();
    render.lamps = c.lamps;
    render.glints = c.glints;
    render.seed = static_cast<std::uint64_t>(f) + 1;
    const cv::Mat image = renderer.render(truth, attitude, kCameraZ, render);
    detector.detect(sim::grayView(image), detections);
    const localization::LocalizationResult r =
        localization::localizeIr(detections, renderer.map(), believed, attitude, so);
    if (!r.ok) {
      if (std::getenv("APSCR_BENCH_DEBUG") != nullptr) {
        std::fprintf(stderr, "frame %d: %zu seen: %s\n", f, detections.landmarks.size(),
                     r.error.c_str());
      }
      ++source.no_pose;
      ++ours.no_pose;
      continue;
    }
    add(source, r.centroid_azimuth, truth);
    add(ours, r.pose.pose, truth);
  }
  return {source, ours};
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 400;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      frames = 30;
    } else if (a == "--frames" && i + 1 < argc) {
      frames = std::max(1, std::stoi(argv[++i]));
    } else {
      std::fprintf(stderr,
                   "usage: source_localization_bench [--frames N] [--quick]\n"
                   "  e.g. source_localization_bench --frames 1000\n");
      return a == "--help" ? 0 : 2;
    }
  }
  const std::vector<Condition> conditions = {
      {"landmarks 2.5 m above the camera, level", 2.5, 0.0, 0, 0},
      {"landmarks 4.3 m above the camera, level", 4.3, 0.0, 0, 0},
      {"landmarks 6.0 m above the camera, level", 6.0, 0.0, 0, 0},
      {"4.3 m, the base tilted up to 1.5 deg (inclinometer)", 4.3, 1.5, 0, 0},
      {"4.3 m, the base tilted up to 3 deg (inclinometer)", 4.3, 3.0, 0, 0},
      {"4.3 m, level, 3 lamps and 3 glints on the ceiling", 4.3, 0.0, 3, 3},
      {"4.3 m, level, the lens calibrated a little wrong", 4.3, 0.0, 0, 0, true},
      {"6.0 m, tilted up to 3 deg, lamps and glints, the lens a little wrong", 6.0, 3.0, 3, 3,
       true},
  };
  struct Line {
    std::string condition;
    std::string method;
    Errors e;
  };
  std::vector<Line> lines;
  for (const Condition& c : conditions) {
    auto [source, ours] = run(c, frames);
    lines.push_back({c.name, "source: centroid and azimuth", std::move(source)});
    lines.push_back({c.name, "apscr: joint least squares", std::move(ours)});
    std::fprintf(stderr, "source_localization_bench: %s done\n", c.name.c_str());
  }
  std::printf(
      "| condition | method | frames solved | position RMS (mm) | position p95 (mm) | position "
      "peak (mm) | heading peak (deg) | source: peak under 30 mm |\n"
      "|---|---|---|---|---|---|---|---|\n");
  double worst_source = 0.0;
  double worst_ours = 0.0;
  for (const Line& l : lines) {
    const double peak = l.e.position_m.empty()
                            ? 0.0
                            : *std::max_element(l.e.position_m.begin(), l.e.position_m.end());
    const double heading = l.e.heading_deg.empty()
                               ? 0.0
                               : *std::max_element(l.e.heading_deg.begin(), l.e.heading_deg.end());
    double& worst = l.method.rfind("source", 0) == 0 ? worst_source : worst_ours;
    worst = std::max(worst, peak);
    std::printf("| %s | %s | %zu of %d | %.2f | %.2f | %.2f | %.3f | %s |\n", l.condition.c_str(),
                l.method.c_str(), l.e.position_m.size(), frames, rms(l.e.position_m) * 1000.0,
                quantile(l.e.position_m, 0.95) * 1000.0, peak * 1000.0, heading,
                peak < 0.03 ? "under" : "over");
  }
  std::printf("\n");
  for (const Line& l : lines) {
    const double peak = l.e.position_m.empty()
                            ? 0.0
                            : *std::max_element(l.e.position_m.begin(), l.e.position_m.end());
    std::printf("%s\n", nlohmann::json{{"bench", "source_localization"},
                                       {"condition", l.condition},
                                       {"method", l.method},
                                       {"frames", frames},
                                       {"solved", l.e.position_m.size()},
                                       {"position_rms_m", rms(l.e.position_m)},
                                       {"position_p95_m", quantile(l.e.position_m, 0.95)},
                                       {"position_peak_m", peak}}
                            .dump()
                            .c_str());
  }
  std::printf("%s\n", nlohmann::json{{"bench", "source_localization_summary"},
                                     {"source_reported_peak_m", 0.03},
                                     {"worst_peak_source_method_m", worst_source},
                                     {"worst_peak_ours_m", worst_ours},
                                     {"ratio_ours_over_source_method",
                                      worst_source > 0.0 ? worst_ours / worst_source : 0.0}}
                          .dump()
                          .c_str());
  return 0;
}
