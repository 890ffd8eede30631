#pragma once

#include "apscr/core/robot_status.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::core {

/// What an operator's event log lists (wire values are stable).
enum class RobotEventKind : std::uint8_t {
  Fault = 0,
  Command = 1,
  Behavior = 2,
  Mode = 3,
  Simulator = 4,  ///< a fault the plant simulator injected on request
};
inline constexpr int kRobotEventKindCount = 5;
[[nodiscard]] std::string_view robotEventKindName(RobotEventKind kind);

/// One entry of the robot's event log (apscr_robot_event).
struct RobotEvent {
  std::int64_t stamp_ns = 0;  ///< the robot's (plant's) clock
  std::uint32_t seq = 0;      ///< per robot, from 1
  RobotEventKind kind = RobotEventKind::Behavior;
  std::string text;  ///< "fault: backfire (...)", "behavior: Preheating4Cutting", ...
};

/// The events between two successive states: a latched fault that was not there, a new
/// behavior, a mode change. `prev` null: the first state (its faults and behavior count).
/// Stamped with `now.stamp_ns`; seq is left 0 for the publisher.
[[nodiscard]] std::vector<RobotEvent> stateEvents(const RobotStatus* prev, const RobotStatus& now);

}  // namespace apscr::core
