#include "apscr/core/robot_enums.hpp"

#include <array>
#include <cstddef>

namespace apscr::core {
namespace {

constexpr std::array<std::string_view, kBehaviorCount> kBehaviorNames = {
    "SelfWalkThrough",
    "CheckDistance10cm",
    "InitialAlignmentWithLane",
    "MeasureDepthOfPoorStrip",
    "SetStartingPosition4Cutting",
    "SettingCuttingParameter",
    "StartFiring",
    "Preheating4Cutting",
    "SetFinishingPosition4Cutting",
    "MovingNextCuttingPosition",
    "CheckSensorStatus4Navigation",
    "CheckSensorStatus4Cutting"};

constexpr std::array<std::string_view, kFaultCauseCount> kCauseNames = {"emergency-stop",
                                                                        "flame-lost",
                                                                        "backfire",
                                                                        "ignition-failed",
                                                                        "obstacle",
                                                                        "fence-distance",
                                                                        "sensor-invalid",
                                                                        "sensor-stale",
                                                                        "link-lost",
                                                                        "drive-while-lit",
                                                                        "ignition-refused",
                                                                        "thickness-refused",
                                                                        "tilt",
                                                                        "stuck-valve",
                                                                        "pressure-drop",
                                                                        "timeout",
                                                                        "behavior-failed",
                                                                        "ignition-lockout",
                                                                        "position-disagreement"};

}  // namespace

std::string_view modeName(Mode mode) {
  switch (mode) {
    case Mode::Idle: return "idle";
    case Mode::Autonomous: return "autonomous";
    case Mode::Manual: return "manual";
  }
  return "unknown";
}

std::string_view procedureStatusName(ProcedureStatus status) {
  switch (status) {
    case ProcedureStatus::NotStarted: return "not started";
    case ProcedureStatus::Running: return "running";
    case ProcedureStatus::Paused: return "paused";
    case ProcedureStatus::Halted: return "halted";
    case ProcedureStatus::Aborted: return "aborted";
    case ProcedureStatus::Finished: return "finished";
    case ProcedureStatus::Refused: return "refused";
  }
  return "unknown";
}

std::string_view behaviorName(BehaviorId id) {
  const auto i = static_cast<std::size_t>(id);
  return i < kBehaviorNames.size() ? kBehaviorNames[i] : std::string_view{"unknown"};
}

std::optional<BehaviorId> parseBehaviorName(std::string_view name) {
  for (std::size_t i = 0; i < kBehaviorNames.size(); ++i) {
    if (kBehaviorNames[i] == name) return static_cast<BehaviorId>(i);
  }
  return std::nullopt;
}

std::string_view awaitingName(Awaiting awaiting) {
  switch (awaiting) {
    case Awaiting::Nothing: return "nothing";
    case Awaiting::MovingForward: return "moving-forward";
    case Awaiting::ReleaseMove: return "release-move";
  }
  return "unknown";
}

std::string_view faultCauseName(FaultCause cause) {
  const auto i = static_cast<std::size_t>(cause);
  return i < kCauseNames.size() ? kCauseNames[i] : std::string_view{"unknown"};
}

}  // namespace apscr::core
