#pragma once
// Stress frames for landmark integrity (issue: never a misread ID, never a phantom landmark),
// shared by the test (landmark_integrity_test) and the bench (landmark_integrity_bench): the
// simulator's ceiling renderer with streaks and glints crossing the landmarks (dark cables on
// the white ceiling), lamps, small distractor discs, landmarks anywhere in the image (cut by
// every edge), a second landmark close by, blur, noise and tilt to the solver's limit. Every
// landmark the detector reports is matched against where the renderer put the landmarks.
// APSCR_STRESS_DUMP=DIR writes each frame with a wrong ID, a phantom, a missed landmark or a
// position mark more than 2 px off there as a PNG, for a person to look at.
#include "apscr/core/resources.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"

#include <unistd.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace apscr::test {

struct IntegrityTally {
  int frames = 0;
  int in_view = 0;   ///< true landmarks whose centre is in the image
  int reported = 0;  ///< landmarks the detector reported (decoded with certainty)
  int wrong_id = 0;  ///< reported at a landmark, under another ID the image does not show
  /// Reported under another ID that the image shows: a distractor hides a disc or adds one
  /// (the frame is closer to that ID's landmark than to the true one's). No detector can
  /// tell; a map whose IDs differ in at least 3 bits keeps it from becoming a fix when it is
  /// at most 2 flips from the truth (counted in shown_id_within_2_flips).
  int shown_id = 0;
  int shown_id_within_2_flips = 0;
  /// Of those, misread only in bits the detector marked weak: refused by the localizer even
  /// when the map holds the ID they read as.
  int shown_id_flips_weak = 0;
  /// Landmarks reported with their own ID but some bit weak: refused only where the map holds
  /// the ID that bit's flip gives (a map of IDs 3 bits apart never does).
  int correct_with_weak_bit = 0;
  int phantom = 0;                    ///< reported where no landmark is
  int rejected = 0;                   ///< candidates the detector refused as uncertain
  int clean_visible = 0;              ///< fully in view, no distractor on the plate
  int clean_detected = 0;             ///< of those, reported with the right ID
  double mark_error_median_px = 0.0;  ///< position marks (corners) of the clean ones
  double mark_error_max_px = 0.0;
  int marks_measured = 0;  ///< position marks (corners) of the clean landmarks reported
  int marks_over_1px = 0;  ///< of those, farther than 1 px from the truth
  int marks_over_2px = 0;
  std::map<std::string, int> rejected_by_reason;
  std::map<std::string, int> missed_by_reason;  ///< clean landmarks not reported: why
  std::vector<std::string> examples;            ///< the first wrong IDs and phantoms, for a person
};

/// The frames' landmark: one plate 6 m up, the camera 1.2 m above the floor.
inline constexpr double kStressCameraZ = 1.2;

