#pragma once

#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/gray_image.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/pose_solver.hpp"

#include <array>
#include <string>
#include <vector>

namespace apscr::localization {

/// A landmark found whose ID is not certain (a cell neither clearly present nor absent, a
/// lattice cut by the border, something bright on its plate): never used for a pose.
struct RejectedCandidate {
  LandmarkFamily family = LandmarkFamily::Ir3x3;
  std::string reason;
  /// Position marks: ir3x3 B, C, A; circle4x4 the corner discs (0,0), (3,0), (0,3).
  std::array<Eigen::Vector2d, 3> marks_px{};
  int id_guess = -1;  ///< the bits as they were read; -1: none
};

/// Runs the detector of every landmark family the map holds on a frame and gives everything
/// seen in the solver's family-neutral form. Keeps the detectors' buffers between frames.
class LandmarkObserver {
 public:
  LandmarkObserver(const CameraModel& camera, const LandmarkMap& map);
  [[nodiscard]] std::vector<LandmarkObservation> observe(const GrayImageView& frame);
  /// The last frame's candidates whose ID was not certain.
  [[nodiscard]] const std::vector<RejectedCandidate>& rejected() const { return rejected_; }

 private:
  bool want_ir_ = false;
  bool want_circle_ = false;
  IrLandmarkDetector ir_detector_;
  CircleMarkerDetector circle_detector_;
  IrDetectorResult ir_detections_;
  CircleDetectorResult circle_detections_;
  std::vector<RejectedCandidate> rejected_;
};

}  // namespace apscr::localization
