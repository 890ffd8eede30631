// The twelve behaviors of the source (section 3.1, Figure 6) as sequences of primitive actions.
// Each step is a plain function of the tick; its state lives in ProcedureData, its timeout in
// the table next to it.
#include "apscr/behaviors/procedure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace apscr::behaviors {
namespace {

std::string fmt(const char* format, double a, double b = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

/// Speed toward a position: proportional, limited.
double toward(double target, double current, double gain, double max_speed) {
  return std::clamp(gain * (target - current), -max_speed, max_speed);
}

/// True once `condition` has held for `time` without a break.
bool heldFor(TickContext& c, bool condition, core::Duration time) {
  if (!condition) {
    c.data.condition_since.reset();
    return false;
  }
  if (!c.data.condition_since) c.data.condition_since = c.now;
  return c.now - *c.data.condition_since >= time;
}

double thickness(const TickContext& c) { return c.data.measured_thickness_m.value_or(0.0); }

/// Derrick rate that holds the torch gap from the gap sensor.
void holdGap(TickContext& c) {
  if (!c.in.torch_gap_m.valid) return;
  c.out.derrick_speed_mps = toward(c.options.torch_gap_m, c.in.torch_gap_m.value,
                                   c.options.position_gain_per_s, c.options.derrick_speed_mps);
}

/// Boom and derrick to a position; true when both are there.
bool moveBoomAndDerrick(TickContext& c, double extension_m, double height_m, double boom_speed) {
  const double ext = c.in.boom_extension_m.value;
  const double h = c.in.derrick_height_m.value;
  c.out.boom_speed_mps = toward(extension_m, ext, c.options.position_gain_per_s, boom_speed);
  c.out.derrick_speed_mps =
      toward(height_m, h, c.options.position_gain_per_s, c.options.derrick_speed_mps);
  return std::abs(extension_m - ext) < 0.005 && std::abs(height_m - h) < 0.003;
}

double fixed(double s) { return s; }
/// The last stretch of the cut, before the strip's far side as described, over which
/// SetFinishingPosition4Cutting looks for the finishing edge.
constexpr double kFinishingApproachM = 0.1;
double noLimit(const ProcedureData&, const ProcedureOptions&) { return -1.0; }

// --- SelfWalkThrough -------------------------------------------------------------------------

StepResult checkEmergencyStop(TickContext& c) {
  if (c.in.emergency_stop.valid && !c.in.emergency_stop.value) return StepResult::success();
  c.data.note = "the emergency stop is pressed or unreadable";
  return StepResult::running();
}

StepResult checkSensorsReport(TickContext& c) {
  for (const SensorField& f : sensorFields(c.in)) {
    if (!f.valid) {
      c.data.note = std::string(f.name) + " reports invalid";
      return StepResult::running();
    }
  }
  return StepResult::success();
}

StepResult checkTorchCold(TickContext& c) {
  const SensorFrame& s = c.in;
  if (s.lpg_valve_open.value || s.preheat_oxygen_valve_open.value ||
      s.cutting_oxygen_valve_open.value || s.master_shutoff_open.value) {
    c.data.note = "a valve reports open before the start";
    return StepResult::running();
  }
  if (s.flame.value) {
    c.data.note = "the flame detector sees a flame before ignition";
    return StepResult::running();
  }
  if (s.backfire.value) {
    c.data.note = "the backfire detector is tripped";
    return StepResult::running();
  }
  if (!s.igniter_arm_home.value) {
    c.data.note = "the igniter arm is not parked";
    return StepResult::running();
  }
  return StepResult::success();
}

StepResult checkLevel(TickContext& c) {
  const double limit = 0.0524;  // 3 degrees: below the supervisor's stop limit
  if (std::abs(c.in.inclinometer_roll_rad.value) < limit &&
      std::abs(c.in.inclinometer_pitch_rad.value) < limit) {
    return StepResult::success();
  }
  c.data.note = fmt("the base is tilted %.1f / %.1f deg", c.in.inclinometer_roll_rad.value * 57.3,
                    c.in.inclinometer_pitch_rad.value * 57.3);
  return StepResult::running();
}

StepResult parkBoom(TickContext& c) {
  return moveBoomAndDerrick(c, 0.0, c.options.travel_height_m, c.options.boom_travel_speed_mps)
             ? StepResult::success()
             : StepResult::running();
}

constexpr PrimitiveAction kSelfWalkThrough[] = {
    {"check the emergency stop is released",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(1.0); }, checkEmergencyStop},
    {"check every sensor reports",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(2.0); }, checkSensorsReport},
    {"check valves closed, no flame, igniter parked",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(2.0); }, checkTorchCold},
    {"check the base stands level",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(2.0); }, checkLevel},
    {"park the boom and raise the torch holder",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(60.0); }, parkBoom},
};

