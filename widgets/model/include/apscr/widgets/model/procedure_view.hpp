#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/core/time.hpp"

#include <optional>
#include <string>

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

}  // namespace apscr::widgets::model
