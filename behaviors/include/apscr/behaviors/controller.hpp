#pragma once

#include "apscr/behaviors/positioning.hpp"
#include "apscr/behaviors/procedure.hpp"
#include "apscr/behaviors/safety_supervisor.hpp"
#include "apscr/core/commands.hpp"
#include "apscr/core/robot_enums.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace apscr::behaviors {

// The modes and the procedure's status are core's (shared with the link and the station).
using core::Mode;
using core::modeName;
using core::ProcedureStatus;
using core::procedureStatusName;

/// Settings of the controller.
struct ControllerOptions {
  ProcedureOptions procedure;
  SupervisorOptions supervisor;
  core::Duration teleop_timeout = std::chrono::milliseconds(200);  ///< robot clock
  double teleop_max_drive_mps = 0.3;
  double teleop_max_boom_mps = 0.1;
  double teleop_max_derrick_mps = 0.05;
  double teleop_max_accel_mps2 = 0.5;  ///< change of commanded drive speed per second
  StripSpec strip;                     ///< the operator's description; thickness is measured
  CutPlanOptions plan;
  PositioningOptions positioning;
};

/// A snapshot of everything the station shows about the controller.
struct ControllerState {
  Mode mode = Mode::Idle;
  ProcedureStatus status = ProcedureStatus::NotStarted;
  std::optional<BehaviorId> behavior;
  std::string_view step;  ///< the primitive action running
  int step_index = 0;
  int step_count = 0;
  double behavior_elapsed_s = 0.0;
  double step_elapsed_s = 0.0;
  double step_timeout_s = -1.0;  ///< negative: no limit
  bool start_sequence = true;    ///< in the start sequence (else a cut's)
  int sequence_index = 0;        ///< the behavior's place in its sequence
  /// Since the autonomous procedure started (paused time included); negative before.
  double procedure_elapsed_s = -1.0;
  int cut = 0;   ///< 1-based number of the cut worked on; 0 before the plan
  int cuts = 0;  ///< cuts in the plan
  int cuts_done = 0;
  Awaiting awaiting = Awaiting::Nothing;
  bool confirm_each_move = false;  ///< the procedure's policy (ProcedureOptions)
  std::string note;
  bool torch_lit = false;
  std::vector<Fault> faults;
  std::optional<CutPlan> plan;
  std::optional<double> thickness_m;
  std::optional<CuttingParameters> parameters;
  /// For each command kind: empty when it would be accepted now, else why not.
  std::array<std::string, core::kCommandKindCount> command_blockers;
  /// Manual mode: the station whose teleoperation is obeyed (empty: none, after a release).
  std::string control_holder;
  bool deadman_held = false;         ///< a fresh teleoperation sample with the deadman held
  std::uint64_t teleop_ignored = 0;  ///< samples not obeyed: not the holder, stale, wrong mode
  /// Where the robot is along the fence, and what says so.
  double position_m = 0.0;
  PositionSource position_source = PositionSource::TravelEncoder;
  std::string position_fallback;  ///< why the encoder positions it (empty: the fused pose)
};

/// The safety-oriented reactive controller: modes, the autonomous procedure of the twelve
/// behaviors, teleoperation, and the safety supervisor every tick passes through.
/// Single-threaded (the onboard loop). Copyable: the exhaustive check branches from copies.
class Controller {
 public:
  explicit Controller(ControllerOptions options, CuttingTables tables);

  /// One tick: the active behavior (or teleop) asks, the supervisor decides; the result is
  /// what the hardware gets. `link_ok`: the station's heartbeat is fresh.
  [[nodiscard]] ActuatorCommand tick(const SensorFrame& sensors, bool link_ok,
                                     core::SteadyTime now);

  /// Answers one operator command exactly once; a command that does not apply now is
  /// rejected with the reason and changes nothing.
  [[nodiscard]] core::CommandAck handle(const core::OperatorCommand& command, core::SteadyTime now);
  /// Takes one teleoperation sample: obeyed only in manual mode, from the station holding
  /// control, and newer than the last one it sent. Returns false (and counts it) otherwise.
  /// `now` is the robot's clock at arrival: the silence timeout runs from it, never from the
  /// sender's stamp.
  bool teleop(const core::TeleopCommand& command, core::SteadyTime now);
  /// Latches a fault the onboard loop found outside the behaviors (the outputs did not reach
  /// the hardware, the loop itself stalled) exactly as a supervisor rule would: the procedure
  /// halts and every tick writes the safe state until a reset.
  void latchFault(FaultCause cause, std::string detail, core::SteadyTime now);
  /// The localization's newest fused position (none on a robot without one): while it is fresh
  /// and certain it positions the robot, else the travel encoder does (Positioning).
  void setFusedPosition(std::optional<FusedPosition> fused) { positioning_.setFused(fused); }
  [[nodiscard]] const Positioning& positioning() const { return positioning_; }
  /// The station whose teleoperation is obeyed; empty outside manual mode or after a release.
  [[nodiscard]] const std::string& controlHolder() const { return control_holder_; }

