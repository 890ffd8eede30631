#include "apscr/behaviors/safety_supervisor.hpp"

#include <array>
#include <cmath>
#include <cstdio>

namespace apscr::behaviors {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, fmt, a, b, c);
  return text;
}

/// True when the gas valves are open by command or by their feedback: gas may be flowing.
bool gasFlows(const SensorFrame& s, const ActuatorCommand& last) {
  const bool feedback = (s.lpg_valve_open.valid && s.lpg_valve_open.value) ||
                        (s.preheat_oxygen_valve_open.valid && s.preheat_oxygen_valve_open.value);
  return feedback || last.lpg_valve || last.preheat_oxygen_valve;
}

}  // namespace

const std::array<SensorFieldRef, kSensorFieldCount>& sensorFieldRefs() {
  using F = SensorFrame;
  static const std::array<SensorFieldRef, kSensorFieldCount> refs{{
      {"emergency_stop", &F::emergency_stop, nullptr},
      {"flame", &F::flame, nullptr},
      {"backfire", &F::backfire, nullptr},
      {"ultrasonic_front_m", nullptr, &F::ultrasonic_front_m},
      {"ultrasonic_rear_m", nullptr, &F::ultrasonic_rear_m},
      {"fence_front_m", nullptr, &F::fence_front_m},
      {"fence_rear_m", nullptr, &F::fence_rear_m},
      {"roller_switch", &F::roller_switch, nullptr},
      {"strip_thickness_m", nullptr, &F::strip_thickness_m},
      {"inclinometer_roll_rad", nullptr, &F::inclinometer_roll_rad},
      {"inclinometer_pitch_rad", nullptr, &F::inclinometer_pitch_rad},
      {"oxygen_pressure_bar", nullptr, &F::oxygen_pressure_bar},
      {"lpg_pressure_bar", nullptr, &F::lpg_pressure_bar},
      {"drive_position_m", nullptr, &F::drive_position_m},
      {"drive_speed_mps", nullptr, &F::drive_speed_mps},
      {"boom_extension_m", nullptr, &F::boom_extension_m},
      {"derrick_height_m", nullptr, &F::derrick_height_m},
      {"torch_gap_m", nullptr, &F::torch_gap_m},
      {"torch_tip_angle_rad", nullptr, &F::torch_tip_angle_rad},
      {"igniter_arm_out", &F::igniter_arm_out, nullptr},
      {"igniter_arm_home", &F::igniter_arm_home, nullptr},
      {"lpg_valve_open", &F::lpg_valve_open, nullptr},
      {"preheat_oxygen_valve_open", &F::preheat_oxygen_valve_open, nullptr},
      {"cutting_oxygen_valve_open", &F::cutting_oxygen_valve_open, nullptr},
      {"master_shutoff_open", &F::master_shutoff_open, nullptr},
  }};
  return refs;
}

const std::array<CommandFieldRef, kCommandFieldCount>& commandFieldRefs() {
  using C = ActuatorCommand;
  static const std::array<CommandFieldRef, kCommandFieldCount> refs{{
      {"drive_enable", &C::drive_enable, nullptr},
      {"drive_speed_mps", nullptr, &C::drive_speed_mps},
      {"lateral_speed_mps", nullptr, &C::lateral_speed_mps},
      {"yaw_rate_radps", nullptr, &C::yaw_rate_radps},
      {"boom_speed_mps", nullptr, &C::boom_speed_mps},
      {"derrick_speed_mps", nullptr, &C::derrick_speed_mps},
      {"torch_tip_angle_rad", nullptr, &C::torch_tip_angle_rad},
      {"igniter_arm_out", &C::igniter_arm_out, nullptr},
      {"spark", &C::spark, nullptr},
      {"master_shutoff", &C::master_shutoff, nullptr},
      {"lpg_valve", &C::lpg_valve, nullptr},
      {"preheat_oxygen_valve", &C::preheat_oxygen_valve, nullptr},
      {"cutting_oxygen_valve", &C::cutting_oxygen_valve, nullptr},
      {"oxygen_setpoint_bar", nullptr, &C::oxygen_setpoint_bar},
      {"lpg_setpoint_bar", nullptr, &C::lpg_setpoint_bar},
  }};
  return refs;
}

