#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apscr::core {

/// Wraps an angle to (-pi, pi].
[[nodiscard]] inline double wrapAngleRad(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}
[[nodiscard]] constexpr double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }
[[nodiscard]] constexpr double radToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

/// A planar pose of the robot origin O in the world (plant) frame W: position in metres,
/// yaw counter-clockwise from W's x axis (see shared/spec/localization-contract.md).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  /// world_from_this * p: maps a point given in this pose's frame to the world frame.
  [[nodiscard]] Eigen::Vector2d transformPoint(const Eigen::Vector2d& p) const {
    const double c = std::cos(yaw_rad);
    const double s = std::sin(yaw_rad);
    return {x_m + c * p.x() - s * p.y(), y_m + s * p.x() + c * p.y()};
  }
  /// this * other: composition of planar rigid motions.
  [[nodiscard]] Pose2 compose(const Pose2& other) const {
    const Eigen::Vector2d t = transformPoint({other.x_m, other.y_m});
    return {t.x(), t.y(), wrapAngleRad(yaw_rad + other.yaw_rad)};
  }
  /// this^-1: the motion back.
  [[nodiscard]] Pose2 inverse() const {
    const double c = std::cos(yaw_rad);
    const double s = std::sin(yaw_rad);
    return {-c * x_m - s * y_m, s * x_m - c * y_m, wrapAngleRad(-yaw_rad)};
  }
  /// this^-1 * other: `other` seen from this pose (the motion from this to other).
  [[nodiscard]] Pose2 between(const Pose2& other) const { return inverse().compose(other); }
  [[nodiscard]] bool isFinite() const {
    return std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(yaw_rad);
  }
};

/// A pose with the covariance of (x_m, y_m, yaw_rad), row-major, in m^2, m*rad and rad^2.
struct Pose2WithCovariance {
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();

  /// The position's one-sigma uncertainty: the larger semi-axis of its ellipse, metres.
  [[nodiscard]] double positionSigma() const {
    const double a = covariance(0, 0);
    const double b = covariance(1, 1);
    const double c = covariance(0, 1);
    const double largest = 0.5 * (a + b) + std::sqrt(0.25 * (a - b) * (a - b) + c * c);
    return std::sqrt(std::max(0.0, largest));
  }
};

}  // namespace apscr::core