// --- CheckDistance10cm, InitialAlignmentWithLane ------------------------------------------------

StepResult steerToFence(TickContext& c) {
  const double d = 0.5 * (c.in.fence_front_m.value + c.in.fence_rear_m.value);
  const double error = d - c.options.fence_target_m;
  c.out.lateral_speed_mps =
      std::clamp(c.options.steer_gain_per_s * error, -c.options.max_lateral_speed_mps,
                 c.options.max_lateral_speed_mps);
  c.data.note = fmt("fence distance %.3f m", d);
  if (heldFor(c, std::abs(error) < c.options.fence_tolerance_m, c.options.settle)) {
    c.out.lateral_speed_mps = 0.0;
    return StepResult::success();
  }
  return StepResult::running();
}

StepResult alignWithFence(TickContext& c) {
  const double yaw =
      (c.in.fence_rear_m.value - c.in.fence_front_m.value) / c.options.fence_sensor_baseline_m;
  c.out.yaw_rate_radps = std::clamp(-c.options.steer_gain_per_s * yaw,
                                    -c.options.max_yaw_rate_radps, c.options.max_yaw_rate_radps);
  c.data.note = fmt("heading %.2f deg off the fence", yaw * 57.2958);
  if (heldFor(c, std::abs(yaw) < c.options.align_tolerance_rad, c.options.settle)) {
    c.out.yaw_rate_radps = 0.0;
    return StepResult::success();
  }
  return StepResult::running();
}

constexpr PrimitiveAction kCheckDistance10cm[] = {
    {"steer to 10 cm from the fence",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(30.0); }, steerToFence},
};
constexpr PrimitiveAction kInitialAlignment[] = {
    {"turn parallel to the fence",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(30.0); }, alignWithFence},
};

// --- MeasureDepthOfPoorStrip --------------------------------------------------------------------

StepResult sampleThickness(TickContext& c) {
  if (c.step_elapsed_s == 0.0) {
    c.data.thickness_sum_m = 0.0;
    c.data.thickness_count = 0;
  }
  if (c.in.strip_thickness_m.valid) {
    c.data.thickness_sum_m += c.in.strip_thickness_m.value;
    ++c.data.thickness_count;
  }
  if (c.step_elapsed_s >= core::toSeconds(c.options.thickness_sample) &&
      c.data.thickness_count > 0) {
    c.data.measured_thickness_m = c.data.thickness_sum_m / c.data.thickness_count;
    c.data.strip.thickness_m = *c.data.measured_thickness_m;
    c.data.note = fmt("strip thickness %.1f mm", *c.data.measured_thickness_m * 1000.0);
    return StepResult::success();
  }
  return StepResult::running();
}

