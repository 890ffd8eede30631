// The manual-drive panel's model: who may drive, and what the operator reads.
#include "apscr/widgets/model/teleop_view.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apscr::widgets::model {
namespace {

core::RobotStatus manual(const std::string& holder, bool driving = false) {
  core::RobotStatus st;
  st.mode = core::Mode::Manual;
  st.control_holder = holder;
  st.deadman_held = driving;
  return st;
}

TEST(TeleopView, OnlyTheHolderInManualModeWithAFreshStateMayDrive) {
  const TeleopView mine = teleopView(manual("me"), true, true, "me");
  EXPECT_TRUE(mine.pad_enabled);
  EXPECT_TRUE(mine.this_station_holds);
  EXPECT_EQ(mine.control_text, "Control: this station (hold a drive button to move)");
  EXPECT_FALSE(teleopView(manual("me"), false, true, "me").pad_enabled);  // stale state
  EXPECT_FALSE(teleopView(manual("me"), true, false, "me").pad_enabled);  // link down
  EXPECT_NE(teleopView(manual("me"), true, false, "me").control_text.find("link down"),
            std::string::npos);
  core::RobotStatus faulted = manual("me");
  faulted.faults.push_back({});
  EXPECT_FALSE(teleopView(faulted, true, true, "me").pad_enabled);
  core::RobotStatus idle;
  idle.mode = core::Mode::Idle;
  EXPECT_FALSE(teleopView(idle, true, true, "me").pad_enabled);
  EXPECT_EQ(teleopView(idle, true, true, "me").control_text,
            "Control: manual mode is off (mode idle)");
  EXPECT_FALSE(teleopView(std::nullopt, true, true, "me").pad_enabled);
}

TEST(TeleopView, AnotherHolderIsNamedWithHowToTakeOver) {
  const TeleopView other = teleopView(manual("bay-2"), true, true, "me");
  EXPECT_FALSE(other.pad_enabled);
  EXPECT_EQ(other.control_text, "Control: bay-2 (Take control to hand over)");
  EXPECT_EQ(teleopView(manual("bay-2", true), true, true, "me").control_text,
            "Control: bay-2 is driving");
  EXPECT_EQ(teleopView(manual(""), true, true, "me").control_text,
            "Control: nobody holds it (Take control to drive)");
  EXPECT_EQ(teleopView(manual("me", true), true, true, "me").control_text,
            "Control: this station (driving)");
}

TEST(TeleopView, PadDirectionGivesTheChosenSpeedWithinTheLimit) {
  EXPECT_DOUBLE_EQ(padDriveMps(1, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(padDriveMps(-1, 0.1), -0.1);
  EXPECT_DOUBLE_EQ(padDriveMps(0, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(padDriveMps(1, 2.0), 0.3);
  EXPECT_DOUBLE_EQ(padDriveMps(-1, -1.0), 0.0);
}

TEST(GamepadTeleop, SticksDriveOnlyWithTheDeadmanHeldPastTheDeadZoneWithinTheLimits) {
  GamepadReading pad;
  EXPECT_EQ(gamepadTeleop(pad, 0.2).text, "No gamepad connected");
  EXPECT_FALSE(gamepadTeleop(pad, 0.2).deadman);
  pad.connected = true;
  pad.name = "Virtual pad";
  pad.drive_axis = 1.0;
  const GamepadTeleop free = gamepadTeleop(pad, 0.2);
  EXPECT_FALSE(free.deadman) << "the stick alone never drives";
  EXPECT_EQ(free.drive_mps, 0.0);
  EXPECT_NE(free.text.find("hold R1"), std::string::npos);
  pad.deadman = true;
  EXPECT_DOUBLE_EQ(gamepadTeleop(pad, 0.2).drive_mps, 0.2);
  EXPECT_DOUBLE_EQ(gamepadTeleop(pad, 5.0).drive_mps, 0.3) << "the limit";
  pad.drive_axis = -0.575;  // halfway past the dead zone, backward
  EXPECT_NEAR(gamepadTeleop(pad, 0.2).drive_mps, -0.1, 1e-12);
  pad.drive_axis = 0.1;  // a stick that does not centre exactly
  EXPECT_EQ(gamepadTeleop(pad, 0.2).drive_mps, 0.0);
  EXPECT_TRUE(gamepadTeleop(pad, 0.2).deadman) << "held still: the robot holds still";
  pad.boom_axis = 1.0;
  EXPECT_DOUBLE_EQ(gamepadTeleop(pad, 0.2).boom_mps, 0.1);
  pad.drive_axis = std::nan("");
  EXPECT_EQ(gamepadTeleop(pad, 0.2).drive_mps, 0.0);
}

}  // namespace
}  // namespace apscr::widgets::model