std::array<SensorField, kSensorFieldCount> sensorFields(const SensorFrame& f) {
  std::array<SensorField, kSensorFieldCount> out{};
  const auto& refs = sensorFieldRefs();
  for (std::size_t k = 0; k < kSensorFieldCount; ++k) {
    const SensorFieldRef& r = refs[k];
    if (r.bit) {
      const core::Stamped<bool>& b = f.*r.bit;
      out[k] = {r.name, b.valid, b.stamp, b.value ? 1.0 : 0.0};
    } else {
      const core::Stamped<double>& d = f.*r.number;
      out[k] = {r.name, d.valid, d.stamp, d.value};
    }
  }
  return out;
}

SampleState sampleState(const SensorField& f, core::SteadyTime now, core::Duration max_age,
                        core::Duration max_future) {
  if (!f.valid) return SampleState::ReportedInvalid;
  if (!std::isfinite(f.value)) return SampleState::NotFinite;
  if (f.stamp - now > max_future) return SampleState::FromTheFuture;
  if (now - f.stamp > max_age) return SampleState::Stale;
  return SampleState::Ok;
}

SafetySupervisor::SafetySupervisor(SupervisorOptions options) : options_(options) {}

void SafetySupervisor::sensorChecks(const SensorFrame& sensors, core::SteadyTime now,
                                    std::vector<Violation>& found) const {
  for (const SensorField& f : sensorFields(sensors)) {
    const StopCategory stop =
        f.name == "emergency_stop" ? StopCategory::Category0 : StopCategory::Category1;
    const auto name = [&] { return std::string(f.name); };  // only when one is reported
    switch (sampleState(f, now, options_.max_sensor_age, options_.max_future_stamp)) {
      case SampleState::Ok: break;
      case SampleState::ReportedInvalid:
        found.push_back({FaultCause::SensorInvalid, name() + " reports invalid", stop});
        break;
      case SampleState::NotFinite:
        // Every rule below is a comparison, and a comparison with NaN is false: a reading that
        // is not a number would pass them all.
        found.push_back(
            {FaultCause::SensorInvalid, name() + " reads " + format("%g", f.value), stop});
        break;
      case SampleState::FromTheFuture:
        found.push_back({FaultCause::SensorInvalid,
                         name() + " is stamped " +
                             format("%.0f ms", core::toSeconds(f.stamp - now) * 1000.0) +
                             " in the future",
                         stop});
        break;
      case SampleState::Stale:
        found.push_back(
            {FaultCause::SensorStale,
             name() + " is " + format("%.0f ms old", core::toSeconds(now - f.stamp) * 1000.0),
             stop});
        break;
    }
  }
}

