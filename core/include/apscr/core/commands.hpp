#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace apscr::core {

/// What an operator can ask the robot to do. The list grows with the procedure; every
/// kind has a stable wire value (see robot_link/README.md).
enum class CommandKind : std::uint8_t {
  /// With the robot configuration's "confirm each move" on: the operator releases the drive
  /// to the next cutting position (otherwise that move is autonomous and this is refused).
  /// Wire value 0 is the old "moving-forward", which was this gate.
  ReleaseMove = 0,
  /// The source's "Moving Forward" (000, section 5): the operator has judged the preheat
  /// right, and the torch travels across the strip (the cutting oxygen opens). Wire value 1
  /// is the old "confirm-preheat", the same act.
  MovingForward = 1,
  Pause = 2,
  Resume = 3,
  Abort = 4,
  Reset = 5,
  AutonomousMode = 6,  ///< start the autonomous cutting procedure from idle
  ManualMode = 7,      ///< teleoperation of base and boom; the sender holds control
  TakeControl = 8,     ///< manual mode: this station takes control from the holder (hand-over)
  ReleaseControl = 9,  ///< manual mode: the holder gives control up; motion stops
  /// Always accepted, whoever sends it and however often: latches an emergency-stop fault
  /// (stop category 0) the moment it arrives; reset clears it.
  EmergencyStop = 10,
};
inline constexpr int kCommandKindCount = 11;

/// Human-readable name, as the station shows it and `apscr send` takes it.
[[nodiscard]] std::string_view commandKindName(CommandKind kind);
/// Parses a name such as "moving-forward"; nullopt for an unknown name.
[[nodiscard]] std::optional<CommandKind> parseCommandKind(std::string_view name);
/// The name a command had before "Moving Forward" became the go after preheat (recordings
/// made before then name kinds so in their text): "confirm-preheat" for MovingForward,
/// "moving-forward" for ReleaseMove, else the current name.
[[nodiscard]] std::string_view legacyCommandKindName(CommandKind kind);
/// Rewrites command names in a text of such a recording ("command: confirm-preheat from ...")
/// into today's names; other text is left as it is.
[[nodiscard]] std::string mapLegacyCommandNames(std::string_view text);

/// One operator command as the robot receives it.
struct OperatorCommand {
  std::string command_id;  ///< unique per command: sender + sequence number
  std::string sender;      ///< the station's identity
  std::uint32_t seq = 0;   ///< per sender, increasing
  CommandKind kind = CommandKind::ReleaseMove;
  std::int64_t sent_ns = 0;  ///< the sender's clock; informative only, never used for timeouts
};

/// One teleoperation sample, sent at a fixed rate (about 20 Hz) while the operator holds the
/// deadman. The robot clamps every value to its own limits and stops when samples stop coming.
struct TeleopCommand {
  std::string sender;
  std::uint32_t seq = 0;
  bool deadman = false;      ///< false: an explicit stop
  double drive_mps = 0.0;    ///< along the fence, + = world +x
  double boom_mps = 0.0;     ///< boom extension rate, + = out over the strip
  double derrick_mps = 0.0;  ///< torch holder height rate, + = up
  std::int64_t sent_ns = 0;  ///< the sender's clock; informative only
};

/// A request to the plant simulator (apscr-onboard --sim only): start one of its faults now,
/// for a while of plant time. Answered like an operator command (a CommandAck under its id).
struct SimFaultRequest {
  std::string command_id;  ///< unique per request, from the same sequence as the commands
  std::string sender;
  std::uint32_t seq = 0;
  std::string fault;        ///< "flame-loss", ... (the simulator's StaticConfig lists them)
  double duration_s = 0.0;  ///< how long the hazard lasts; the latched fault stays
  std::int64_t sent_ns = 0;
  /// The longest a request may ask for, seconds.
  static constexpr double kMaxDurationS = 3600.0;
};

/// "flame-loss for 10 s", as the event log and the station show a request.
[[nodiscard]] std::string simFaultText(const SimFaultRequest& request);

enum class AckResult : std::uint8_t { Accepted = 0, Rejected = 1, Done = 2 };
[[nodiscard]] std::string_view ackResultName(AckResult result);

/// The robot's answer to one command.
struct CommandAck {
  std::string command_id;
  std::string sender;
  std::uint32_t seq = 0;
  AckResult result = AckResult::Rejected;
  std::string reason;  ///< why it was rejected, or what was done; empty only for a plain accept
  std::int64_t robot_ns = 0;  ///< the robot's clock when it answered
  /// Not on the wire: the command repeated one already answered (same sender, a sequence
  /// number not above the last), so it was not executed and is not answered again.
  bool duplicate = false;
};

}  // namespace apscr::core