  [[nodiscard]] ControllerState state(core::SteadyTime now) const;
  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] ProcedureStatus status() const { return status_; }
  [[nodiscard]] std::optional<BehaviorId> behavior() const;
  /// 1-based cut number the procedure works on (1 during the start sequence).
  [[nodiscard]] int cutNumber() const { return data_.cut_index + 1; }
  [[nodiscard]] const SafetySupervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] const ProcedureData& data() const { return data_; }
  [[nodiscard]] const ControllerOptions& options() const { return options_; }
  /// Why `kind` would be refused now; empty when it would be accepted.
  [[nodiscard]] std::string blocker(core::CommandKind kind) const;
  /// The same for one sender (take-control and release-control depend on who asks).
  [[nodiscard]] std::string blocker(core::CommandKind kind, const std::string& sender) const;

 private:
  void startProcedure(core::SteadyTime now);
  void enterBehavior(std::size_t index, core::SteadyTime now);
  void advance(core::SteadyTime now);
  void runProcedure(const SensorFrame& sensors, ActuatorCommand& out, core::SteadyTime now);
  void runTeleop(ActuatorCommand& out, core::SteadyTime now);
  void halt(core::SteadyTime now);
  [[nodiscard]] SupervisorContext supervisorContext(bool link_ok) const;
  [[nodiscard]] std::span<const BehaviorId> sequence() const;
  [[nodiscard]] bool torchOff() const;

  ControllerOptions options_;
  CuttingTables tables_;
  SafetySupervisor supervisor_;
  Positioning positioning_;
  ProcedureData data_;
  /// The last command accepted per origin (the link's, not the sample's): one at or below its
  /// number is a duplicate (answered with the same acknowledgement) or a replay, never
  /// executed twice. At most kMaxOrigins are remembered (the one silent longest goes, never the
  /// control holder).
  struct Answered {
    std::string origin;
    std::uint32_t seq = 0;
    core::CommandAck ack;
  };
  std::vector<Answered> answered_;
  static constexpr std::size_t kMaxOrigins = 256;
  Mode mode_ = Mode::Idle;
  ProcedureStatus status_ = ProcedureStatus::NotStarted;
  bool in_start_sequence_ = true;
  std::optional<core::SteadyTime> procedure_started_;
  std::size_t behavior_index_ = 0;  ///< into sequence()
  std::size_t step_index_ = 0;      ///< into the behavior's primitive actions
  core::SteadyTime behavior_started_{};
  core::SteadyTime step_started_{};
  std::optional<core::SteadyTime> paused_at_;
  bool navigation_guard_ = false;
  bool cutting_guard_ = false;
  ActuatorCommand held_;  ///< last output: valves and setpoints hold between ticks
  SensorFrame last_sensors_;
  bool last_link_ok_ = false;  // until a tick has seen the station
  core::SteadyTime last_tick_{};
  // Teleoperation.
  std::optional<core::TeleopCommand> teleop_;
  core::SteadyTime teleop_received_{};
  double teleop_drive_mps_ = 0.0;  ///< after the acceleration limit
  /// After a fault or a reset the deadman counts as held only once a sample has released it:
  /// a reset never starts motion, even with the deadman still held.
  bool deadman_rearm_ = false;
  std::string control_holder_;
  std::uint64_t teleop_ignored_ = 0;
  [[nodiscard]] bool deadmanHeld(core::SteadyTime now) const;
  void dropControl();
  // The stages of handle(): why the command is refused (empty: it is not), its own work, and
  // the origin's sequence number remembered once it is accepted.
  [[nodiscard]] std::string refusalReason(const core::OperatorCommand& command,
                                          core::SteadyTime now) const;
  void applyCommand(const core::OperatorCommand& command, core::SteadyTime now,
                    core::CommandAck& ack);
  [[nodiscard]] std::string applyResume(core::SteadyTime now);  ///< returns the ack's reason
  [[nodiscard]] std::string applyAbort();                       ///< returns the ack's reason
  void applyReset(core::SteadyTime now, core::CommandAck& ack);
  [[nodiscard]] std::string applyEmergencyStop(const std::string& sender, core::SteadyTime now);
  void rememberAccepted(const core::OperatorCommand& command, std::vector<Answered>::iterator seen,
                        const core::CommandAck& ack);
};

}  // namespace apscr::behaviors
