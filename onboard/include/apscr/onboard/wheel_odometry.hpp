#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/localization/pose_filter.hpp"

#include <cstdint>
#include <optional>

namespace apscr::onboard {

struct WheelOdometryOptions {
  /// The wheels' noise as the filter weighs it (the robot's belief about its encoders): a
  /// travel encoder's scale may be off by a percent or two (a worn wheel), so the variance
  /// along also grows with the distance itself.
  localization::OdometryNoise noise{0.05, 0.02, 0.01, 0.02, 1e-5, 0.02};
  /// A travel-encoder step faster than this is no motion the robot can make (a counter that
  /// wrapped or jumped, a bus glitch): no increment, counted.
  double max_speed_mps = 1.5;
  /// Readings further apart than this (the encoder invalid for that long) are not joined into
  /// one increment: the odometry starts over from the next valid one.
  double max_gap_s = 1.0;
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

  /// The next reading of the travel encoder (one per control tick), with the steering
  /// commanded since the last one: the increment from the last valid reading, so that an
  /// invalid or refused reading between two good ones loses no travel. Nullopt for the first
  /// reading, an invalid one, an impossible step (refused: the last valid reading is kept), or
  /// after a gap longer than max_gap_s (the odometry starts over).
  [[nodiscard]] std::optional<localization::OdometryIncrement> update(
      const core::Stamped<double>& reading, const behaviors::ActuatorCommand& steering,
      double heading_rad);

  /// Readings refused as impossible steps (not counting invalid ones).
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }
  /// Readings that were invalid or not finite (update()).
  [[nodiscard]] std::uint64_t invalid() const { return invalid_; }
  /// Times the odometry started over after a gap (update()).
  [[nodiscard]] std::uint64_t gaps() const { return gaps_; }

 private:
  WheelOdometryOptions options_;
  std::optional<core::Stamped<double>> last_valid_;
  std::uint64_t rejected_ = 0;
  std::uint64_t invalid_ = 0;
  std::uint64_t gaps_ = 0;
};

}  // namespace apscr::onboard
