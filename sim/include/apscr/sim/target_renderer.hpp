#pragma once

#include "apscr/localization/calibration.hpp"
#include "apscr/localization/camera_model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <vector>

namespace apscr::sim {

/// Renders calibration targets through a camera with its distortion, for the calibration's
/// synthetic check: each pixel is sampled n x n times, each sample's ray undistorted, met with
/// the board plane and shaded from the target's pattern. The undistorted rays are computed once
/// per camera, so many poses render fast.
class TargetRenderer {
 public:
  TargetRenderer(localization::CameraModel camera, localization::TargetSpec target,
                 int samples_per_axis = 3);

  /// The image of the target with its frame at `camera_from_board` (board z = 0 plane;
  /// x along the columns, y along the rows). 8-bit, the camera's size.
  [[nodiscard]] cv::Mat render(const Eigen::Isometry3d& camera_from_board) const;

  /// A pose that looks at the target's centre from `distance_m`, tilted by `tilt_x_deg` and
  /// `tilt_y_deg`, and shifted in the image by (`shift_x`, `shift_y`) times the distance.
  [[nodiscard]] Eigen::Isometry3d lookAt(double distance_m, double tilt_x_deg, double tilt_y_deg,
                                         double roll_deg, double shift_x, double shift_y) const;

 private:
  [[nodiscard]] double shade(double x_m, double y_m) const;

  localization::CameraModel camera_;
  localization::TargetSpec target_;
  int n_;
  std::vector<Eigen::Vector3d> rays_;  ///< per sample, in the camera frame (z = 1)
};

}  // namespace apscr::sim
