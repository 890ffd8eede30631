#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/localization/pose_filter.hpp"

#include <cstdint>
#include <optional>

namespace apscr::onboard {

struct WheelOdometryOptions {
  /// The wheels' noise as the filter weighs it (the robot's belief about its encoders).
  localization::OdometryNoise noise;
  /// A travel-encoder step faster than this is no motion the robot can make (a counter that
  /// wrapped or jumped, a bus glitch): no increment, counted.
  double max_speed_mps = 1.5;
};

/// The wheels' odometry from what the robot measures and commands itself: the travel encoder's
/// reading (world x along the fence) before and after a tick, and the steering it commanded over
/// the tick (lateral rate and yaw rate, applied only with drive power on). The increment is in
/// the robot's frame at the tick's start, with its covariance from the noise model.
class WheelOdometry {
 public:
  explicit WheelOdometry(const WheelOdometryOptions& options = {}) : options_(options) {}

  /// The increment between two readings of the travel encoder, `heading_rad` the robot's
  /// heading at the first; nullopt when either reading is invalid or not finite, the stamps do
  /// not advance, or the step is beyond max_speed_mps.
  [[nodiscard]] std::optional<localization::OdometryIncrement> increment(
      const core::Stamped<double>& before, const core::Stamped<double>& after,
      const behaviors::ActuatorCommand& steering, double heading_rad);

  /// Readings refused as impossible steps (not counting invalid ones).
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }

 private:
  WheelOdometryOptions options_;
  std::uint64_t rejected_ = 0;
};

}  // namespace apscr::onboard
