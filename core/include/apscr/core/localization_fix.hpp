#pragma once

#include "apscr/core/pose2.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace apscr::core {

/// One landmark seen in a camera frame, as the link carries it.
struct SeenLandmark {
  int id = 0;
  bool circle_family = false;                 ///< false: ir3x3, true: circle4x4
  bool used = false;                          ///< in the map and used for the pose
  std::array<Eigen::Vector2d, 3> marks_px{};  ///< its position marks, image pixels
};

/// What the onboard localization made of one camera frame: the landmark fix (or why there is
/// none), what it saw and how long each detector stage took.
struct LocalizationFix {
  std::int64_t robot_ns = 0;  ///< robot clock at the frame's capture
  bool ok = false;
  Pose2WithCovariance pose;
  double rms_px = 0.0;
  std::string error;  ///< why there is no pose, when !ok
  std::vector<SeenLandmark> landmarks;
  bool circle_family = false;  ///< which detector made it (the stage names follow)
  /// Detector stages, microseconds, in order. ir3x3: threshold, runs, labeling, candidates,
  /// triples, decode; circle4x4: binarize, morphology, edges, hough, subpixel, decode.
  std::array<double, 6> stage_us{};
  int threshold = 0;

  static constexpr std::size_t kMaxLandmarks = 8;  ///< the link carries at most this many
};

}  // namespace apscr::core
