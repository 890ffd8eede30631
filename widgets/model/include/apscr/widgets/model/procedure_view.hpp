#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/core/time.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

/// Whether a command button is offered now, and why not.
struct CommandOffer {
  bool enabled = false;
  std::string why;  ///< empty when enabled; otherwise what the operator reads in the tooltip
};

/// The robot decides what it accepts (its published command blockers); the station offers a
/// command only when the link is up, the state is fresh, and the robot would accept it.
[[nodiscard]] CommandOffer commandOffer(const std::optional<core::RobotStatus>& state,
                                        bool state_fresh, bool link_up, core::CommandKind kind);

/// The procedure line of the station: mode, behavior, step with its timer, cut, and what the
/// robot waits for.
[[nodiscard]] std::string procedureText(const core::RobotStatus& state);
/// The safety line: "Safe: no fault latched" or every latched fault with its cause.
[[nodiscard]] std::string safetyText(const core::RobotStatus& state);
/// The torch and gas line: flame, valves, pressures against the setpoints.
[[nodiscard]] std::string torchText(const core::RobotStatus& state);

/// One behavior of the procedure as the procedure panel lists it.
enum class StepState { Done, Current, Next };
struct ProcedureRow {
  std::string sequence;  ///< "Start" or "Cut 2"
  std::string name;      ///< the behavior
  StepState state = StepState::Next;
  std::string detail;      ///< the current one: its step and timer, and why it waits
  double progress = -1.0;  ///< the current step's time against its timeout, 0..1; -1: none
};

/// The procedure's behaviors in order: the start sequence (`start`) then the cut sequence
/// (`cut`) for the cut under way, each done, current or next.
[[nodiscard]] std::vector<ProcedureRow> procedureRows(const core::RobotStatus& state,
                                                      const std::vector<core::BehaviorId>& start,
                                                      const std::vector<core::BehaviorId>& cut);

/// The cut plan against the hour: "Cut 2 of 5, 1 done · 12:40 used of 60:00 · plan 48:00,
/// fits" (or the plan's warning).
[[nodiscard]] std::string planText(const core::RobotStatus& state, double budget_s = 3600.0);

/// "m:ss" (or "h:mm:ss" from an hour on).
[[nodiscard]] std::string clockText(double seconds);

}  // namespace apscr::widgets::model