StepResult checkThicknessAndPlan(TickContext& c) {
  const double t = thickness(c);
  const auto parameters = c.tables.lookup(t);
  if (!parameters) {
    StepResult refused =
        StepResult::failure(parameters.status().message() + "; refused before ignition");
    refused.refusal = true;
    return refused;
  }
  // The cutting parameters follow the thickness measured here: the tip, next, then the
  // pressures of the ignition and the speed of the cut.
  c.data.parameters = parameters.value();
  if (!c.data.plan) {
    auto plan = planCuts(c.data.strip, c.tables, c.data.plan_options, c.data.position_m);
    if (!plan) return StepResult::failure("no cut plan: " + plan.status().message());
    c.data.plan = std::move(plan.value());
    c.data.note = c.data.plan->warning.empty()
                      ? fmt("cut plan: %.0f cuts, about %.0f min",
                            static_cast<double>(c.data.plan->cut_x_m.size()),
                            c.data.plan->estimated_total_s / 60.0)
                      : "cut plan: " + c.data.plan->warning;
  }
  return StepResult::success();
}

// The source (000, section 5): "the first procedure ... is to choose the proper torch tip
// based on the slab thickness": the tip turns as soon as the thickness is known.
StepResult rotateTip(TickContext& c) {
  const double angle = (c.data.parameters->insertion.tip - 1) * c.options.tip_angle_per_tip_rad;
  c.out.torch_tip_angle_rad = angle;
  c.data.note =
      fmt("torch tip %.0f for %.0f mm", c.data.parameters->insertion.tip, thickness(c) * 1000.0);
  return std::abs(c.in.torch_tip_angle_rad.value - angle) < c.options.tip_tolerance_rad
             ? StepResult::success()
             : StepResult::running();
}

constexpr PrimitiveAction kMeasureDepth[] = {
    {"sample the thickness gauge",
     [](const ProcedureData&, const ProcedureOptions& o) {
       return core::toSeconds(o.thickness_sample) + 2.0;
     },
     sampleThickness},
    {"check the thickness against the tables",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(1.0); },
     checkThicknessAndPlan},
    {"choose the torch tip for the thickness and rotate it",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(10.0); }, rotateTip},
};

// --- CheckSensorStatus4Navigation, MovingNextCuttingPosition -------------------------------

StepResult checkNavigationSensors(TickContext& c) {
  const std::string problem = navigationSensorProblem(c.in);
  if (problem.empty()) return StepResult::success();
  c.data.note = problem;
  return StepResult::running();
}

// The source's MovingNextCuttingPosition is autonomous; a plant that wants a person to release
// every move turns on "confirm each move", and then the robot waits here for release-move.
StepResult waitForMoveRelease(TickContext& c) {
  if (!c.options.confirm_each_move || c.data.move_released) {
    c.data.awaiting = Awaiting::Nothing;
    return StepResult::success();
  }
  c.data.awaiting = Awaiting::ReleaseMove;
  c.data.note = "confirm each move: waits for the operator's release-move";
  return StepResult::running();
}

StepResult driveToCut(TickContext& c) {
  const double target = c.data.plan->cut_x_m.at(static_cast<std::size_t>(c.data.cut_index));
  const double to_go = target - c.data.position_m;
  const double magnitude = std::min(
      c.options.travel_speed_mps,
      std::max(c.options.creep_speed_mps, c.options.approach_gain_per_s * std::abs(to_go)));
  if (std::abs(to_go) <= c.options.arrive_tolerance_m) {
    if (std::abs(c.in.drive_speed_mps.value) < 0.005) {
      c.data.move_released = false;
      return StepResult::success();
    }
    return StepResult::running();  // stopped command, wait for the drive to stand still
  }
  c.out.drive_speed_mps = to_go > 0.0 ? magnitude : -magnitude;
  c.data.note = fmt("%.2f m to cut position x = %.2f m", to_go, target);
  return StepResult::running();
}

constexpr PrimitiveAction kCheckNavigation[] = {
    {"check the navigation sensors and the path",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(2.0); },
     checkNavigationSensors},
};
constexpr PrimitiveAction kMovingNext[] = {
    {"release of the move (confirm each move only)", noLimit, waitForMoveRelease},
    {"drive to the next cutting position",
     [](const ProcedureData& d, const ProcedureOptions& o) {
       const double pitch = d.plan ? d.plan->piece_length_m + 2.0 : 62.0;
       return 2.0 * pitch / o.travel_speed_mps + 60.0;
     },
     driveToCut},
};

