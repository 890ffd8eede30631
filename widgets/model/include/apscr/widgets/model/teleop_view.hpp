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

}  // namespace apscr::widgets::model