void SafetySupervisor::check(const SensorFrame& s, const ActuatorCommand& request,
                             const SupervisorContext& context, core::SteadyTime now,
                             std::vector<Violation>& found) const {
  using C = FaultCause;
  if (s.emergency_stop.valid && s.emergency_stop.value) {
    found.push_back({C::EmergencyStop, "emergency stop pressed", StopCategory::Category0});
  }
  sensorChecks(s, now, found);
  if (s.backfire.valid && s.backfire.value) {
    found.push_back({C::Backfire, "backfire detector tripped", StopCategory::Category1});
  }
  const bool flows = gasFlows(s, last_output_) || request.lpg_valve || request.preheat_oxygen_valve;
  const bool flame = s.flame.valid && s.flame.value;
  if (flows && lit_ && !flame) {
    found.push_back(
        {C::FlameLost, "flame lost while the gas valves are open", StopCategory::Category1});
  }
  if (flows && !lit_ && gas_open_since_ && now - *gas_open_since_ > options_.ignition_window) {
    found.push_back(
        {C::IgnitionFailed,
         format("no flame %.1f s after the gas opened (window %.1f s)",
                core::toSeconds(now - *gas_open_since_), core::toSeconds(options_.ignition_window)),
         StopCategory::Category1});
  }
  // Ignition: opening the LPG or sparking needs the parameters, both pressures in range, and a
  // strip the torch can cut.
  const bool igniting = (request.lpg_valve && !last_output_.lpg_valve) || request.spark;
  if (igniting && lockout_) {
    found.push_back({C::IgnitionLockout, "ignition locked out: abort, inspect, then reset",
                     StopCategory::Category1});
  }
  if (igniting && unburnt_closed_at_ && now - *unburnt_closed_at_ < options_.purge_interval) {
    found.push_back({C::IgnitionRefused,
                     format("ignition refused: purging, %.1f s of the %.0f s since unburnt gas "
                            "was shut",
                            core::toSeconds(now - *unburnt_closed_at_),
                            core::toSeconds(options_.purge_interval)),
                     StopCategory::Category1});
  }
  if (igniting) {
    if (context.measured_thickness_m &&
        *context.measured_thickness_m > context.max_thickness_m + options_.thickness_tolerance_m) {
      found.push_back(
          {C::ThicknessRefused,
           format("ignition refused: strip %.1f mm thick, above the %.0f mm limit",
                  *context.measured_thickness_m * 1000.0, context.max_thickness_m * 1000.0),
           StopCategory::Category1});
    }
    if (!context.parameters) {
      found.push_back({C::IgnitionRefused, "ignition refused: no cutting parameters are set",
                       StopCategory::Category1});
    } else {
      const CuttingParameters& p = *context.parameters;
      const double o2 = s.oxygen_pressure_bar.value;
      const double lpg = s.lpg_pressure_bar.value;
      if (!s.oxygen_pressure_bar.valid ||
          std::abs(o2 - p.insertion.oxygen_bar) > options_.oxygen_tolerance_bar) {
        found.push_back({C::IgnitionRefused,
                         format("ignition refused: oxygen %.2f bar, the table asks %.2f +- %.2f",
                                o2, p.insertion.oxygen_bar, options_.oxygen_tolerance_bar),
                         StopCategory::Category1});
      }
      if (!s.lpg_pressure_bar.valid || lpg < p.insertion.lpg_min_bar - options_.lpg_tolerance_bar ||
          lpg > p.insertion.lpg_max_bar + options_.lpg_tolerance_bar) {
        found.push_back({C::IgnitionRefused,
                         format("ignition refused: LPG %.2f bar outside %.2f..%.2f", lpg,
                                p.insertion.lpg_min_bar, p.insertion.lpg_max_bar),
                         StopCategory::Category1});
      }
    }
  }
  if (flows && pressure_bad_since_ && now - *pressure_bad_since_ > options_.pressure_grace) {
    found.push_back({C::PressureDrop,
                     format("pressure out of range while burning: oxygen %.2f bar, LPG %.2f bar",
                            s.oxygen_pressure_bar.value, s.lpg_pressure_bar.value),
                     StopCategory::Category1});
  }
  const bool base_request = request.drive_speed_mps != 0.0 || request.lateral_speed_mps != 0.0 ||
                            request.yaw_rate_radps != 0.0;
  if (base_request && (flows || flame || lit_)) {
    found.push_back({C::DriveWhileLit, "the base was asked to move while the torch is lit",
                     StopCategory::Category1});
  }
  const double speed = s.drive_speed_mps.valid ? s.drive_speed_mps.value : 0.0;
  const bool forward = request.drive_speed_mps > 0.0 || speed > options_.moving_speed_mps;
  const bool backward = request.drive_speed_mps < 0.0 || speed < -options_.moving_speed_mps;
  if (forward && s.ultrasonic_front_m.valid &&
      s.ultrasonic_front_m.value < options_.obstacle_stop_m) {
    found.push_back({C::Obstacle,
                     format("obstacle %.2f m ahead (stop distance %.2f m)",
                            s.ultrasonic_front_m.value, options_.obstacle_stop_m),
                     StopCategory::Category1});
  }
  if (backward && s.ultrasonic_rear_m.valid &&
      s.ultrasonic_rear_m.value < options_.obstacle_stop_m) {
    found.push_back({C::Obstacle,
                     format("obstacle %.2f m behind (stop distance %.2f m)",
                            s.ultrasonic_rear_m.value, options_.obstacle_stop_m),
                     StopCategory::Category1});
  }
  if (forward || backward || flows || lit_) {
    for (const auto* fence : {&s.fence_front_m, &s.fence_rear_m}) {
      if (fence->valid &&
          std::abs(fence->value - options_.fence_target_m) > options_.fence_band_m) {
        found.push_back({C::FenceDistance,
                         format("fence distance %.3f m outside %.3f +- %.3f m", fence->value,
                                options_.fence_target_m, options_.fence_band_m),
                         StopCategory::Category1});
        break;
      }
    }
  }
  for (const auto* angle : {&s.inclinometer_roll_rad, &s.inclinometer_pitch_rad}) {
    if (angle->valid && std::abs(angle->value) > options_.tilt_limit_rad) {
      found.push_back({C::Tilt,
                       format("tilt %.1f deg beyond %.1f deg", angle->value * 57.29578,
                              options_.tilt_limit_rad * 57.29578),
                       StopCategory::Category1});
      break;
    }
  }
  if (context.link_required && !context.link_ok) {
    found.push_back({C::LinkLost, "station heartbeat lost", StopCategory::Category1});
  }
  static constexpr std::array<std::string_view, 4> kValves = {"lpg", "preheat oxygen",
                                                              "cutting oxygen", "master shutoff"};
  for (std::size_t i = 0; i < kValves.size(); ++i) {
    if (valve_mismatch_since_[i] && now - *valve_mismatch_since_[i] > options_.valve_travel) {
      found.push_back({C::StuckValve,
                       std::string(kValves[i]) + " valve does not follow its command after " +
                           format("%.1f s", core::toSeconds(now - *valve_mismatch_since_[i])),
                       StopCategory::Category1});
    }
  }
}