// --- CheckSensorStatus4Cutting, SetStartingPosition4Cutting --------------------------------

StepResult checkCuttingSensors(TickContext& c) {
  const std::string problem = cuttingSensorProblem(c.in, c.data);
  if (problem.empty()) return StepResult::success();
  c.data.note = problem;
  return StepResult::running();
}

StepResult lowerHolderBesideStrip(TickContext& c) {
  if (c.data.cut_started) return StepResult::success();  // resuming: the torch is on the kerf
  return moveBoomAndDerrick(
             c, c.in.boom_extension_m.value,
             std::max(c.options.derrick_min_m, thickness(c) - c.options.holder_below_top_m),
             c.options.boom_travel_speed_mps)
             ? StepResult::success()
             : StepResult::running();
}

StepResult extendToEdge(TickContext& c) {
  if (c.data.cut_started) {
    // Back to where the kerf ends, never over the cut part with the oxygen on.
    return moveBoomAndDerrick(c, c.data.cut_end_extension_m, thickness(c) + c.options.torch_gap_m,
                              c.options.boom_search_speed_mps)
               ? StepResult::success()
               : StepResult::running();
  }
  if (c.in.roller_switch.value) {
    c.data.edge_extension_m = c.in.boom_extension_m.value;
    c.data.note = fmt("strip edge at boom extension %.3f m", c.data.edge_extension_m);
    return StepResult::success();
  }
  if (c.in.boom_extension_m.value >= c.options.max_boom_extension_m) {
    return StepResult::failure("no strip edge within the boom's reach");
  }
  c.out.boom_speed_mps = c.options.boom_search_speed_mps;
  return StepResult::running();
}

StepResult raiseToGap(TickContext& c) {
  const double height = thickness(c) + c.options.torch_gap_m;
  const double ext = c.data.cut_started ? c.data.cut_end_extension_m : c.data.edge_extension_m;
  return moveBoomAndDerrick(c, ext, height, c.options.boom_search_speed_mps)
             ? StepResult::success()
             : StepResult::running();
}

constexpr PrimitiveAction kCheckCutting[] = {
    {"check the cutting sensors",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(2.0); }, checkCuttingSensors},
};
constexpr PrimitiveAction kSetStarting[] = {
    {"lower the holder beside the strip",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(30.0); },
     lowerHolderBesideStrip},
    {"extend the boom to the strip edge (roller switch)",
     [](const ProcedureData&, const ProcedureOptions& o) {
       return o.max_boom_extension_m / o.boom_search_speed_mps + 10.0;
     },
     extendToEdge},
    {"raise the torch to the cutting gap",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(30.0); }, raiseToGap},
};

// --- StartFiring -----------------------------------------------------------------------------

// Ignition by Table 1 (000, section 5: "ignition procedure is operated based on the table
// explained in the Table 1"): the regulators at the row's pressures before the gas opens.
StepResult setRegulators(TickContext& c) {
  const CuttingParameters& p = *c.data.parameters;
  c.out.master_shutoff = true;
  c.out.oxygen_setpoint_bar = p.insertion.oxygen_bar;
  c.out.lpg_setpoint_bar = p.lpg_setpoint_bar;
  c.data.note = fmt("insertion table: oxygen %.1f bar, LPG %.2f bar", p.insertion.oxygen_bar,
                    p.lpg_setpoint_bar);
  return StepResult::success();
}

StepResult waitForPressures(TickContext& c) {
  const CuttingParameters& p = *c.data.parameters;
  const double o2 = c.in.oxygen_pressure_bar.value;
  const double lpg = c.in.lpg_pressure_bar.value;
  const bool ok = std::abs(o2 - p.insertion.oxygen_bar) < c.options.oxygen_tolerance_bar &&
                  lpg >= p.insertion.lpg_min_bar && lpg <= p.insertion.lpg_max_bar;
  c.data.note = fmt("oxygen %.2f bar, LPG %.2f bar", o2, lpg);
  return heldFor(c, ok, c.options.settle) ? StepResult::success() : StepResult::running();
}

