#include "apscr/sim/target_renderer.hpp"

#include <cmath>

namespace apscr::sim {

TargetRenderer::TargetRenderer(localization::CameraModel camera, localization::TargetSpec target,
                               int samples_per_axis)
    : camera_(camera), target_(target), n_(samples_per_axis) {
  rays_.reserve(static_cast<std::size_t>(camera.width_px) *
                static_cast<std::size_t>(camera.height_px) * static_cast<std::size_t>(n_ * n_));
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      for (int j = 0; j < n_; ++j) {
        for (int i = 0; i < n_; ++i) {
          const Eigen::Vector2d px(u - 0.5 + (i + 0.5) / n_, v - 0.5 + (j + 0.5) / n_);
          const Eigen::Vector2d xy = camera.undistortToNormalized(px);
          rays_.emplace_back(xy.x(), xy.y(), 1.0);
        }
      }
    }
  }
}

double TargetRenderer::shade(double x, double y) const {
  const double s = target_.spacing_m;
  const double w = (target_.cols - 1) * s;
  const double h = (target_.rows - 1) * s;
  switch (target_.kind) {
    case localization::TargetKind::Chessboard: {
      // Squares from one square outside the inner corners, then a white margin, then grey.
      if (x < -s || y < -s || x > w + s || y > h + s) {
        return x < -2 * s || y < -2 * s || x > w + 2 * s || y > h + 2 * s ? 120.0 : 235.0;
      }
      const long a = static_cast<long>(std::floor(x / s));
      const long b = static_cast<long>(std::floor(y / s));
      return ((a + b) % 2 == 0) ? 20.0 : 235.0;
    }
    case localization::TargetKind::IrDots: {
      // Retro-reflective dots (diameter half the pitch) on a dark plate.
      const double plate = s;
      if (x < -plate || y < -plate || x > w + plate || y > h + plate) return 8.0;
      const double cx = std::round(x / s) * s;
      const double cy = std::round(y / s) * s;
      const bool on_grid = cx >= -1e-9 && cy >= -1e-9 && cx <= w + 1e-9 && cy <= h + 1e-9;
      return on_grid && std::hypot(x - cx, y - cy) < 0.25 * s ? 235.0 : 25.0;
    }
    case localization::TargetKind::SymmetricCircles:
    case localization::TargetKind::AsymmetricCircles: {
      // Dark circles on white, at the target's points.
      for (const Eigen::Vector3d& p : localization::targetPoints(target_)) {
        if (std::hypot(x - p.x(), y - p.y()) < 0.3 * s) return 20.0;
      }
      return 235.0;
    }
  }
  return 0.0;
}

cv::Mat TargetRenderer::render(const Eigen::Isometry3d& camera_from_board) const {
  cv::Mat image(camera_.height_px, camera_.width_px, CV_8UC1);
  const Eigen::Matrix3d r = camera_from_board.rotation();
  const Eigen::Vector3d t = camera_from_board.translation();
  const Eigen::Vector3d normal = r.col(2);
  const double nt = normal.dot(t);
  const Eigen::Matrix3d board_from_camera = r.transpose();
  std::size_t k = 0;
  const double per = 1.0 / (n_ * n_);
  for (int v = 0; v < camera_.height_px; ++v) {
    auto* row = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < camera_.width_px; ++u) {
      double sum = 0.0;
      for (int s = 0; s < n_ * n_; ++s, ++k) {
        const Eigen::Vector3d& d = rays_[k];
        const double nd = normal.dot(d);
        if (std::abs(nd) < 1e-12 || nt / nd <= 0.0) {
          sum += 120.0;
          continue;
        }
        const Eigen::Vector3d on_board = board_from_camera * ((nt / nd) * d - t);
        sum += shade(on_board.x(), on_board.y());
      }
      row[u] = static_cast<std::uint8_t>(std::lround(std::clamp(sum * per, 0.0, 255.0)));
    }
  }
  return image;
}

Eigen::Isometry3d TargetRenderer::lookAt(double distance_m, double tilt_x_deg, double tilt_y_deg,
                                         double roll_deg, double shift_x, double shift_y) const {
  const double deg = M_PI / 180.0;
  const Eigen::Vector3d centre((target_.cols - 1) * target_.spacing_m / 2.0,
                               (target_.rows - 1) * target_.spacing_m / 2.0, 0.0);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt_x_deg * deg, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(tilt_y_deg * deg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll_deg * deg, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  // The board centre lands at (shift_x, shift_y) * distance off the optical axis.
  pose.translation() =
      Eigen::Vector3d(shift_x * distance_m, shift_y * distance_m, distance_m) - r * centre;
  return pose;
}

}  // namespace apscr::sim
