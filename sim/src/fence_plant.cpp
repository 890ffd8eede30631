#include "apscr/sim/fence_plant.hpp"

#include <algorithm>

namespace apscr::sim {

FencePlant::FencePlant(core::PlantLayout layout, FencePlantOptions options, double start_x_m,
                       core::SteadyTime start)
    : layout_(layout), options_(options), x_m_(start_x_m), now_(start) {}

void FencePlant::commandSpeed(double speed_mps) {
  commanded_mps_ = std::clamp(speed_mps, -options_.max_speed_mps, options_.max_speed_mps);
}

core::Stamped<double> FencePlant::position() const { return {x_m_, now_, true}; }

void FencePlant::step(core::SteadyTime now) {
  const double dt_s = core::toSeconds(now - now_);
  now_ = now;
  if (dt_s <= 0.0) return;
  const double max_dv = options_.max_accel_mps2 * dt_s;
  const double new_speed = speed_mps_ + std::clamp(commanded_mps_ - speed_mps_, -max_dv, max_dv);
  x_m_ += 0.5 * (speed_mps_ + new_speed) * dt_s;
  speed_mps_ = new_speed;
}

core::Pose2 FencePlant::truePose() const { return {x_m_, layout_.robot_lane_y_m, 0.0}; }

}  // namespace apscr::sim
