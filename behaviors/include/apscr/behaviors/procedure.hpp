#pragma once

#include "apscr/behaviors/cut_plan.hpp"
#include "apscr/behaviors/cutting_tables.hpp"
#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/robot_enums.hpp"
#include "apscr/core/time.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::behaviors {

// The twelve behaviors and what the robot awaits are core's (shared with the link and the
// station).
using core::Awaiting;
using core::awaitingName;
using core::BehaviorId;
using core::behaviorName;
using core::kBehaviorCount;
using core::parseBehaviorName;

/// Tuning of the procedure's behaviors and primitive actions: every constant lives here.
struct ProcedureOptions {
  double fence_target_m = 0.10;  ///< CheckDistance10cm: the source's 10 cm to the fence
  double fence_tolerance_m = 0.005;
  double fence_sensor_baseline_m = 1.2;  ///< front-to-rear distance of the two fence sensors
  double align_tolerance_rad = 0.0035;   ///< 0.2 degrees
  double steer_gain_per_s = 1.0;
  double max_lateral_speed_mps = 0.02;
  double max_yaw_rate_radps = 0.02;
  core::Duration settle = std::chrono::milliseconds(500);  ///< a condition holds this long
  double travel_speed_mps = 0.25;  ///< along the fence between cutting positions
  double approach_gain_per_s = 1.0;
  double creep_speed_mps = 0.02;
  double arrive_tolerance_m = 0.005;
  double boom_search_speed_mps = 0.05;  ///< extending toward the strip edge
  double boom_travel_speed_mps = 0.2;   ///< parking and returning
  double derrick_speed_mps = 0.05;
  double position_gain_per_s = 2.0;  ///< boom and derrick position loops
  double travel_height_m = 0.40;     ///< torch holder height for travel and parking
  double holder_below_top_m = 0.02;
  double derrick_min_m = 0.0;  ///< the holder's lowest height (on the conveyor rollers)  ///<
                               ///< holder height under the strip top to feel its edge
  double torch_gap_m = 0.008;  ///< torch tip to strip surface while preheating/cutting
  double gap_tolerance_m = 0.002;
  double max_boom_extension_m = 3.3;  ///< with the base offset: the 3.8 m reach
  core::Duration thickness_sample = std::chrono::seconds(1);  ///< the depth averages this long
  double oxygen_tolerance_bar = 0.2;  ///< SettingCuttingParameter: pressures settled
  double lpg_settle_margin_bar = 0.0;
  /// How long the robot waits for Moving Forward after preheat.
  core::Duration preheat_confirm_timeout = std::chrono::seconds(300);
  /// "Confirm each move": the robot waits for the operator's release-move before each move
  /// to the next cutting position. Off, as the source has it: that move is autonomous.
  bool confirm_each_move = false;
  double tip_angle_per_tip_rad = 0.7854;  ///< the tip turret: 45 degrees per tip
  double tip_tolerance_rad = 0.01;
};

/// Everything the procedure knows between ticks. Plain data, copyable, so a controller can be
/// copied (the exhaustive check branches from copies).
struct ProcedureData {
  StripSpec strip;
  CutPlanOptions plan_options;
  /// The robot origin's x along the fence this tick (Positioning: the fused pose, else the
  /// travel encoder): what the plan and the travel to each cut go by.
  double position_m = 0.0;
  std::optional<CutPlan> plan;
  int cut_index = 0;  ///< index into plan->cut_x_m of the cut being worked on
  std::optional<double> measured_thickness_m;
  std::optional<CuttingParameters> parameters;
  double thickness_sum_m = 0.0;
  int thickness_count = 0;
  bool moving_forward_given = false;  ///< the operator's go after this cut's preheat
  bool move_released = false;         ///< confirm each move: the next move is released
  bool cut_started = false;           ///< cutting oxygen opened in this cut
  double cut_end_extension_m = 0.0;   ///< farthest boom extension cut so far in this cut
  double edge_extension_m = 0.0;      ///< boom extension where the strip edge was felt
  std::optional<core::SteadyTime> condition_since;  ///< for "holds for settle"
  Awaiting awaiting = Awaiting::Nothing;
  std::string note;  ///< the last notable thing the procedure decided, for the event log
  /// Seconds the supervisor's purge after unburnt gas still runs (0: none): StartFiring waits
  /// it out before it opens the gas again.
  double purge_remaining_s = 0.0;
};

/// What a primitive action's step returns.
enum class Outcome : std::uint8_t { Running, Success, Failure };
struct StepResult {
  Outcome outcome = Outcome::Running;
  std::string reason;    ///< for Failure: what went wrong
  bool refusal = false;  ///< a refusal (thickness) rather than a malfunction
  static StepResult running() { return {}; }
  static StepResult success() { return {Outcome::Success, {}, false}; }
  static StepResult failure(std::string why) { return {Outcome::Failure, std::move(why), false}; }
};

/// One tick as a primitive action sees it.
struct TickContext {
  const SensorFrame& in;
  ActuatorCommand& out;
  core::SteadyTime now;
  double step_elapsed_s;
  ProcedureData& data;
  const ProcedureOptions& options;
  const CuttingTables& tables;
};

/// A primitive action: a named step with its own timer and timeout (the source: "every
/// primitive action module has its own timer"). Plain function pointers keep behaviors
/// stateless; their state lives in ProcedureData.
struct PrimitiveAction {
  std::string_view name;
  /// Seconds this step may take; negative = no limit (waiting for the operator).
  double (*timeout_s)(const ProcedureData&, const ProcedureOptions&);
  StepResult (*step)(TickContext&);
};

/// A behavior: its primitive actions in order.
struct BehaviorSpec {
  BehaviorId id;
  std::span<const PrimitiveAction> actions;
};
[[nodiscard]] BehaviorSpec behaviorSpec(BehaviorId id);

/// The guards that run every tick beside the behaviors of navigation and of cutting (the
/// CheckSensorStatus behaviors once their pre-check has passed): the empty string when all is
/// well, else what is wrong.
[[nodiscard]] std::string navigationSensorProblem(const SensorFrame& in);
[[nodiscard]] std::string cuttingSensorProblem(const SensorFrame& in, const ProcedureData& data);

/// The order of behaviors: the start sequence (once) and the steps of one cut.
[[nodiscard]] std::span<const BehaviorId> startSequence();
[[nodiscard]] std::span<const BehaviorId> cutSequence();

}  // namespace apscr::behaviors
