#include "apscr/sim/fence_plant.hpp"
#include "apscr/behaviors/fence_traverse.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apscr::sim {
namespace {

using std::chrono::milliseconds;

TEST(FencePlant, SpeedRisesNoFasterThanTheAccelerationLimit) {
  core::ManualClock clock;
  FencePlant plant(core::defaultPlantLayout(), {.max_accel_mps2 = 0.5, .max_speed_mps = 0.6}, 0.0,
                   clock.now());
  plant.commandSpeed(10.0);  // clamped to the speed limit
  for (int i = 0; i < 10; ++i) {
    clock.advance(milliseconds(20));
    plant.step(clock.now());
  }
  EXPECT_NEAR(plant.speedMps(), 0.1, 1e-9);  // 0.5 m/s^2 for 0.2 s
  EXPECT_NEAR(plant.position().value, 0.5 * 0.5 * 0.2 * 0.2, 1e-9);
  for (int i = 0; i < 100; ++i) {
    clock.advance(milliseconds(20));
    plant.step(clock.now());
  }
  EXPECT_NEAR(plant.speedMps(), 0.6, 1e-9);
  EXPECT_EQ(plant.position().stamp, clock.now());
  EXPECT_TRUE(plant.position().valid);
  EXPECT_DOUBLE_EQ(plant.truePose().y_m, core::defaultPlantLayout().robot_lane_y_m);
}

// The traverse and the plant in closed loop, on simulated time: the robot stops on every
// cutting position and never overshoots it.
TEST(FencePlant, ClosedLoopStopsOnEachCuttingPosition) {
  core::ManualClock clock;
  FencePlant plant(core::defaultPlantLayout(), {}, 0.0, clock.now());
  behaviors::FenceTraverse traverse({.speed_mps = 0.25, .cut_pitch_m = 5.0, .end_x_m = 15.0}, 0.0);
  double max_x = 0.0;
  int answered = 0;
  for (int tick = 0; tick < 50 * 600 && traverse.phase() != behaviors::TraversePhase::Finished;
       ++tick) {
    if (traverse.phase() == behaviors::TraversePhase::WaitingForMovingForward) {
      EXPECT_NEAR(plant.position().value, 5.0 * traverse.positionsReached(), 0.011);
      EXPECT_NEAR(plant.speedMps(), 0.0, 0.03);
      (void)traverse.handle({"s#1", "s", 1, core::CommandKind::MovingForward, 0}, clock.now());
      ++answered;
    }
    plant.commandSpeed(traverse.update(plant.position().value, clock.now()));
    clock.advance(milliseconds(20));
    plant.step(clock.now());
    max_x = std::max(max_x, plant.position().value);
  }
  EXPECT_EQ(traverse.phase(), behaviors::TraversePhase::Finished);
  EXPECT_EQ(answered, 2);
  EXPECT_LT(max_x, 15.0 + 0.02);
}

}  // namespace
}  // namespace apscr::sim
