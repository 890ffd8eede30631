#pragma once

#include "apscr/core/status.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/pose_solver.hpp"

#include <vector>

namespace apscr::localization {

/// One frame of the alignment: the landmarks seen, and the inclinometer at that moment.
struct AlignmentFrame {
  std::vector<LandmarkObservation> seen;
  Attitude inclinometer;
};

/// The camera's fixed tilt against the inclinometer, as estimated.
struct MountAlignment {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  int frames_used = 0;
  double heading_span_deg = 0.0;
  double spread_before_m = 0.0;  ///< RMS distance of the solved positions from their centre
  double spread_after_m = 0.0;   ///< the same, with the offset applied
};

/// Estimates the fixed roll/pitch offset between the inclinometer and the camera from frames
/// of a landmark taken with the robot standing on level floor at several headings, turning
/// about one spot. A tilted camera makes the solved position circle the true one as the robot
/// turns; the offset that stops the circling is found by Gauss-Newton through the pose
/// solver itself (so the frame conventions cannot be got wrong). Refused with the reason when
/// fewer than 4 frames give a pose or the headings span less than 90 degrees.
[[nodiscard]] core::Expected<MountAlignment> estimateMountOffset(
    const std::vector<AlignmentFrame>& frames, const LandmarkMap& map, const CameraModel& camera,
    const PoseSolverOptions& options);

}  // namespace apscr::localization
