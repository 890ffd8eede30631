#include "apscr/widgets/model/shown_names.hpp"

#include "apscr/core/text.hpp"

namespace apscr::widgets::model {

// Each case the English of core's name function, word for word (a test compares them).

std::string shownMode(core::Mode mode) {
  switch (mode) {
    case core::Mode::Idle: return text::translate("Robot", "idle");
    case core::Mode::Autonomous: return text::translate("Robot", "autonomous");
    case core::Mode::Manual: return text::translate("Robot", "manual");
  }
  return text::translate("Robot", "unknown");
}

std::string shownProcedureStatus(core::ProcedureStatus status) {
  using core::ProcedureStatus;
  switch (status) {
    case ProcedureStatus::NotStarted: return text::translate("Procedure", "not started");
    case ProcedureStatus::Running: return text::translate("Procedure", "running");
    case ProcedureStatus::Paused: return text::translate("Procedure", "paused");
    case ProcedureStatus::Halted: return text::translate("Procedure", "halted");
    case ProcedureStatus::Aborted: return text::translate("Procedure", "aborted");
    case ProcedureStatus::Finished: return text::translate("Procedure", "finished");
    case ProcedureStatus::Refused: return text::translate("Procedure", "refused");
  }
  return text::translate("Procedure", "unknown");
}

std::string shownAwaiting(core::Awaiting awaiting) {
  switch (awaiting) {
    case core::Awaiting::Nothing: return text::translate("Procedure", "nothing");
    case core::Awaiting::MovingForward: return text::translate("Procedure", "moving-forward");
    case core::Awaiting::ReleaseMove: return text::translate("Procedure", "release-move");
  }
  return text::translate("Procedure", "unknown");
}

std::string shownFaultCause(core::FaultCause cause) {
  using core::FaultCause;
  switch (cause) {
    case FaultCause::EmergencyStop: return text::translate("Faults", "emergency-stop");
    case FaultCause::FlameLost: return text::translate("Faults", "flame-lost");
    case FaultCause::Backfire: return text::translate("Faults", "backfire");
    case FaultCause::IgnitionFailed: return text::translate("Faults", "ignition-failed");
    case FaultCause::Obstacle: return text::translate("Faults", "obstacle");
    case FaultCause::FenceDistance: return text::translate("Faults", "fence-distance");
    case FaultCause::SensorInvalid: return text::translate("Faults", "sensor-invalid");
    case FaultCause::SensorStale: return text::translate("Faults", "sensor-stale");
    case FaultCause::LinkLost: return text::translate("Faults", "link-lost");
    case FaultCause::DriveWhileLit: return text::translate("Faults", "drive-while-lit");
    case FaultCause::IgnitionRefused: return text::translate("Faults", "ignition-refused");
    case FaultCause::ThicknessRefused: return text::translate("Faults", "thickness-refused");
    case FaultCause::Tilt: return text::translate("Faults", "tilt");
    case FaultCause::StuckValve: return text::translate("Faults", "stuck-valve");
    case FaultCause::PressureDrop: return text::translate("Faults", "pressure-drop");
    case FaultCause::Timeout: return text::translate("Faults", "timeout");
    case FaultCause::BehaviorFailed: return text::translate("Faults", "behavior-failed");
    case FaultCause::IgnitionLockout: return text::translate("Faults", "ignition-lockout");
    case FaultCause::PositionDisagreement:
      return text::translate("Faults", "position-disagreement");
  }
  return text::translate("Faults", "unknown");
}

std::string shownCommandKind(core::CommandKind kind) {
  using core::CommandKind;
  switch (kind) {
    case CommandKind::ReleaseMove: return text::translate("Commands", "release-move");
    case CommandKind::MovingForward: return text::translate("Commands", "moving-forward");
    case CommandKind::Pause: return text::translate("Commands", "pause");
    case CommandKind::Resume: return text::translate("Commands", "resume");
    case CommandKind::Abort: return text::translate("Commands", "abort");
    case CommandKind::Reset: return text::translate("Commands", "reset");
    case CommandKind::AutonomousMode: return text::translate("Commands", "autonomous-mode");
    case CommandKind::ManualMode: return text::translate("Commands", "manual-mode");
    case CommandKind::TakeControl: return text::translate("Commands", "take-control");
    case CommandKind::ReleaseControl: return text::translate("Commands", "release-control");
    case CommandKind::EmergencyStop: return text::translate("Commands", "emergency-stop");
  }
  return text::translate("Commands", "unknown");
}

std::string shownSensorState(core::SensorState state) {
  switch (state) {
    case core::SensorState::Ok: return text::translate("Sensors", "ok");
    case core::SensorState::Invalid: return text::translate("Sensors", "invalid");
    case core::SensorState::Stale: return text::translate("Sensors", "stale");
    case core::SensorState::NoData: return text::translate("Sensors", "no data");
  }
  return text::translate("Sensors", "unknown");
}

std::string shownRobotEventKind(core::RobotEventKind kind) {
  using core::RobotEventKind;
  switch (kind) {
    case RobotEventKind::Fault: return text::translate("EventLog", "fault");
    case RobotEventKind::Command: return text::translate("EventLog", "command");
    case RobotEventKind::Behavior: return text::translate("EventLog", "behavior");
    case RobotEventKind::Mode: return text::translate("EventLog", "mode");
    case RobotEventKind::Simulator: return text::translate("EventLog", "simulator");
  }
  return text::translate("EventLog", "unknown");
}

std::string shownCommandState(CommandState state) {
  switch (state) {
    case CommandState::Pending: return text::translate("Commands", "pending");
    case CommandState::Accepted: return text::translate("Commands", "accepted");
    case CommandState::Rejected: return text::translate("Commands", "rejected");
    case CommandState::Done: return text::translate("Commands", "done");
    case CommandState::TimedOut: return text::translate("Commands", "timed out");
    case CommandState::NotSent: return text::translate("Commands", "NOT SENT");
  }
  return text::translate("Commands", "unknown");
}

}  // namespace apscr::widgets::model