ActuatorCommand SafetySupervisor::filter(const SensorFrame& s, const ActuatorCommand& request,
                                         const SupervisorContext& context, core::SteadyTime now) {
  // Trackers first: when the gas opened, whether a flame has been seen since, how long the
  // pressures and the valve feedback have been wrong.
  const bool flows = gasFlows(s, last_output_) || request.lpg_valve || request.preheat_oxygen_valve;
  if (!flows) {
    // Gas that flowed without a flame has stopped: the purge interval runs from now.
    if (gas_open_since_ && !lit_) unburnt_closed_at_ = now;
    gas_open_since_.reset();
    lit_ = false;
  } else {
    if (!gas_open_since_) gas_open_since_ = now;
    if (s.flame.valid && s.flame.value) lit_ = true;
  }
  bool pressure_ok = true;
  if (context.parameters) {
    const CuttingParameters& p = *context.parameters;
    pressure_ok =
        s.oxygen_pressure_bar.valid && s.lpg_pressure_bar.valid &&
        std::abs(s.oxygen_pressure_bar.value - p.insertion.oxygen_bar) <=
            options_.oxygen_tolerance_bar &&
        s.lpg_pressure_bar.value >= p.insertion.lpg_min_bar - options_.lpg_tolerance_bar &&
        s.lpg_pressure_bar.value <= p.insertion.lpg_max_bar + options_.lpg_tolerance_bar;
  }
  if (flows && lit_ && !pressure_ok) {
    if (!pressure_bad_since_) pressure_bad_since_ = now;
  } else {
    pressure_bad_since_.reset();
  }
  const std::array<std::pair<bool, const core::Stamped<bool>*>, 4> valves = {
      std::pair{last_output_.lpg_valve, &s.lpg_valve_open},
      std::pair{last_output_.preheat_oxygen_valve, &s.preheat_oxygen_valve_open},
      std::pair{last_output_.cutting_oxygen_valve, &s.cutting_oxygen_valve_open},
      std::pair{last_output_.master_shutoff, &s.master_shutoff_open}};
  for (std::size_t i = 0; i < valves.size(); ++i) {
    const auto& [commanded, feedback] = valves[i];
    if (feedback->valid && feedback->value != commanded) {
      if (!valve_mismatch_since_[i]) valve_mismatch_since_[i] = now;
    } else {
      valve_mismatch_since_[i].reset();
    }
  }

  if (context.cut != ignition_cut_) {  // a new cut: its own attempts (a lockout stays)
    ignition_cut_ = context.cut;
    ignition_attempts_ = 0;
  }
  std::vector<Violation> found;
  check(s, request, context, now, found);
  const bool attempt = request.lpg_valve && !last_output_.lpg_valve && !lit_;
  if (attempt && found.empty() && !faulted()) {
    if (ignition_attempts_ >= options_.max_ignition_attempts) {
      lockout_ = true;
      found.push_back({FaultCause::IgnitionLockout,
                       format("ignition locked out: %.0f attempts on cut %.0f (at most %.0f); "
                              "abort, inspect the torch and the igniter, then reset",
                              ignition_attempts_, context.cut, options_.max_ignition_attempts),
                       StopCategory::Category1});
    } else {
      ++ignition_attempts_;
    }
  }
  for (Violation& v : found) latch(v.cause, std::move(v.detail), now, v.stop);

  // Every number that goes to the hardware is finite: a NaN rate or setpoint is a fault of the
  // controller, and the safe state goes out instead.
  for (const CommandFieldRef& r : commandFieldRefs()) {
    if (r.number && !std::isfinite(request.*r.number)) {
      latch(FaultCause::BehaviorFailed,
            "output " + std::string(r.name) + " is " + format("%g", request.*r.number) +
                ": not written",
            now);
    }
  }

  ActuatorCommand out = request;
  if (faulted()) {
    out.extinguish();
    out.stopMotion();
    out.igniter_arm_out = false;
    // The tip turret stops where it is: its setpoint is the angle it measured in the tick the
    // fault latched (or, without a reading, the last setpoint written), held until the reset,
    // never a new one a behavior asks for.
    if (!tip_hold_) {
      const core::Stamped<double>& tip = s.torch_tip_angle_rad;
      tip_hold_ =
          tip.valid && std::isfinite(tip.value) ? tip.value : last_output_.torch_tip_angle_rad;
    }
    out.torch_tip_angle_rad = *tip_hold_;
    if (!std::isfinite(out.oxygen_setpoint_bar)) out.oxygen_setpoint_bar = 0.0;
    if (!std::isfinite(out.lpg_setpoint_bar)) out.lpg_setpoint_bar = 0.0;
    bool category0 = false;
    core::SteadyTime first = now;
    for (const Fault& f : faults_) {
      category0 = category0 || f.stop == StopCategory::Category0;
      first = std::min(first, f.at);
    }
    // Category 1 (IEC 60204-1): the motors keep their power to stop under control, and lose it
    // once stopped: after the axes' settling time with the drive measured at standstill and
    // the igniter arm home, or at the latest category1_power_off after the stop latched. It
    // stays off until the reset.
    const bool drive_still =
        s.drive_speed_mps.valid && std::abs(s.drive_speed_mps.value) <= options_.moving_speed_mps;
    const bool arm_home = s.igniter_arm_home.valid && s.igniter_arm_home.value;
    const core::Duration stopped_for = now - first;
    if ((drive_still && arm_home && stopped_for >= options_.category1_settle) ||
        stopped_for >= options_.category1_power_off) {
      power_removed_ = true;
    }
    out.drive_enable = !category0 && !power_removed_;
  } else {
    power_removed_ = false;
    tip_hold_.reset();
  }
  last_output_ = out;
  return out;
}

