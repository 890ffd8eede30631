#pragma once

#include "apscr/behaviors/drive_axis.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/time.hpp"

namespace apscr::sim {

/// Physical limits of the simulated base.
struct FencePlantOptions {
  double max_accel_mps2 = 0.5;  ///< the drive's acceleration limit
  double max_speed_mps = 0.6;   ///< the drive's speed limit
};

/// The simulated robot on the guide fence: a travel axis along world x with an acceleration
/// limit, at the lane's y, heading +x. Time is given to step(); it never reads a clock itself.
class FencePlant final : public behaviors::DriveAxis {
 public:
  FencePlant(core::PlantLayout layout, FencePlantOptions options, double start_x_m,
             core::SteadyTime start);

  void commandSpeed(double speed_mps) override;
  [[nodiscard]] core::Stamped<double> position() const override;

  /// Moves the plant on to time `now`.
  void step(core::SteadyTime now);

  [[nodiscard]] core::Pose2 truePose() const;
  [[nodiscard]] double speedMps() const { return speed_mps_; }

 private:
  core::PlantLayout layout_;
  FencePlantOptions options_;
  double x_m_;
  double speed_mps_ = 0.0;
  double commanded_mps_ = 0.0;
  core::SteadyTime now_;
};

}  // namespace apscr::sim
