#include "apscr/widgets/model/teleop_view.hpp"

#include <algorithm>
#include <cmath>

namespace apscr::widgets::model {

TeleopView teleopView(const std::optional<core::RobotStatus>& state, bool state_fresh, bool link_up,
                      const std::string& identity) {
  TeleopView v;
  if (!state) {
    v.control_text = "Control: waiting for the robot's state";
    return v;
  }
  if (state->mode != core::Mode::Manual) {
    v.control_text =
        "Control: manual mode is off (mode " + std::string(core::modeName(state->mode)) + ")";
    return v;
  }
  v.this_station_holds = !identity.empty() && state->control_holder == identity;
  if (state->control_holder.empty()) {
    v.control_text = "Control: nobody holds it (Take control to drive)";
  } else if (v.this_station_holds) {
    v.control_text = std::string("Control: this station") +
                     (state->deadman_held ? " (driving)" : " (hold a drive button to move)");
  } else {
    v.control_text = "Control: " + state->control_holder +
                     (state->deadman_held ? " is driving" : " (Take control to hand over)");
  }
  if (!link_up) {
    v.control_text += "; link down";
  } else if (!state_fresh) {
    v.control_text += "; the robot's state is stale";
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
    out.text = "No gamepad connected";
    return out;
  }
  out.text = "Gamepad " + pad.name + ": hold R1 (deadman), left stick drives, right stick the boom";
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
