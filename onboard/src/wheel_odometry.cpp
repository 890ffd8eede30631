#include "apscr/onboard/wheel_odometry.hpp"

#include <cmath>

namespace apscr::onboard {

std::optional<localization::OdometryIncrement> WheelOdometry::increment(
    const core::Stamped<double>& before, const core::Stamped<double>& after,
    const behaviors::ActuatorCommand& steering, double heading_rad) {
  if (!before.valid || !after.valid || !std::isfinite(before.value) ||
      !std::isfinite(after.value) || !std::isfinite(heading_rad) || after.stamp <= before.stamp) {
    return std::nullopt;
  }
  const double dt = core::toSeconds(after.stamp - before.stamp);
  const double dx_world = after.value - before.value;
  if (!(std::abs(dx_world) <= options_.max_speed_mps * dt)) {
    ++rejected_;
    return std::nullopt;
  }
  // The steering the robot commanded: effective only with drive power on; a value that is not
  // finite moved nothing the robot can know.
  double dy_world = 0.0;
  double dyaw = 0.0;
  if (steering.drive_enable) {
    if (std::isfinite(steering.lateral_speed_mps)) dy_world = steering.lateral_speed_mps * dt;
    if (std::isfinite(steering.yaw_rate_radps)) dyaw = steering.yaw_rate_radps * dt;
  }
  // World displacement into the robot's frame at the tick's start.
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  localization::OdometryIncrement inc;
  inc.begin_ns = core::toNanoseconds(before.stamp);
  inc.end_ns = core::toNanoseconds(after.stamp);
  inc.delta = {c * dx_world + s * dy_world, -s * dx_world + c * dy_world, dyaw};
  inc.covariance = options_.noise.covarianceOf(inc.delta);
  return inc;
}

std::optional<localization::OdometryIncrement> WheelOdometry::update(
    const core::Stamped<double>& reading, const behaviors::ActuatorCommand& steering,
    double heading_rad) {
  if (!reading.valid || !std::isfinite(reading.value)) {
    ++invalid_;
    return std::nullopt;
  }
  if (!last_valid_ || reading.stamp <= last_valid_->stamp) {
    last_valid_ = reading;
    return std::nullopt;
  }
  if (core::toSeconds(reading.stamp - last_valid_->stamp) > options_.max_gap_s) {
    ++gaps_;
    last_valid_ = reading;
    return std::nullopt;
  }
  const std::uint64_t rejected_before = rejected_;
  auto inc = increment(*last_valid_, reading, steering, heading_rad);
  // A refused step keeps the last valid reading: the next good one is measured from it.
  if (inc || rejected_ == rejected_before) last_valid_ = reading;
  return inc;
}

}  // namespace apscr::onboard