void SafetySupervisor::latch(FaultCause cause, std::string detail, core::SteadyTime now,
                             StopCategory stop) {
  for (const Fault& f : faults_) {
    if (f.cause == cause && f.detail == detail) return;  // already latched
  }
  // One latched fault per cause: the first occurrence is the one that stopped the robot.
  for (const Fault& f : faults_) {
    if (f.cause == cause) return;
  }
  Fault fault{cause, std::move(detail), now, stop};
  faults_.push_back(fault);
  history_.push_back(std::move(fault));
}

std::vector<std::string> SafetySupervisor::activeConditions(const SensorFrame& sensors,
                                                            const SupervisorContext& context,
                                                            core::SteadyTime now) const {
  // The rules as they stand with the torch off and no motion requested: what still holds.
  std::vector<Violation> found;
  check(sensors, ActuatorCommand{}, context, now, found);
  std::vector<std::string> lines;
  for (const Violation& v : found) {
    if (v.cause == FaultCause::StuckValve || v.cause == FaultCause::FlameLost ||
        v.cause == FaultCause::IgnitionFailed || v.cause == FaultCause::PressureDrop) {
      // These follow the valves, which the safe state has closed; a stuck valve still shows
      // in its feedback below.
      continue;
    }
    lines.push_back(std::string(faultCauseName(v.cause)) + ": " + v.detail);
  }
  const std::array<std::pair<std::string_view, const core::Stamped<bool>*>, 4> valves = {
      std::pair{std::string_view{"lpg"}, &sensors.lpg_valve_open},
      std::pair{std::string_view{"preheat oxygen"}, &sensors.preheat_oxygen_valve_open},
      std::pair{std::string_view{"cutting oxygen"}, &sensors.cutting_oxygen_valve_open},
      std::pair{std::string_view{"master shutoff"}, &sensors.master_shutoff_open}};
  for (const auto& [name, feedback] : valves) {
    if (feedback->valid && feedback->value) {
      lines.push_back("stuck-valve: " + std::string(name) + " valve still open");
    }
  }
  if (sensors.flame.valid && sensors.flame.value) {
    lines.push_back("flame-lost: a flame is still seen with the valves closed");
  }
  return lines;
}

