#include "apscr/widgets/model/procedure_view.hpp"

#include <cstdio>

namespace apscr::widgets::model {

CommandOffer commandOffer(const std::optional<core::RobotStatus>& state, bool state_fresh,
                          bool link_up, core::CommandKind kind) {
  if (!link_up) return {false, "the link to the robot is down"};
  if (!state) return {false, "waiting for the robot's state"};
  if (!state_fresh) return {false, "the robot's state is stale"};
  const auto i = static_cast<std::size_t>(kind);
  if (i >= state->command_blockers.size()) return {false, "unknown command"};
  const std::string& blocker = state->command_blockers[i];
  if (!blocker.empty()) return {false, blocker};
  return {true, {}};
}

std::string procedureText(const core::RobotStatus& s) {
  char line[512];
  if (s.behavior_name.empty()) {
    std::snprintf(line, sizeof line, "Mode %s, procedure %s%s%s", s.mode_name.c_str(),
                  s.status_name.c_str(), s.note.empty() ? "" : ": ", s.note.c_str());
    return line;
  }
  char timer[64];
  if (s.step_timeout_s >= 0.0) {
    std::snprintf(timer, sizeof timer, "%.0f / %.0f s", s.step_elapsed_s, s.step_timeout_s);
  } else {
    std::snprintf(timer, sizeof timer, "%.0f s", s.step_elapsed_s);
  }
  const char* waiting = s.awaiting == 1   ? "   >> CONFIRM PREHEAT <<"
                        : s.awaiting == 2 ? "   >> MOVING FORWARD? <<"
                                          : "";
  std::snprintf(line, sizeof line, "Cut %d of %d  %s  step %d/%d: %s (%s)  [%s]%s", s.cut, s.cuts,
                s.behavior_name.c_str(), s.step_index + 1, s.step_count, s.step.c_str(), timer,
                s.status_name.c_str(), waiting);
  return line;
}

std::string safetyText(const core::RobotStatus& s) {
  if (s.faults.empty()) return "Safe: no fault latched; " + s.sensor_health;
  std::string text = "FAULT";
  for (const core::FaultReport& f : s.faults) text += "  |  " + f.cause_name + ": " + f.detail;
  return text + "  (reset when the cause is gone)";
}

std::string torchText(const core::RobotStatus& s) {
  char line[256];
  std::snprintf(line, sizeof line,
                "Flame %s   LPG %s  preheat O2 %s  cutting O2 %s   O2 %.2f/%.2f bar  LPG "
                "%.2f/%.2f bar   thickness %.1f mm",
                s.flame ? "ON" : "off", s.lpg_valve ? "open" : "shut",
                s.preheat_oxygen_valve ? "open" : "shut", s.cutting_oxygen_valve ? "open" : "shut",
                s.oxygen_bar, s.oxygen_setpoint_bar, s.lpg_bar, s.lpg_setpoint_bar,
                s.thickness_m * 1000.0);
  return line;
}

}  // namespace apscr::widgets::model
