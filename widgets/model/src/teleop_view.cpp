#include "apscr/widgets/model/teleop_view.hpp"

#include "apscr/core/text.hpp"
#include "apscr/widgets/model/shown_names.hpp"

#include <algorithm>
#include <cmath>

namespace apscr::widgets::model {

TeleopView teleopView(const std::optional<core::RobotStatus>& state, bool state_fresh, bool link_up,
                      const std::string& identity) {
  TeleopView v;
  if (!state) {
    v.control_text = text::translate("Teleop", "Control: waiting for the robot's state");
    return v;
  }
  if (state->mode != core::Mode::Manual) {
    v.control_text = text::arg(text::translate("Teleop", "Control: manual mode is off (mode %1)"),
                               {shownMode(state->mode)});
    return v;
  }
  v.this_station_holds = !identity.empty() && state->control_holder == identity;
  if (state->control_holder.empty()) {
    v.control_text = text::translate("Teleop", "Control: nobody holds it (Take control to drive)");
  } else if (v.this_station_holds) {
    v.control_text =
        state->deadman_held
            ? text::translate("Teleop", "Control: this station (driving)")
            : text::translate("Teleop", "Control: this station (hold a drive button to move)");
  } else {
    v.control_text =
        state->deadman_held
            ? text::arg(text::translate("Teleop", "Control: %1 is driving"),
                        {state->control_holder})
            : text::arg(text::translate("Teleop", "Control: %1 (Take control to hand over)"),
                        {state->control_holder});
  }
  if (!link_up) {
    v.control_text += "; " + text::translate("Teleop", "link down");
  } else if (!state_fresh) {
    v.control_text += "; " + text::translate("Teleop", "the robot's state is stale");
  }
  v.pad_enabled = v.this_station_holds && state_fresh && link_up && state->faults.empty();
  return v;
}

double padDriveMps(int direction, double speed_mps, double max_mps) {
  const double speed = std::clamp(speed_mps, 0.0, max_mps);
  return direction > 0 ? speed : direction < 0 ? -speed : 0.0;
}

GamepadTeleop gamepadTeleop(const GamepadReading& pad, double speed_mps, double max_mps,
                            double boom_max_mps, double dead_zone) {
  GamepadTeleop out;
  if (!pad.connected) {
    out.text = text::translate("Teleop", "No gamepad connected");
    return out;
  }
  out.text = text::arg(
      text::translate("Teleop",
                      "Gamepad %1: hold R1 (deadman), left stick drives, right stick the boom"),
      {pad.name});
  if (!pad.deadman) return out;
  const auto shaped = [&](double a) {
    if (!std::isfinite(a)) return 0.0;
    a = std::clamp(a, -1.0, 1.0);
    if (std::abs(a) <= dead_zone) return 0.0;
    return std::copysign((std::abs(a) - dead_zone) / (1.0 - dead_zone), a);
  };
  out.deadman = true;
  out.drive_mps = shaped(pad.drive_axis) * std::clamp(speed_mps, 0.0, max_mps);
  out.boom_mps = shaped(pad.boom_axis) * boom_max_mps;
  return out;
}

}  // namespace apscr::widgets::model
