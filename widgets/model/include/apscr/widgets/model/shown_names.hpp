#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/robot_enums.hpp"
#include "apscr/core/robot_events.hpp"
#include "apscr/core/sensor_health.hpp"
#include "apscr/widgets/model/command_tracker.hpp"

#include <string>

// The robot's enumerations as the station shows them to a person, in the operator's language
// (text::translate): in English exactly what core's *Name functions say, which stay the names
// of the wire, of files, of alarm keys and of the command line. Behavior names are the source
// document's identifiers and are shown as they are (core::behaviorName).
// presenter/shown_names.hpp offers these in apscr::presenter too.
namespace apscr::widgets::model {

/// "idle", "autonomous", "manual" (core::modeName).
[[nodiscard]] std::string shownMode(core::Mode mode);
/// "not started", "running", ... (core::procedureStatusName).
[[nodiscard]] std::string shownProcedureStatus(core::ProcedureStatus status);
/// "nothing", "moving-forward", "release-move" (core::awaitingName).
[[nodiscard]] std::string shownAwaiting(core::Awaiting awaiting);
/// "emergency-stop", "flame-lost", ... (core::faultCauseName).
[[nodiscard]] std::string shownFaultCause(core::FaultCause cause);
/// "release-move", "moving-forward", "pause", ... (core::commandKindName).
[[nodiscard]] std::string shownCommandKind(core::CommandKind kind);
/// "ok", "invalid", "stale", "no data" (core::sensorStateName).
[[nodiscard]] std::string shownSensorState(core::SensorState state);
/// "fault", "command", "behavior", "mode", "simulator" (core::robotEventKindName).
[[nodiscard]] std::string shownRobotEventKind(core::RobotEventKind kind);
/// "pending", "accepted", ..., "NOT SENT" (commandStateName).
[[nodiscard]] std::string shownCommandState(CommandState state);

}  // namespace apscr::widgets::model
