#pragma once
// The wheels as the robot measures them, for tests that drive a true trajectory: the simulated
// travel encoder (its own error model, not the filter's) and the steering that made the
// trajectory, through the robot's WheelOdometry into the pipeline.
#include "apscr/onboard/localization_pipeline.hpp"
#include "apscr/onboard/wheel_odometry.hpp"
#include "apscr/sim/cutting_plant.hpp"

namespace apscr::onboard::test {

class MeasuredWheels {
 public:
  MeasuredWheels(const core::Pose2& start, std::int64_t start_ns,
                 const sim::TravelEncoderOptions& encoder = {})
      : encoder_(encoder, start.x_m),
        last_{encoder_.reading(), core::fromNanoseconds(start_ns), true} {}

  /// The robot truly moved from `a` to `b` between t0 and t1.
  void tick(LocalizationPipeline& pipeline, const core::Pose2& a, const core::Pose2& b,
            std::int64_t t0_ns, std::int64_t t1_ns) {
    encoder_.move(b.x_m - a.x_m);
    const core::Stamped<double> now{encoder_.reading(), core::fromNanoseconds(t1_ns), true};
    const double dt = static_cast<double>(t1_ns - t0_ns) * 1e-9;
    behaviors::ActuatorCommand steering;
    steering.drive_enable = true;
    steering.lateral_speed_mps = (b.y_m - a.y_m) / dt;
    steering.yaw_rate_radps = core::wrapAngleRad(b.yaw_rad - a.yaw_rad) / dt;
    if (const auto inc = odometry_.increment(last_, now, steering, pipeline.headingRad())) {
      pipeline.onWheelIncrement(*inc);
    }
    last_ = now;
  }

 private:
  sim::TravelEncoder encoder_;
  WheelOdometry odometry_;
  core::Stamped<double> last_;
};

}  // namespace apscr::onboard::test
