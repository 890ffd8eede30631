#pragma once

#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/gray_image.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/pose_solver.hpp"

#include <vector>

namespace apscr::localization {

/// Runs the detector of every landmark family the map holds on a frame and gives everything
/// seen in the solver's family-neutral form. Keeps the detectors' buffers between frames.
class LandmarkObserver {
 public:
  LandmarkObserver(const CameraModel& camera, const LandmarkMap& map);
  [[nodiscard]] std::vector<LandmarkObservation> observe(const GrayImageView& frame);

 private:
  bool want_ir_ = false;
  bool want_circle_ = false;
  IrLandmarkDetector ir_detector_;
  CircleMarkerDetector circle_detector_;
  IrDetectorResult ir_detections_;
  CircleDetectorResult circle_detections_;
};

}  // namespace apscr::localization
