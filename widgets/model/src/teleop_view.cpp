#include "apscr/widgets/model/teleop_view.hpp"

#include <algorithm>

namespace apscr::widgets::model {

TeleopView teleopView(const std::optional<core::RobotStatus>& state, bool state_fresh, bool link_up,
                      const std::string& identity) {
  TeleopView v;
  if (!state) {
    v.control_text = "Control: waiting for the robot's state";
    return v;
  }
  if (state->mode_name != "manual") {
    v.control_text = "Control: manual mode is off (mode " + state->mode_name + ")";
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

}  // namespace apscr::widgets::model
