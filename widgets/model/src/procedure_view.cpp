#include "apscr/widgets/model/procedure_view.hpp"

#include "apscr/core/text.hpp"
#include "apscr/widgets/model/shown_names.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apscr::widgets::model {

CommandOffer commandOffer(const std::optional<core::RobotStatus>& state, bool state_fresh,
                          bool link_up, core::CommandKind kind) {
  if (!link_up) return {false, text::translate("Commands", "the link to the robot is down")};
  if (!state) return {false, text::translate("Commands", "waiting for the robot's state")};
  if (!state_fresh) return {false, text::translate("Commands", "the robot's state is stale")};
  const auto i = static_cast<std::size_t>(kind);
  if (i >= state->command_blockers.size())
    return {false, text::translate("Commands", "unknown command")};
  const std::string& blocker = state->command_blockers[i];
  if (!blocker.empty()) return {false, blocker};
  return {true, {}};
}

std::string procedureText(const core::RobotStatus& s) {
  const std::string status = shownProcedureStatus(s.status);
  if (!s.behavior) {
    return s.note.empty() ? text::arg(text::translate("Procedure", "Mode %1, procedure %2"),
                                      {shownMode(s.mode), status})
                          : text::arg(text::translate("Procedure", "Mode %1, procedure %2: %3"),
                                      {shownMode(s.mode), status, s.note});
  }
  char timer[64];
  if (s.step_timeout_s >= 0.0) {
    std::snprintf(timer, sizeof timer, "%.0f / %.0f s", s.step_elapsed_s, s.step_timeout_s);
  } else {
    std::snprintf(timer, sizeof timer, "%.0f s", s.step_elapsed_s);
  }
  const std::string waiting =
      s.awaiting == core::Awaiting::MovingForward
          ? "   " + text::translate("Procedure", ">> PREHEAT OK? MOVING FORWARD <<")
      : s.awaiting == core::Awaiting::ReleaseMove
          ? "   " + text::translate("Procedure", ">> RELEASE THE MOVE? <<")
          : std::string();
  // The behavior's name is the source document's identifier: never translated.
  return text::arg(text::translate("Procedure", "Cut %1 of %2  %3  step %4/%5: %6 (%7)  [%8]%9"),
                   {std::to_string(s.cut), std::to_string(s.cuts), core::behaviorName(*s.behavior),
                    std::to_string(s.step_index + 1), std::to_string(s.step_count), s.step, timer,
                    status, waiting});
}

std::string safetyText(const core::RobotStatus& s) {
  if (s.faults.empty())
    return text::arg(text::translate("Safety", "Safe: no fault latched; %1"), {s.sensor_health});
  std::string faults;
  for (const core::FaultReport& f : s.faults)
    faults += "  |  " + shownFaultCause(f.cause) + ": " + f.detail;
  return text::arg(text::translate("Safety", "FAULT%1  (reset when the cause is gone)"), {faults});
}

std::string torchText(const core::RobotStatus& s) {
  // A pressure the robot could not read shows as invalid, never as a number.
  const auto number = [](const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return std::string(b);
  };
  const auto bar = [&](double v) {
    if (!std::isfinite(v)) return text::translate("Torch", "invalid");
    return number("%.2f", v);
  };
  const auto valve = [](bool open) {
    return open ? text::translate("Torch", "open") : text::translate("Torch", "shut");
  };
  return text::arg(
      text::translate("Torch",
                      "Flame %1   LPG %2  preheat O2 %3  cutting O2 %4   O2 %5/%6 bar  LPG %7/%8 "
                      "bar   thickness %9 mm"),
      {s.flame ? text::translate("Torch", "ON") : text::translate("Torch", "off"),
       valve(s.lpg_valve), valve(s.preheat_oxygen_valve), valve(s.cutting_oxygen_valve),
       bar(s.oxygen_bar), number("%.2f", s.oxygen_setpoint_bar), bar(s.lpg_bar),
       number("%.2f", s.lpg_setpoint_bar), number("%.1f", s.thickness_m * 1000.0)});
}

std::vector<ProcedureRow> procedureRows(const core::RobotStatus& st,
                                        const std::vector<core::BehaviorId>& start,
                                        const std::vector<core::BehaviorId>& cut) {
  std::vector<ProcedureRow> rows;
  const bool finished = st.status == core::ProcedureStatus::Finished;
  const bool started =
      st.procedure_elapsed_s >= 0.0 && st.status != core::ProcedureStatus::NotStarted;
  const std::string cut_label =
      text::arg(text::translate("Procedure", "Cut %1"), {std::to_string(std::max(1, st.cut))});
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
        r.detail = text::arg(
            text::translate("Procedure", "step %1/%2: %3 (%4)"),
            {std::to_string(st.step_index + 1), std::to_string(st.step_count), st.step, timer});
        if (st.status != core::ProcedureStatus::Running)
          r.detail += " [" + shownProcedureStatus(st.status) + "]";
        if (st.awaiting == core::Awaiting::MovingForward)
          r.detail +=
              " - " + text::translate("Procedure", "waits for Moving Forward (preheat OK?)");
        if (st.awaiting == core::Awaiting::ReleaseMove)
          r.detail += " - " + text::translate("Procedure", "waits for the release of the move");
      }
      rows.push_back(std::move(r));
    }
  };
  add(start, text::translate("Procedure", "Start"), started && st.start_sequence,
      started && !st.start_sequence);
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
    text = text::translate("Procedure", "No cut plan yet (the strip is measured first)");
  } else {
    char mass[32];
    std::snprintf(mass, sizeof mass, "%.1f", st.piece_mass_t);
    text = text::arg(text::translate("Procedure", "Cut %1 of %2, %3 done; %4 pieces of %5 t"),
                     {std::to_string(std::min(st.cut, st.cuts)), std::to_string(st.cuts),
                      std::to_string(st.cuts_done), std::to_string(st.pieces), mass});
  }
  if (st.procedure_elapsed_s >= 0.0) {
    text += " · " + text::arg(text::translate("Procedure", "%1 used of %2"),
                              {clockText(st.procedure_elapsed_s), clockText(budget_s)});
    if (st.procedure_elapsed_s > budget_s)
      text += " " + text::translate("Procedure", "(OVER THE HOUR)");
  }
  if (st.cuts > 0) {
    text +=
        " · " + (st.plan_fits ? text::arg(text::translate("Procedure", "plan %1, fits"),
                                          {clockText(st.plan_total_s)})
                              : text::arg(text::translate("Procedure", "plan %1, does not fit: %2"),
                                          {clockText(st.plan_total_s), st.plan_warning}));
  }
  return text;
}

}  // namespace apscr::widgets::model
