#include "apscr/widgets/model/procedure_view.hpp"

#include <algorithm>
#include <cmath>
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
  const std::string status(core::procedureStatusName(s.status));
  if (!s.behavior) {
    std::snprintf(line, sizeof line, "Mode %s, procedure %s%s%s",
                  std::string(core::modeName(s.mode)).c_str(), status.c_str(),
                  s.note.empty() ? "" : ": ", s.note.c_str());
    return line;
  }
  char timer[64];
  if (s.step_timeout_s >= 0.0) {
    std::snprintf(timer, sizeof timer, "%.0f / %.0f s", s.step_elapsed_s, s.step_timeout_s);
  } else {
    std::snprintf(timer, sizeof timer, "%.0f s", s.step_elapsed_s);
  }
  const char* waiting = s.awaiting == core::Awaiting::MovingForward
                            ? "   >> PREHEAT OK? MOVING FORWARD <<"
                        : s.awaiting == core::Awaiting::ReleaseMove ? "   >> RELEASE THE MOVE? <<"
                                                                    : "";
  std::snprintf(line, sizeof line, "Cut %d of %d  %s  step %d/%d: %s (%s)  [%s]%s", s.cut, s.cuts,
                std::string(core::behaviorName(*s.behavior)).c_str(), s.step_index + 1,
                s.step_count, s.step.c_str(), timer, status.c_str(), waiting);
  return line;
}

std::string safetyText(const core::RobotStatus& s) {
  if (s.faults.empty()) return "Safe: no fault latched; " + s.sensor_health;
  std::string text = "FAULT";
  for (const core::FaultReport& f : s.faults)
    text += "  |  " + std::string(core::faultCauseName(f.cause)) + ": " + f.detail;
  return text + "  (reset when the cause is gone)";
}

std::string torchText(const core::RobotStatus& s) {
  // A pressure the robot could not read shows as invalid, never as a number.
  const auto bar = [](double v) {
    char b[32];
    if (!std::isfinite(v)) return std::string("invalid");
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  char line[256];
  std::snprintf(line, sizeof line,
                "Flame %s   LPG %s  preheat O2 %s  cutting O2 %s   O2 %s/%.2f bar  LPG "
                "%s/%.2f bar   thickness %.1f mm",
                s.flame ? "ON" : "off", s.lpg_valve ? "open" : "shut",
                s.preheat_oxygen_valve ? "open" : "shut", s.cutting_oxygen_valve ? "open" : "shut",
                bar(s.oxygen_bar).c_str(), s.oxygen_setpoint_bar, bar(s.lpg_bar).c_str(),
                s.lpg_setpoint_bar, s.thickness_m * 1000.0);
  return line;
}

std::vector<ProcedureRow> procedureRows(const core::RobotStatus& st,
                                        const std::vector<core::BehaviorId>& start,
                                        const std::vector<core::BehaviorId>& cut) {
  std::vector<ProcedureRow> rows;
  const bool finished = st.status == core::ProcedureStatus::Finished;
  const bool started =
      st.procedure_elapsed_s >= 0.0 && st.status != core::ProcedureStatus::NotStarted;
  const std::string cut_label = "Cut " + std::to_string(std::max(1, st.cut));
  const auto add = [&](const std::vector<core::BehaviorId>& ids, const std::string& label,
                       bool this_sequence, bool sequence_done) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      ProcedureRow r{label, std::string(core::behaviorName(ids[i])), StepState::Next, {}, -1.0};
      const auto index = static_cast<std::size_t>(std::max(0, st.sequence_index));
      if (finished || sequence_done || (this_sequence && i < index)) {
        r.state = StepState::Done;
      } else if (this_sequence && i == index && started && st.behavior == ids[i]) {
        r.state = StepState::Current;
        char timer[64];
        if (st.step_timeout_s > 0.0) {
          std::snprintf(timer, sizeof timer, "%.0f / %.0f s", st.step_elapsed_s, st.step_timeout_s);
          r.progress = std::clamp(st.step_elapsed_s / st.step_timeout_s, 0.0, 1.0);
        } else {
          std::snprintf(timer, sizeof timer, "%.0f s", st.step_elapsed_s);
        }
        r.detail = "step " + std::to_string(st.step_index + 1) + "/" +
                   std::to_string(st.step_count) + ": " + st.step + " (" + timer + ")";
        if (st.status != core::ProcedureStatus::Running)
          r.detail += " [" + std::string(core::procedureStatusName(st.status)) + "]";
        if (st.awaiting == core::Awaiting::MovingForward)
          r.detail += " - waits for Moving Forward (preheat OK?)";
        if (st.awaiting == core::Awaiting::ReleaseMove)
          r.detail += " - waits for the release of the move";
      }
      rows.push_back(std::move(r));
    }
  };
  add(start, "Start", started && st.start_sequence, started && !st.start_sequence);
  add(cut, cut_label, started && !st.start_sequence, false);
  return rows;
}

std::string clockText(double seconds) {
  const auto s = static_cast<long long>(std::max(0.0, seconds) + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
  }
  return text;
}

std::string planText(const core::RobotStatus& st, double budget_s) {
  std::string text;
  if (st.cuts <= 0) {
    text = "No cut plan yet (the strip is measured first)";
  } else {
    text = "Cut " + std::to_string(std::min(st.cut, st.cuts)) + " of " + std::to_string(st.cuts) +
           ", " + std::to_string(st.cuts_done) + " done; " + std::to_string(st.pieces) + " pieces";
    char mass[32];
    std::snprintf(mass, sizeof mass, " of %.1f t", st.piece_mass_t);
    text += mass;
  }
  if (st.procedure_elapsed_s >= 0.0) {
    text += " · " + clockText(st.procedure_elapsed_s) + " used of " + clockText(budget_s);
    if (st.procedure_elapsed_s > budget_s) text += " (OVER THE HOUR)";
  }
  if (st.cuts > 0) {
    text += " · plan " + clockText(st.plan_total_s) +
            (st.plan_fits ? ", fits" : ", does not fit: " + st.plan_warning);
  }
  return text;
}

}  // namespace apscr::widgets::model
