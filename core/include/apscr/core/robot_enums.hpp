#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

// The robot's enumerations, shared by the controller, the link, the station and the
// recordings. Their values are stable wire values (robot_link/README.md); each name comes from
// its one function here.
namespace apscr::core {

/// The controller's modes. Per mode (the lifecycle contract, robot_link/README.md): what is
/// honoured and whether the torch may ignite.
enum class Mode : std::uint8_t {
  Idle = 0,        ///< nothing runs; the torch is off; autonomous-mode or manual-mode start
  Autonomous = 1,  ///< the cutting procedure runs; the torch may ignite (through the supervisor)
  Manual = 2,      ///< teleoperation of base and boom within limits; the torch never ignites
};
inline constexpr int kModeCount = 3;
/// "idle", "autonomous", "manual".
[[nodiscard]] std::string_view modeName(Mode mode);

/// Where the autonomous procedure stands.
enum class ProcedureStatus : std::uint8_t {
  NotStarted = 0,
  Running = 1,
  Paused = 2,    ///< by the operator, during travel or alignment only
  Halted = 3,    ///< stopped by a fault; needs reset, then resume
  Aborted = 4,   ///< by the operator; the torch is out
  Finished = 5,  ///< every cut of the plan is done
  Refused = 6,   ///< the strip cannot be cut (too thick); nothing was ignited
};
inline constexpr int kProcedureStatusCount = 7;
/// "not started", "running", ...
[[nodiscard]] std::string_view procedureStatusName(ProcedureStatus status);

/// The twelve task-achieving behaviors of the source (section 3.1).
enum class BehaviorId : std::uint8_t {
  SelfWalkThrough = 0,
  CheckDistance10cm = 1,
  InitialAlignmentWithLane = 2,
  MeasureDepthOfPoorStrip = 3,
  SetStartingPosition4Cutting = 4,
  SettingCuttingParameter = 5,
  StartFiring = 6,
  Preheating4Cutting = 7,
  SetFinishingPosition4Cutting = 8,
  MovingNextCuttingPosition = 9,
  CheckSensorStatus4Navigation = 10,
  CheckSensorStatus4Cutting = 11,
};
inline constexpr int kBehaviorCount = 12;
/// The source's name without the BEHAVIOR_ prefix ("Preheating4Cutting").
[[nodiscard]] std::string_view behaviorName(BehaviorId id);
[[nodiscard]] std::optional<BehaviorId> parseBehaviorName(std::string_view name);

/// What the robot waits for from the operator, if anything: the source's "Moving Forward"
/// after preheat, or (with "confirm each move" on) the release of the move to the next cut.
enum class Awaiting : std::uint8_t { Nothing = 0, MovingForward = 1, ReleaseMove = 2 };
inline constexpr int kAwaitingCount = 3;
/// "nothing", "moving-forward", "release-move".
[[nodiscard]] std::string_view awaitingName(Awaiting awaiting);

/// Why the supervisor stopped the robot.
enum class FaultCause : std::uint8_t {
  EmergencyStop = 0,      ///< e-stop pressed: stop category 0
  FlameLost = 1,          ///< flame gone while gas flows
  Backfire = 2,           ///< flashback arrestor tripped
  IgnitionFailed = 3,     ///< gas open without flame beyond the ignition window
  Obstacle = 4,           ///< an echo inside the stopping distance in the direction of travel
  FenceDistance = 5,      ///< guide-fence distance out of band while driving or burning
  SensorInvalid = 6,      ///< a sensor reports itself invalid
  SensorStale = 7,        ///< a sensor's sample is older than allowed
  LinkLost = 8,           ///< the station's heartbeat is lost while the robot is active
  DriveWhileLit = 9,      ///< base motion was requested while the torch is lit
  IgnitionRefused = 10,   ///< ignition requested without both pressures in range or parameters
  ThicknessRefused = 11,  ///< the strip is thicker than the torch can cut
  Tilt = 12,              ///< inclinometer beyond the limit
  StuckValve = 13,        ///< a valve's feedback disagrees with its command
  PressureDrop = 14,      ///< gas or oxygen pressure left its range while burning
  Timeout = 15,           ///< a primitive action ran out of time
  BehaviorFailed = 16,    ///< a behavior could not do its job (edge not found, ...)
  /// Too many ignition attempts on one cut: a normal reset does not clear it (abort first).
  IgnitionLockout = 17,
  /// The travel encoder and the fused pose disagree beyond their bound (Positioning).
  PositionDisagreement = 18,
};
inline constexpr int kFaultCauseCount = 19;
/// "emergency-stop", "flame-lost", ...
[[nodiscard]] std::string_view faultCauseName(FaultCause cause);

/// A wire value as its enumerator; nullopt for a value the enumeration does not have.
template <typename E, int kCount>
[[nodiscard]] constexpr std::optional<E> enumFromWire(int value) {
  if (value < 0 || value >= kCount) return std::nullopt;
  return static_cast<E>(value);
}
[[nodiscard]] constexpr int toWire(auto value) { return static_cast<int>(value); }

}  // namespace apscr::core
