#pragma once

#include "apscr/core/robot_enums.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apscr::core {

/// One latched fault as the station sees it.
struct FaultReport {
  FaultCause cause = FaultCause::BehaviorFailed;  ///< its name: faultCauseName(cause)
  std::string detail;
  std::int64_t at_ns = 0;
};

/// The controller's state as it goes out on the link (apscr_robot_state, 10 Hz): behavior and
/// procedure, torch and gas, safety. Enumerations are core's (robot_enums.hpp); on the wire they
/// travel as their stable values with their names beside them, so a reader needs no table.
struct RobotStatus {
  static constexpr std::size_t kMaxFaults = 8;
  static constexpr std::size_t kCommandKinds = 11;
  std::int64_t stamp_ns = 0;  ///< the robot's (plant's) clock
  Mode mode = Mode::Idle;
  ProcedureStatus status = ProcedureStatus::NotStarted;
  std::optional<BehaviorId> behavior;  ///< none between behaviors and outside the procedure
  std::string step;
  int step_index = 0;
  int step_count = 0;
  double behavior_elapsed_s = 0.0;
  double step_elapsed_s = 0.0;
  double step_timeout_s = -1.0;
  int cut = 0;
  int cuts = 0;
  int cuts_done = 0;
  /// The operator's Moving Forward after preheat, or the release of the move to the next cut
  /// (confirm each move only), or nothing.
  Awaiting awaiting = Awaiting::Nothing;
  std::string note;
  // Torch and gas.
  bool flame = false;
  bool torch_lit = false;
  bool lpg_valve = false;
  bool preheat_oxygen_valve = false;
  bool cutting_oxygen_valve = false;
  bool master_shutoff = false;
  double oxygen_bar = 0.0;
  double lpg_bar = 0.0;
  double oxygen_setpoint_bar = 0.0;
  double lpg_setpoint_bar = 0.0;
  double thickness_m = 0.0;  ///< 0 until measured
  double boom_extension_m = 0.0;
  double derrick_height_m = 0.0;
  double torch_gap_m = 0.0;
  // Safety.
  std::string sensor_health;  ///< "all 25 sensors valid", or which are invalid or stale
  std::vector<FaultReport> faults;
  /// Per command kind (core::CommandKind): empty when accepted now, else why not.
  std::array<std::string, kCommandKinds> command_blockers;
  // Teleoperation.
  std::string control_holder;  ///< manual mode: the station obeyed; empty: none
  bool deadman_held = false;
  double drive_command_mps = 0.0;  ///< commanded now, after the supervisor
  double drive_speed_mps = 0.0;    ///< measured
  std::uint32_t teleop_ignored = 0;
  // Cut plan.
  int pieces = 0;
  double piece_mass_t = 0.0;
  double plan_total_s = 0.0;
  bool plan_fits = true;
  std::string plan_warning;
  /// World x of each planned cut, in driving order (at most kMaxCuts travel).
  std::vector<double> cut_x_m;
  bool start_sequence = true;         ///< the behavior is in the start sequence (else a cut's)
  int sequence_index = 0;             ///< the behavior's place in its sequence
  double procedure_elapsed_s = -1.0;  ///< since the autonomous procedure started; -1 before
  /// What positions the robot along the fence: "fused pose", or "travel encoder (why)".
  std::string positioning;
  double position_m = 0.0;  ///< the robot origin's x the procedure goes by
  /// The robot configuration's "confirm each move": each move to the next cut waits for the
  /// operator's release-move (else the robot moves on by itself, as the source's does).
  bool confirm_each_move = false;
  static constexpr std::size_t kMaxCuts = 32;
};

}  // namespace apscr::core
