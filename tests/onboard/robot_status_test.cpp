// What the robot tells the station of its sensors: a reading the hardware could not take goes
// out as NaN (shown "invalid"), never as the stale or made-up number in its field.
#include "apscr/onboard/onboard_loop.hpp"
#include "apscr/onboard/robot_system.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apscr::onboard {
namespace {

/// A board whose oxygen gauge and boom encoder cannot be read (marked invalid, a leftover value
/// in the field), every other sensor fine.
class HalfReadBoard final : public behaviors::Hardware {
 public:
  behaviors::SensorFrame read(core::SteadyTime now) override {
    behaviors::SensorFrame f;
    for (const behaviors::SensorFieldRef& r : behaviors::sensorFieldRefs()) {
      if (r.bit != nullptr) f.*r.bit = {false, now, true};
      if (r.number != nullptr) f.*r.number = {0.25, now, true};
    }
    f.oxygen_pressure_bar = {4.2, now, false};
    f.boom_extension_m = {1.7, now, false};
    f.lpg_pressure_bar = {std::numeric_limits<double>::infinity(), now, true};
    return f;
  }
  core::Status write(const behaviors::ActuatorCommand&, core::SteadyTime) override { return {}; }
};

TEST(RobotStatus, AReadingTheHardwareCouldNotTakeGoesOutAsNotANumber) {
  HalfReadBoard board;
  HardwareRobot robot({}, behaviors::CuttingTables::standard(), board);
  const core::SteadyTime now{};
  robot.tick(now, true);
  const core::RobotStatus st = robotStatus(robot, now, "summary");
  EXPECT_TRUE(std::isnan(st.oxygen_bar)) << st.oxygen_bar;
  EXPECT_TRUE(std::isnan(st.boom_extension_m)) << st.boom_extension_m;
  EXPECT_TRUE(std::isnan(st.lpg_bar)) << st.lpg_bar;  // valid but not a number
  EXPECT_DOUBLE_EQ(st.derrick_height_m, 0.25);        // the others as read
  EXPECT_DOUBLE_EQ(st.torch_gap_m, 0.25);
  EXPECT_DOUBLE_EQ(st.drive_speed_mps, 0.25);
}

}  // namespace
}  // namespace apscr::onboard