StepResult igniterOut(TickContext& c) {
  c.out.igniter_arm_out = true;
  return c.in.igniter_arm_out.value ? StepResult::success() : StepResult::running();
}

StepResult sparkUntilFlame(TickContext& c) {
  c.out.igniter_arm_out = true;
  c.out.lpg_valve = true;
  c.out.preheat_oxygen_valve = true;
  c.out.spark = true;
  holdGap(c);
  if (heldFor(c, c.in.flame.value, std::chrono::milliseconds(300))) {
    c.out.spark = false;
    return StepResult::success();
  }
  return StepResult::running();
}

StepResult igniterHome(TickContext& c) {
  c.out.igniter_arm_out = false;
  holdGap(c);
  return c.in.igniter_arm_home.value ? StepResult::success() : StepResult::running();
}

// After gas that flowed without a flame (a failed ignition), the supervisor refuses another
// attempt until its purge interval has passed: wait it out, gas shut, rather than trip it.
StepResult waitForPurge(TickContext& c) {
  if (c.data.purge_remaining_s <= 0.0) return StepResult::success();
  c.data.note = fmt("purging the unburnt gas: %.0f s left", c.data.purge_remaining_s);
  return StepResult::running();
}

constexpr PrimitiveAction kStartFiring[] = {
    // Chosen and turned in MeasureDepthOfPoorStrip; checked again before any gas, since a cut
    // resumed after a fault comes here without that behavior (at the angle: done at once).
    {"check the torch tip before the gas",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(10.0); }, rotateTip},
    {"wait for the purge after a failed ignition",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(15.0); }, waitForPurge},
    {"set the regulators from the insertion table",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(1.0); }, setRegulators},
    {"wait for both pressures in range",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(20.0); }, waitForPressures},
    {"roll the igniter arm out",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(5.0); }, igniterOut},
    // Longer than the supervisor's ignition window, so the supervisor's rule is what stops it.
    {"open the gas and spark until the flame holds",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(4.0); }, sparkUntilFlame},
    {"park the igniter arm",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(5.0); }, igniterHome},
};

// --- Preheating4Cutting ------------------------------------------------------------------------

StepResult preheat(TickContext& c) {
  holdGap(c);
  const double need = c.data.parameters->preheat_s;
  c.data.note = fmt("preheating %.0f of %.0f s", c.step_elapsed_s, need);
  return c.step_elapsed_s >= need ? StepResult::success() : StepResult::running();
}

// The source, section 5: "the human inspects the right condition for preheating and send
// command for 'Moving Forward' to the robot": one act, and the torch travels across the strip.
StepResult waitForMovingForward(TickContext& c) {
  holdGap(c);
  if (c.data.moving_forward_given) {
    c.data.awaiting = Awaiting::Nothing;
    return StepResult::success();
  }
  c.data.awaiting = Awaiting::MovingForward;
  return StepResult::running();
}

constexpr PrimitiveAction kPreheating[] = {
    {"preheat the starting point",
     [](const ProcedureData& d, const ProcedureOptions&) {
       return (d.parameters ? d.parameters->preheat_s : 0.0) + 30.0;
     },
     preheat},
    {"wait for the operator's Moving Forward (preheat judged right)",
     [](const ProcedureData&, const ProcedureOptions& o) {
       return core::toSeconds(o.preheat_confirm_timeout);
     },
     waitForMovingForward},
};

// --- SettingCuttingParameter: the cut, its boom speed and tip gap under control -------------
//
// The source (000, section 3.1): the robot "cuts the poor strip with controlling the speed of
// Boom and Derrick and maintaining the gap between the torch tip and surface of the strip
// (StartFiring, Preheating4Cutting, SettingCuttingParameter), and finally detects the finishing
// edge of the strip (SetfinishigPosition4cutting)".