core::Status SafetySupervisor::reset(const SensorFrame& sensors, const SupervisorContext& context,
                                     core::SteadyTime now) {
  if (faults_.empty()) return core::Status(core::ErrorCode::Refused, "no fault is latched");
  if (lockout_) {
    return core::Status(core::ErrorCode::Refused,
                        "the ignition is locked out after " + std::to_string(ignition_attempts_) +
                            " attempts: a reset does not clear it; abort the procedure, inspect "
                            "the torch and the igniter, then reset");
  }
  const std::vector<std::string> active = activeConditions(sensors, context, now);
  if (!active.empty()) {
    std::string text = "cannot reset while ";
    for (std::size_t i = 0; i < active.size(); ++i) text += (i ? "; " : "") + active[i];
    return core::Status(core::ErrorCode::Refused, text);
  }
  faults_.clear();
  lit_ = false;
  gas_open_since_.reset();
  pressure_bad_since_.reset();
  valve_mismatch_since_ = {};
  return core::Status::okStatus();
}

core::Duration SafetySupervisor::purgeRemaining(core::SteadyTime now) const {
  if (!unburnt_closed_at_) return core::Duration::zero();
  const core::Duration left = options_.purge_interval - (now - *unburnt_closed_at_);
  return left > core::Duration::zero() ? left : core::Duration::zero();
}

void SafetySupervisor::releaseIgnitionLockout() {
  lockout_ = false;
  ignition_attempts_ = 0;
}

}  // namespace apscr::behaviors
