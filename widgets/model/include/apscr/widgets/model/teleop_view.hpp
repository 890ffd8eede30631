#pragma once

#include "apscr/core/robot_status.hpp"

#include <optional>
#include <string>

namespace apscr::widgets::model {

/// The manual-drive panel: whether this station may drive now, and who holds control.
struct TeleopView {
  bool pad_enabled = false;  ///< manual mode, this station holds control, fresh state, link up
  bool this_station_holds = false;
  std::string control_text;  ///< "Control: this station", "Control: <id> ...", ...
};

/// From the robot's published state (RobotStatus::control_holder) and this station's identity.
[[nodiscard]] TeleopView teleopView(const std::optional<core::RobotStatus>& state, bool state_fresh,
                                    bool link_up, const std::string& identity);

/// The drive speed a pad direction asks for (-1 back, 0 none, +1 forward) at the chosen speed,
/// limited to [0, max_mps] (the robot applies its own limit as well).
[[nodiscard]] double padDriveMps(int direction, double speed_mps, double max_mps = 0.3);

/// A game controller as the station reads it (SDL2's standard layout).
struct GamepadReading {
  bool connected = false;
  std::string name;
  double drive_axis = 0.0;  ///< left stick, -1 (pulled back) .. +1 (pushed forward)
  double boom_axis = 0.0;   ///< right stick, -1 .. +1 (pushed: out over the strip)
  bool deadman = false;     ///< the right shoulder button, held
};

/// What the gamepad asks of the robot.
struct GamepadTeleop {
  bool deadman = false;  ///< held: drive; let go: the robot stops
  double drive_mps = 0.0;
  double boom_mps = 0.0;
  std::string text;  ///< for the operator: which pad, and how to drive with it
};

/// The gamepad's sticks as speeds: nothing inside the dead zone, then in proportion up to the
/// chosen drive speed (at most `max_mps`) and `boom_max_mps`; nothing without the deadman.
[[nodiscard]] GamepadTeleop gamepadTeleop(const GamepadReading& pad, double speed_mps,
                                          double max_mps = 0.3, double boom_max_mps = 0.1,
                                          double dead_zone = 0.15);

}  // namespace apscr::widgets::model