StepResult openCuttingOxygen(TickContext& c) {
  holdGap(c);
  c.out.cutting_oxygen_valve = true;
  if (c.in.cutting_oxygen_valve_open.value) {
    c.data.cut_started = true;
    c.data.cut_end_extension_m = std::max(c.data.cut_end_extension_m, c.in.boom_extension_m.value);
    return StepResult::success();
  }
  return StepResult::running();
}

// One tick of the cut at the speed table's speed, the gap held: whether the finishing edge has
// been felt (the roller has left the strip's far side, and the torch has moved on), or a
// failure beyond the boom's reach.
std::optional<StepResult> cutOn(TickContext& c) {
  holdGap(c);
  const double ext = c.in.boom_extension_m.value;
  c.data.cut_end_extension_m = std::max(c.data.cut_end_extension_m, ext);
  if (!c.in.roller_switch.value && ext > c.data.edge_extension_m + 0.05) {
    c.data.note = fmt("finishing edge at boom extension %.3f m", ext);
    return StepResult::success();
  }
  if (ext >= c.options.max_boom_extension_m) {
    return StepResult::failure("the finishing edge was not found within the boom's reach");
  }
  c.out.boom_speed_mps = c.data.parameters->cut_speed_mps;
  c.data.note =
      fmt("cutting: %.0f mm across at %.0f mm/min", (ext - c.data.edge_extension_m) * 1000.0,
          c.data.parameters->cut_speed_mps * 60000.0);
  return std::nullopt;
}

// Across the strip until the torch nears its far side, the strip's expected width less the
// approach: there the finishing edge is looked for. A narrower strip whose edge comes first
// ends the step too, and the next one sees the edge at once.
StepResult cutAcross(TickContext& c) {
  if (std::optional<StepResult> done = cutOn(c)) {
    return done->outcome == Outcome::Failure ? *done : StepResult::success();
  }
  const double across = c.in.boom_extension_m.value - c.data.edge_extension_m;
  return across >= c.data.strip.width_m - kFinishingApproachM ? StepResult::success()
                                                              : StepResult::running();
}

// --- SetFinishingPosition4Cutting: the finishing edge, the torch out, the boom back ----------

StepResult cutToFinishingEdge(TickContext& c) {
  std::optional<StepResult> done = cutOn(c);
  return done ? *done : StepResult::running();
}

StepResult extinguish(TickContext& c) {
  c.out.extinguish();
  const SensorFrame& s = c.in;
  const bool closed = !s.lpg_valve_open.value && !s.preheat_oxygen_valve_open.value &&
                      !s.cutting_oxygen_valve_open.value && !s.master_shutoff_open.value;
  return heldFor(c, closed && !s.flame.value, std::chrono::milliseconds(200))
             ? StepResult::success()
             : StepResult::running();
}

StepResult retractBoom(TickContext& c) {
  c.data.cut_started = false;
  c.data.cut_end_extension_m = 0.0;
  return parkBoom(c);
}

constexpr PrimitiveAction kSettingParameter[] = {
    {"open the cutting oxygen",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(2.0); }, openCuttingOxygen},
    {"cut across at the table's speed, holding the gap",
     [](const ProcedureData& d, const ProcedureOptions&) {
       const double speed = d.parameters ? d.parameters->cut_speed_mps : 0.001;
       return 1.5 * (d.strip.width_m + 0.3) / speed + 30.0;
     },
     cutAcross},
};

constexpr PrimitiveAction kSetFinishing[] = {
    {"cut on to the finishing edge (roller switch)",
     [](const ProcedureData& d, const ProcedureOptions&) {
       const double speed = d.parameters ? d.parameters->cut_speed_mps : 0.001;
       // A strip wider than described is cut on to its edge: half its width again of slack.
       return 1.5 * (kFinishingApproachM + 0.5 * d.strip.width_m + 0.3) / speed + 30.0;
     },
     cutToFinishingEdge},
    {"close the cutting oxygen and put the torch out",
     [](const ProcedureData&, const ProcedureOptions&) { return fixed(5.0); }, extinguish},
    {"retract the boom", [](const ProcedureData&, const ProcedureOptions&) { return fixed(60.0); },
     retractBoom},
};

