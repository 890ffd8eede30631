#include "apscr/localization/landmark_observer.hpp"

#include <algorithm>

namespace apscr::localization {

LandmarkObserver::LandmarkObserver(const CameraModel& camera, const LandmarkMap& map)
    : ir_detector_(camera), circle_detector_(camera) {
  const auto has = [&](LandmarkFamily f) {
    return std::any_of(map.landmarks().begin(), map.landmarks().end(),
                       [&](const MapLandmark& l) { return l.family == f; });
  };
  want_ir_ = has(LandmarkFamily::Ir3x3);
  want_circle_ = has(LandmarkFamily::Circle4x4);
}

std::vector<LandmarkObservation> LandmarkObserver::observe(const GrayImageView& frame) {
  std::vector<LandmarkObservation> seen;
  rejected_.clear();
  if (want_ir_) {
    ir_detector_.detect(frame, ir_detections_);
    seen = observationsOf(ir_detections_);
    for (const IrRejected& r : ir_detections_.rejected) {
      rejected_.push_back({LandmarkFamily::Ir3x3, r.reason, r.position_px, r.id_guess});
    }
  }
  if (want_circle_) {
    circle_detector_.detect(frame, circle_detections_);
    const auto circles = observationsOf(circle_detections_);
    seen.insert(seen.end(), circles.begin(), circles.end());
    for (const CircleRejected& r : circle_detections_.rejected) {
      rejected_.push_back({LandmarkFamily::Circle4x4, r.reason, r.discs_px, r.id_guess});
    }
  }
  return seen;
}

}  // namespace apscr::localization
