#pragma once

#include "apscr/core/pose2.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/gray_image.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/localization/pose_solver.hpp"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <vector>

namespace apscr::sim {

/// Which upward camera is simulated: the infrared camera under its projector (ir3x3 discs
/// bright on dark) or an ordinary camera under the hall's light (circle4x4 black squares on a
/// white ceiling). Each sees only its own landmark family.
enum class CameraScene { Infrared, WhiteCeiling };

/// What the upward camera's image looks like, beyond the geometry.
struct IrRenderOptions {
  CameraScene scene = CameraScene::Infrared;
  double mark_level = 235.0;      ///< grey level of a retro-reflective disc at the image centre
  double background = 18.0;       ///< ambient infrared on the dark plate and ceiling
  double vignetting = 0.30;       ///< mark brightness falls by this fraction at the image corner
  double ambient_gradient = 8.0;  ///< background rises by this much across the image (uneven light)
  double blur_sigma_px = 0.7;     ///< optical blur (0: none)
  double noise_sigma = 2.5;       ///< sensor noise, grey levels
  int supersample = 4;            ///< anti-aliasing: samples per pixel side
  double ceiling_level = 215.0;   ///< WhiteCeiling: the lit ceiling at the image centre
  double black_reflectance = 0.12;  ///< WhiteCeiling: a black square's share of the light
  double shadow_depth = 0.0;        ///< WhiteCeiling: light lost in the shadowed part (0: none)
  double shadow_angle_rad = 0.6;    ///< WhiteCeiling: direction of the shadow's edge normal
  double shadow_offset_px = 0.0;    ///< WhiteCeiling: the edge's distance from the centre
  int lamps = 0;                    ///< bright distractors: round lamps, larger than any mark
  int glints = 0;                   ///< bright distractors: elongated glints off steel
  int dots = 0;  ///< bright distractors: small discs the size of an ID mark (rivets, drops)
  bool distractors_off_plates = true;  ///< never place a distractor over a landmark's plate
  std::uint64_t seed = 1;              ///< noise and distractor placement
};

/// The standard frame of the accuracy targets: these options, unchanged.
[[nodiscard]] inline IrRenderOptions standardIrRenderOptions() { return {}; }
/// The standard white-ceiling frame of the circle4x4 targets.
[[nodiscard]] inline IrRenderOptions standardCeilingRenderOptions() {
  IrRenderOptions o;
  o.scene = CameraScene::WhiteCeiling;
  o.vignetting = 0.35;
  o.ambient_gradient = 10.0;
  return o;
}

/// A detector's view of an 8-bit OpenCV image (no copy; the image must outlive the view).
[[nodiscard]] inline localization::GrayImageView grayView(const cv::Mat& image) {
  return {image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step)};
}

/// Renders what the robot's upward IR camera sees of the ir3x3 landmarks of a map, through the
/// same camera model (distortion included) the detector uses. Keeps a per-pixel ray table of
/// the camera; one instance per thread.
class IrCameraRenderer {
 public:
  IrCameraRenderer(const localization::CameraModel& camera, localization::LandmarkMap map);

  /// An 8-bit frame for the robot at `pose` with `attitude`, camera `camera_z_m` above O.
  [[nodiscard]] cv::Mat render(const core::Pose2& pose, const localization::Attitude& attitude,
                               double camera_z_m, const IrRenderOptions& options) const;

  /// Where the camera sees a world point, or nothing when it is behind or outside the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> projectWorld(const Eigen::Vector3d& world,
                                                            const core::Pose2& pose,
                                                            const localization::Attitude& attitude,
                                                            double camera_z_m) const;

  /// Replaces the map (the camera's ray table is kept).
  void setMap(localization::LandmarkMap map) { map_ = std::move(map); }

  [[nodiscard]] const localization::CameraModel& camera() const { return camera_; }
  [[nodiscard]] const localization::LandmarkMap& map() const { return map_; }

 private:
  localization::CameraModel camera_;
  localization::LandmarkMap map_;
  std::vector<Eigen::Vector2f> rays_;  // normalised ray of each pixel corner grid (w+1)x(h+1)
};

}  // namespace apscr::sim