constexpr std::array<BehaviorId, 4> kStart = {
    BehaviorId::SelfWalkThrough, BehaviorId::CheckDistance10cm,
    BehaviorId::InitialAlignmentWithLane, BehaviorId::MeasureDepthOfPoorStrip};
constexpr std::array<BehaviorId, 11> kCut = {BehaviorId::CheckSensorStatus4Navigation,
                                             BehaviorId::MovingNextCuttingPosition,
                                             BehaviorId::CheckDistance10cm,
                                             BehaviorId::InitialAlignmentWithLane,
                                             BehaviorId::MeasureDepthOfPoorStrip,
                                             BehaviorId::CheckSensorStatus4Cutting,
                                             BehaviorId::SetStartingPosition4Cutting,
                                             BehaviorId::StartFiring,
                                             BehaviorId::Preheating4Cutting,
                                             BehaviorId::SettingCuttingParameter,
                                             BehaviorId::SetFinishingPosition4Cutting};

}  // namespace

BehaviorSpec behaviorSpec(BehaviorId id) {
  switch (id) {
    case BehaviorId::SelfWalkThrough: return {id, kSelfWalkThrough};
    case BehaviorId::CheckDistance10cm: return {id, kCheckDistance10cm};
    case BehaviorId::InitialAlignmentWithLane: return {id, kInitialAlignment};
    case BehaviorId::MeasureDepthOfPoorStrip: return {id, kMeasureDepth};
    case BehaviorId::SetStartingPosition4Cutting: return {id, kSetStarting};
    case BehaviorId::SettingCuttingParameter: return {id, kSettingParameter};
    case BehaviorId::StartFiring: return {id, kStartFiring};
    case BehaviorId::Preheating4Cutting: return {id, kPreheating};
    case BehaviorId::SetFinishingPosition4Cutting: return {id, kSetFinishing};
    case BehaviorId::MovingNextCuttingPosition: return {id, kMovingNext};
    case BehaviorId::CheckSensorStatus4Navigation: return {id, kCheckNavigation};
    case BehaviorId::CheckSensorStatus4Cutting: return {id, kCheckCutting};
  }
  return {id, {}};
}

std::string navigationSensorProblem(const SensorFrame& in) {
  if (!in.ultrasonic_front_m.valid || !in.ultrasonic_rear_m.valid)
    return "ultrasonic sensor invalid";
  if (!in.fence_front_m.valid || !in.fence_rear_m.valid) return "fence distance sensor invalid";
  if (!in.drive_position_m.valid || !in.drive_speed_mps.valid) return "travel encoder invalid";
  if (!in.inclinometer_roll_rad.valid || !in.inclinometer_pitch_rad.valid) {
    return "inclinometer invalid";
  }
  if (!in.emergency_stop.valid) return "emergency stop input invalid";
  return {};
}

std::string cuttingSensorProblem(const SensorFrame& in, const ProcedureData& data) {
  if (!in.flame.valid) return "flame detector invalid";
  if (!in.backfire.valid) return "backfire detector invalid";
  if (!in.oxygen_pressure_bar.valid || !in.lpg_pressure_bar.valid) return "pressure sensor invalid";
  if (!in.roller_switch.valid) return "roller switch invalid";
  if (!in.torch_gap_m.valid) return "torch gap sensor invalid";
  if (!in.boom_extension_m.valid || !in.derrick_height_m.valid) return "boom encoder invalid";
  if (!data.measured_thickness_m) return "the strip thickness has not been measured";
  return {};
}

std::span<const BehaviorId> startSequence() { return kStart; }
std::span<const BehaviorId> cutSequence() { return kCut; }

}  // namespace apscr::behaviors