inline IntegrityTally runIntegrityStress(bool circle, int frames, std::uint64_t seed,
                                         bool progress = false) {
  using localization::LandmarkFamily;
  using localization::MapLandmark;
  const localization::CameraModel camera =
      localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  sim::IrCameraRenderer renderer(camera, localization::LandmarkMap{});
  localization::IrLandmarkDetector ir(camera);
  localization::CircleMarkerDetector circles(camera);
  localization::IrDetectorResult ir_out;
  localization::CircleDetectorResult circle_out;
  std::mt19937_64 rng(seed * 7919 + (circle ? 1 : 0));
  const auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto integer = [&rng](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng);
  };
  const int max_id = circle ? 4095 : 511;
  const double size_m = circle ? 0.30 : 0.10;
  const double plate_m = circle ? 0.30 : 0.50;  // across the plate
  IntegrityTally t;
  std::vector<double> mark_errors;
  for (int k = 0; k < frames; ++k) {
    ++t.frames;
    MapLandmark a;
    a.family = circle ? LandmarkFamily::Circle4x4 : LandmarkFamily::Ir3x3;
    a.id = integer(0, max_id);
    a.centre_w = {0.0, 0.0, 6.0};
    a.yaw_rad = uniform(-std::numbers::pi, std::numbers::pi);
    a.size_m = size_m;
    std::vector<MapLandmark> truth{a};
    if (uniform(0.0, 1.0) < 0.25) {  // a second one close by, plates apart
      MapLandmark b = a;
      do {
        b.id = integer(0, max_id);
      } while (b.id == a.id);
      const double d = uniform(1.5, 2.2) * plate_m;
      const double dir = uniform(-std::numbers::pi, std::numbers::pi);
      b.centre_w += Eigen::Vector3d(d * std::cos(dir), d * std::sin(dir), 0.0);
      b.yaw_rad = uniform(-std::numbers::pi, std::numbers::pi);
      truth.push_back(b);
    }
    renderer.setMap(localization::LandmarkMap(truth));
    // The landmark anywhere in the image and beyond its edges; tilt within the solver's limit.
    const core::Pose2 pose{uniform(-3.4, 3.4), uniform(-2.7, 2.7),
                           uniform(-std::numbers::pi, std::numbers::pi)};
    const double limit = 4.5 * std::numbers::pi / 180.0;
    const localization::Attitude attitude{uniform(-limit, limit), uniform(-limit, limit)};
    sim::IrRenderOptions o =
        circle ? sim::standardCeilingRenderOptions() : sim::standardIrRenderOptions();
    o.distractors_off_plates = false;
    o.glints = integer(0, 6);
    o.lamps = integer(0, 3) == 0 ? 1 : 0;
    o.dots = integer(0, 4);
    o.blur_sigma_px = uniform(0.4, 1.5);
    o.noise_sigma = uniform(1.0, 6.0);
    o.seed = seed * 1'000'003 + static_cast<std::uint64_t>(k);
    const cv::Mat frame = renderer.render(pose, attitude, kStressCameraZ, o);
    // Which plates a distractor touches: the same frame without noise, with and without them.
    sim::IrRenderOptions quiet = o;
    quiet.noise_sigma = 0.0;
    const cv::Mat with = renderer.render(pose, attitude, kStressCameraZ, quiet);
    quiet.glints = quiet.lamps = quiet.dots = 0;
    const cv::Mat without = renderer.render(pose, attitude, kStressCameraZ, quiet);

    struct Truth {
      std::size_t index = 0;  // in truth
      cv::Rect box;
      int id = 0;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      double scale_px = 0.0;  // ir3x3: a leg (4 pitches); circle4x4: a side
      bool full = false;
      bool touched = false;
      std::array<Eigen::Vector2d, 4> marks{};  // ir3x3 B, C, A; circle4x4 the four corners
      bool matched = false;
    };
    std::vector<Truth> in_image;
    for (std::size_t li = 0; li < truth.size(); ++li) {
      const MapLandmark& l = truth[li];
      const auto centre = renderer.projectWorld(l.centre_w, pose, attitude, kStressCameraZ);
      if (!centre || centre->x() < 0 || centre->y() < 0 || centre->x() > camera.width_px - 1 ||
          centre->y() > camera.height_px - 1) {
        continue;
      }
      Truth tr;
      tr.index = li;
      tr.id = l.id;
      tr.centre = *centre;
      bool full = true;
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      const double lo = circle ? -0.4 : -0.6;
      const double hi = circle ? 4.4 : 4.6;
      for (const double u : {lo, 0.0, 2.0, 4.0, hi}) {
        for (const double v : {lo, 0.0, 2.0, 4.0, hi}) {
          const auto px = renderer.projectWorld(l.platePoint(u, v), pose, attitude, kStressCameraZ);
          if (!px) {
            full = false;
            continue;
          }
          x0 = std::min(x0, px->x());
          y0 = std::min(y0, px->y());
          x1 = std::max(x1, px->x());
          y1 = std::max(y1, px->y());
          // Fully in view: the whole plate, with a few pixels to spare.
          if (px->x() < 3 || px->y() < 3 || px->x() > camera.width_px - 4 ||
              px->y() > camera.height_px - 4) {
            full = false;
          }
        }
      }
      const auto corner = [&](double u, double v) {
        return *renderer.projectWorld(l.platePoint(u, v), pose, attitude, kStressCameraZ);
      };
      if (circle) {
        tr.marks = {corner(0, 0), corner(4, 0), corner(4, 4), corner(0, 4)};
        tr.scale_px = (tr.marks[1] - tr.marks[0]).norm();
      } else {
        tr.marks = {corner(0, 0), corner(4, 0), corner(0, 4), Eigen::Vector2d::Zero()};
        tr.scale_px = (tr.marks[1] - tr.marks[0]).norm();
      }
      tr.full = full;
      const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(x0) - 2, static_cast<int>(y0) - 2),
                                    cv::Point(static_cast<int>(x1) + 3, static_cast<int>(y1) + 3)) &
                           cv::Rect(0, 0, camera.width_px, camera.height_px);
      tr.box = box;
      if (box.area() > 0) {
        cv::Mat diff;
        cv::absdiff(with(box), without(box), diff);
        double most = 0.0;
        cv::minMaxLoc(diff, nullptr, &most);
        tr.touched = most > 8.0;
      }
      in_image.push_back(tr);
      ++t.in_view;
    }

    // What the detector reports: its landmarks' centres, IDs and position marks.
    struct Reported {
      int id;
      Eigen::Vector2d centre;
      std::array<Eigen::Vector2d, 4> marks;
      std::uint32_t weak_bits = 0;
    };
    std::vector<Reported> reported;
    std::vector<std::pair<Eigen::Vector2d, std::string>> refused;  // centre, reason
    const localization::GrayImageView view = sim::grayView(frame);
    if (circle) {
      circles.detect(view, circle_out);
      for (const auto& m : circle_out.markers) {
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const auto& p : m.corners_px) c += p / 4.0;
        reported.push_back({m.id, c, m.corners_px, m.weak_bits});
      }
      for (const auto& r : circle_out.rejected) {
        ++t.rejected;
        ++t.rejected_by_reason[r.reason];
        refused.emplace_back(0.5 * (r.discs_px[1] + r.discs_px[2]), r.reason);
      }
    } else {
      ir.detect(view, ir_out);

      for (const auto& d : ir_out.landmarks) {
        const Eigen::Vector2d c = d.position_px[0] + 0.5 * (d.position_px[1] - d.position_px[0]) +
                                  0.5 * (d.position_px[2] - d.position_px[0]);
        reported.push_back(
            {d.id,
             c,
             {d.position_px[0], d.position_px[1], d.position_px[2], Eigen::Vector2d::Zero()},
             d.weak_bits});
      }
      for (const auto& r : ir_out.rejected) {
        ++t.rejected;
        ++t.rejected_by_reason[r.reason];
        refused.emplace_back(0.5 * (r.position_px[1] + r.position_px[2]), r.reason);
      }
    }
    for (const Reported& r : reported) {
      ++t.reported;
      Truth* match = nullptr;
      for (Truth& tr : in_image) {
        if ((tr.centre - r.centre).norm() < 0.3 * tr.scale_px) match = &tr;
      }
      char line[200];
      if (match == nullptr) {
        ++t.phantom;
        double nearest = 1e9;
        int nearest_id = -1;
        for (const Truth& tr : in_image) {
          if ((tr.centre - r.centre).norm() < nearest) {
            nearest = (tr.centre - r.centre).norm();
            nearest_id = tr.id;
          }
        }
        std::snprintf(line, sizeof line,
                      "frame %d: phantom ID %d at (%.0f, %.0f), leg %.1f px; nearest landmark %d "
                      "%.0f px away",
                      k, r.id, r.centre.x(), r.centre.y(), (r.marks[1] - r.marks[0]).norm(),
                      nearest_id, nearest);
        if (t.examples.size() < 12) t.examples.emplace_back(line);
        if (const char* dir = std::getenv("APSCR_STRESS_DUMP")) {
          cv::imwrite(std::string(dir) + "/phantom-" + std::to_string(k) + ".png", frame);
        }
        continue;
      }
      if (match->id != r.id) {
        // Which landmark the frame shows: the noise-free frame against the true landmark and
        // against one of the reported ID, both without distractors, over the plate.
        std::vector<MapLandmark> other = truth;
        other[match->index].id = r.id;
        renderer.setMap(localization::LandmarkMap(other));
        const cv::Mat as_reported = renderer.render(pose, attitude, kStressCameraZ, quiet);
        renderer.setMap(localization::LandmarkMap(truth));
        const double off_true = cv::norm(with(match->box), without(match->box), cv::NORM_L1);
        const double off_reported =
            cv::norm(with(match->box), as_reported(match->box), cv::NORM_L1);
        const bool shown = off_reported < off_true;
        const int flips = __builtin_popcount(static_cast<unsigned>(match->id ^ r.id));
        if (const char* dir = std::getenv("APSCR_STRESS_DUMP")) {
          cv::imwrite(
              std::string(dir) + (shown ? "/shown-" : "/wrong-") + std::to_string(k) + ".png",
              frame);
        }
        if (shown) {
          ++t.shown_id;
          if (flips <= 2) ++t.shown_id_within_2_flips;
          const auto flipped = static_cast<std::uint32_t>(match->id ^ r.id);
          if ((flipped & ~r.weak_bits) == 0) ++t.shown_id_flips_weak;
        } else {
          ++t.wrong_id;
        }
        std::snprintf(line, sizeof line, "frame %d: ID %d read as %d (%d bit%s) at (%.0f, %.0f)%s",
                      k, match->id, r.id, flips, flips == 1 ? "" : "s", r.centre.x(), r.centre.y(),
                      shown ? ", which the frame shows (a distractor hides or adds a disc)"
                      : match->touched ? ", a distractor on it"
                                       : "");
        if (t.examples.size() < 12) t.examples.emplace_back(line);
        continue;
      }
      match->matched = true;
      if (r.weak_bits != 0) ++t.correct_with_weak_bit;
      if (match->full && !match->touched) {
        for (int m = 0; m < (circle ? 4 : 3); ++m) {
          mark_errors.push_back(
              (r.marks[static_cast<std::size_t>(m)] - match->marks[static_cast<std::size_t>(m)])
                  .norm());
          const char* dir = std::getenv("APSCR_STRESS_DUMP");
          if (dir != nullptr && mark_errors.back() > 2.0) {
            cv::imwrite(std::string(dir) + "/offset-" + std::to_string(k) + ".png", frame);
          }
        }
      }
    }
    for (const Truth& tr : in_image) {
      if (!tr.full || tr.touched) continue;
      ++t.clean_visible;
      if (tr.matched) {
        ++t.clean_detected;
        continue;
      }
      std::string why = "not found";
      for (const auto& [c, reason] : refused) {
        if ((c - tr.centre).norm() < 0.3 * tr.scale_px) why = reason;
      }
      ++t.missed_by_reason[why];
      if (const char* dir = std::getenv("APSCR_STRESS_DUMP")) {
        cv::imwrite(std::string(dir) + "/missed-" + std::to_string(k) + ".png", frame);
      }
    }
    if (progress && isatty(2) != 0 && k % 100 == 0) {
      std::fprintf(stderr, "\r%s %d / %d", circle ? "circle4x4" : "ir3x3", k, frames);
    }
  }
  if (progress && isatty(2) != 0) std::fprintf(stderr, "\r%40s\r", "");
  if (!mark_errors.empty()) {
    std::sort(mark_errors.begin(), mark_errors.end());
    t.mark_error_median_px = mark_errors[mark_errors.size() / 2];
    t.mark_error_max_px = mark_errors.back();
    t.marks_measured = static_cast<int>(mark_errors.size());
    t.marks_over_1px = static_cast<int>(
        std::count_if(mark_errors.begin(), mark_errors.end(), [](double e) { return e > 1.0; }));
    t.marks_over_2px = static_cast<int>(
        std::count_if(mark_errors.begin(), mark_errors.end(), [](double e) { return e > 2.0; }));
  }
  return t;
}

}  // namespace apscr::test
