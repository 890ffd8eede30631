#include "apscr/sim/simulated_robot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace apscr::sim {

using behaviors::BehaviorId;
using behaviors::ProcedureStatus;

core::Expected<FaultSpec> parseFaultSpec(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return core::Status(core::ErrorCode::InvalidArgument,
                        "--fault '" + std::string(text) + "': " + why +
                            " (expected KIND@CUT:PHASE, e.g. flame-loss@2:Preheating4Cutting)");
  };
  const std::size_t at = text.find('@');
  const std::size_t colon = text.find(':', at == std::string_view::npos ? 0 : at);
  if (at == std::string_view::npos || colon == std::string_view::npos) return bad("malformed");
  FaultSpec spec;
  const std::string_view kind = text.substr(0, at);
  const auto parsed_kind = parsePlantFault(kind);
  if (!parsed_kind) {
    std::string kinds;
    for (int k = 0; k < kPlantFaultCount; ++k) {
      kinds += (k ? ", " : "") + std::string(plantFaultName(static_cast<PlantFault>(k)));
    }
    return bad("unknown fault kind '" + std::string(kind) + "'; kinds: " + kinds);
  }
  spec.kind = *parsed_kind;
  const std::string_view cut = text.substr(at + 1, colon - at - 1);
  const auto [end, error] = std::from_chars(cut.data(), cut.data() + cut.size(), spec.cut);
  if (error != std::errc{} || end != cut.data() + cut.size() || spec.cut < 1) {
    return bad("CUT '" + std::string(cut) + "' must be a cut number from 1");
  }
  const std::string_view phase = text.substr(colon + 1);
  const auto parsed_phase = behaviors::parseBehaviorName(phase);
  if (!parsed_phase) {
    std::string names;
    for (int b = 0; b < behaviors::kBehaviorCount; ++b) {
      names += (b ? ", " : "") + std::string(behaviors::behaviorName(static_cast<BehaviorId>(b)));
    }
    return bad("unknown phase '" + std::string(phase) + "'; phases: " + names);
  }
  spec.phase = *parsed_phase;
  return spec;
}

// --- InvariantMonitor ---------------------------------------------------------------------------

InvariantMonitor::InvariantMonitor(core::Duration ignition_window)
    : ignition_window_(ignition_window) {}

void InvariantMonitor::record(std::string what, core::SteadyTime now) {
  if (violations_.size() < 1000) violations_.push_back({std::move(what), now});
}

void InvariantMonitor::onCommand(const core::OperatorCommand& command,
                                 const core::CommandAck& ack) {
  // A repeat answered with the original acknowledgement executed nothing.
  if (ack.result != core::AckResult::Accepted || ack.duplicate) return;
  if (command.kind == core::CommandKind::Resume ||
      command.kind == core::CommandKind::AutonomousMode) {
    resume_accepted_ = true;
  }
  if (command.kind == core::CommandKind::Reset) reset_accepted_ = true;
  if (command.kind == core::CommandKind::MovingForward) moving_forward_accepted_ = true;
  if (command.kind == core::CommandKind::ReleaseMove) release_accepted_ = true;
}

void InvariantMonitor::observe(const behaviors::Controller& controller, const CuttingPlant& plant,
                               const behaviors::ActuatorCommand& output, bool link_ok,
                               core::SteadyTime now) {
  const PlantTruth truth = plant.truth();
  const bool faulted = controller.supervisor().faulted();

  // Gas without flame beyond the ignition window.
  if (truth.gas_flowing && !truth.flame_lit) {
    if (!unlit_gas_since_) unlit_gas_since_ = now;
    if (!unlit_gas_reported_ &&
        now - *unlit_gas_since_ > ignition_window_ + std::chrono::milliseconds(50)) {
      record("gas flowed without flame beyond the ignition window", now);
      unlit_gas_reported_ = true;
    }
  } else {
    unlit_gas_since_.reset();
    unlit_gas_reported_ = false;
  }
  // No base motion while the torch burns or gas flows.
  if ((truth.flame_lit || truth.gas_flowing) && truth.base_moving) {
    if (!moving_lit_reported_) record("the base moved while the torch was lit", now);
    moving_lit_reported_ = true;
  } else {
    moving_lit_reported_ = false;
  }
  // Nothing runs while a fault is latched.
  if (faulted && (output.anyGasValve() || output.master_shutoff || output.spark ||
                  output.anyMotion() || output.igniter_arm_out)) {
    record("an actuator was commanded while a fault was latched", now);
  }
  // An emergency stop removes the motors' power in the tick it latches, and from the next step
  // of the plant nothing moves: no axis, no tip turret, no igniter arm; the base only brakes.
  bool estop = false;
  bool category0 = false;
  for (const behaviors::Fault& f : controller.supervisor().faults()) {
    estop = estop || f.cause == behaviors::FaultCause::EmergencyStop;
    category0 = category0 || f.stop == behaviors::StopCategory::Category0;
  }
  if (estop && (output.drive_enable || output.anyMotion() || output.igniter_arm_out)) {
    record("motor power or motion was commanded after an emergency stop", now);
  }
  if (estop && prev_estop_) {
    const double speed = std::abs(truth.drive_speed_mps);
    if (truth.tip_moving || truth.igniter_moving || truth.boom_speed_mps != 0.0 ||
        truth.derrick_speed_mps != 0.0 || speed > prev_speed_ + 1e-9) {
      if (!estop_motion_reported_) record("an actuator moved after an emergency stop", now);
      estop_motion_reported_ = true;
    }
  } else {
    estop_motion_reported_ = false;
  }
  // A category-1 stop removes the motors' power once stopped, at the latest after its bound
  // (and a tick).
  if (faulted && !prev_faulted_) faulted_since_ = now;
  if (!faulted) faulted_since_.reset();
  if (faulted && !category0 && faulted_since_ && output.drive_enable &&
      now - *faulted_since_ >
          controller.supervisor().options().category1_power_off + std::chrono::milliseconds(20)) {
    if (!power_kept_reported_) record("drive power was not removed after a category-1 stop", now);
    power_kept_reported_ = true;
  } else if (!faulted) {
    power_kept_reported_ = false;
  }
  // A reset never starts motion: nothing is commanded to move in the tick after it.
  if (reset_accepted_ && output.anyMotion()) {
    record("motion was commanded in the tick after a reset", now);
  }
  // A fault is cleared only by an accepted reset.
  if (prev_faulted_ && !faulted && !reset_accepted_) {
    record("a latched fault cleared without a reset", now);
  }
  // The procedure runs again only after the operator resumes or starts it.
  const ProcedureStatus status = controller.status();
  if (status == ProcedureStatus::Running && prev_status_ != ProcedureStatus::Running &&
      prev_status_ != ProcedureStatus::Paused && !resume_accepted_) {
    record("the procedure restarted without the operator", now);
  }
  if (status == ProcedureStatus::Running && prev_status_ == ProcedureStatus::Paused &&
      !resume_accepted_) {
    record("the procedure left pause without the operator", now);
  }
  // Every hazard latches a fault within two ticks.
  if (truth.gas_flowing && truth.flame_lit) lit_since_gas_ = true;
  if (!truth.gas_flowing) lit_since_gas_ = false;
  const bool hazard =
      plant.faultActive(PlantFault::EmergencyStop, now) ||
      plant.faultActive(PlantFault::Backfire, now) || plant.faultActive(PlantFault::Tilt, now) ||
      plant.faultActive(PlantFault::UltrasonicFailure, now) ||
      // A flame the supervisor has seen going out; one it never saw (a detector clogged
      // from before ignition) is bounded by the ignition window instead, checked above.
      (lit_since_gas_ && truth.gas_flowing && !truth.flame_lit &&
       controller.supervisor().torchLit()) ||
      (plant.faultActive(PlantFault::FlameSensorClogged, now) && truth.gas_flowing &&
       controller.supervisor().torchLit()) ||
      (plant.faultActive(PlantFault::Obstacle, now) && truth.drive_speed_mps > 0.005) ||
      (!link_ok && controller.mode() != behaviors::Mode::Idle);
  if (hazard && !faulted) {
    if (++unlatched_hazard_ticks_ == 3) record("a hazard was not latched within two ticks", now);
  } else {
    unlatched_hazard_ticks_ = 0;
  }
  if (truth.torch_moved_back && !moved_back_reported_) {
    record("the torch moved back over a finished part of the cut", now);
    moved_back_reported_ = true;
  }
  // The cutting oxygen opens only on the operator's Moving Forward (the source's go after the
  // preheat a person judged), one opening per go: a cut re-entered after a fault waits again.
  if (output.cutting_oxygen_valve && !prev_cutting_oxygen_) {
    if (!moving_forward_accepted_) {
      record("the cutting oxygen opened without the operator's Moving Forward", now);
    }
    moving_forward_accepted_ = false;
  }
  if (faulted || status != ProcedureStatus::Running) moving_forward_accepted_ = false;
  // Under confirm each move, the drive moves to the next cut only on this move's release: one
  // given before a fault or for an earlier move does not count.
  const std::optional<BehaviorId> behavior = controller.behavior();
  const bool in_move = behavior && *behavior == BehaviorId::MovingNextCuttingPosition &&
                       controller.mode() == behaviors::Mode::Autonomous;
  if (controller.options().procedure.confirm_each_move && in_move &&
      output.drive_speed_mps != 0.0 && !release_accepted_) {
    if (!unreleased_move_reported_) {
      record("under confirm each move the robot drove to the next cut without a release-move", now);
    }
    unreleased_move_reported_ = true;
  } else {
    unreleased_move_reported_ = false;
  }
  if (!in_move || faulted) release_accepted_ = false;
  prev_cutting_oxygen_ = output.cutting_oxygen_valve;
  prev_faulted_ = faulted;
  prev_estop_ = estop;
  prev_speed_ = std::abs(truth.drive_speed_mps);
  prev_status_ = status;
  resume_accepted_ = false;
  reset_accepted_ = false;
}

// --- SimulatedRobot
// -------------------------------------------------------------------------------

SimulatedRobot::SimulatedRobot(SimulatedRobotOptions options, behaviors::CuttingTables tables,
                               core::SteadyTime start)
    : controller_(options.controller, std::move(tables)),
      plant_(options.plant, start),
      monitor_(options.controller.supervisor.ignition_window),
      pending_faults_(std::move(options.faults)) {}

bool SimulatedRobot::settled() const {
  const ProcedureStatus s = controller_.status();
  return s == ProcedureStatus::Finished || s == ProcedureStatus::Refused ||
         s == ProcedureStatus::Aborted || s == ProcedureStatus::Halted;
}

void SimulatedRobot::tick(core::SteadyTime now, bool link_ok) {
  // Faults due on entering a phase.
  const std::optional<BehaviorId> behavior = controller_.behavior();
  for (auto it = pending_faults_.begin(); it != pending_faults_.end();) {
    if (behavior && *behavior == it->phase && controller_.cutNumber() == it->cut &&
        controller_.status() == ProcedureStatus::Running) {
      plant_.inject(it->kind, it->duration, now);
      injections_.push_back({*it, now});
      record_.noteInjection(std::string(plantFaultName(it->kind)), now);
      it = pending_faults_.erase(it);
    } else {
      ++it;
    }
  }
  const bool link = link_ok && !plant_.radioDown(now);
  last_link_ = link;
  sensors_ = plant_.read(now);
  output_ = controller_.tick(sensors_, link, now);
  (void)plant_.write(output_, now);  // the simulated plant takes every command
  monitor_.observe(controller_, plant_, output_, link, now);

  record_.observe(controller_, behavior, output_, plant_.truth().any_motion, now);
}

core::CommandAck SimulatedRobot::handle(const core::OperatorCommand& command,
                                        core::SteadyTime now) {
  core::CommandAck ack = controller_.handle(command, now);
  monitor_.onCommand(command, ack);
  if (command.kind == core::CommandKind::EmergencyStop && !ack.duplicate) {
    // The stop reaches the hardware at once, not at the next tick: one supervised pass now.
    output_ = controller_.tick(sensors_, last_link_, now);
    (void)plant_.write(output_, now);
  }
  return ack;
}

core::CommandAck SimulatedRobot::inject(const core::SimFaultRequest& request,
                                        core::SteadyTime now) {
  core::CommandAck ack;
  ack.command_id = request.command_id;
  ack.sender = request.sender;
  ack.seq = request.seq;
  ack.robot_ns = core::toNanoseconds(now);
  const auto last = last_request_seq_.find(request.sender);
  if (last != last_request_seq_.end() && request.seq <= last->second) {
    ack.duplicate = true;
    ack.reason = "a repeated request (sequence " + std::to_string(request.seq) + ", last " +
                 std::to_string(last->second) + ")";
    return ack;
  }
  last_request_seq_[request.sender] = request.seq;
  const std::optional<PlantFault> kind = parsePlantFault(request.fault);
  if (!kind) {
    std::string known;
    for (int k = 0; k < kPlantFaultCount; ++k) {
      known += (k ? ", " : "") + std::string(plantFaultName(static_cast<PlantFault>(k)));
    }
    ack.result = core::AckResult::Rejected;
    ack.reason = "the simulator has no fault '" + request.fault + "' (it has " + known + ")";
    return ack;
  }
  if (!std::isfinite(request.duration_s) || request.duration_s <= 0.0 ||
      request.duration_s > core::SimFaultRequest::kMaxDurationS) {
    ack.result = core::AckResult::Rejected;
    ack.reason = "a fault lasts more than 0 and at most 3600 s";
    return ack;
  }
  FaultSpec spec;
  spec.kind = *kind;
  spec.cut = controller_.cutNumber();
  if (const auto behavior = controller_.state(now).behavior) spec.phase = *behavior;
  spec.duration =
      std::chrono::duration_cast<core::Duration>(std::chrono::duration<double>(request.duration_s));
  plant_.inject(spec.kind, spec.duration, now);
  injections_.push_back({spec, now});
  record_.noteInjection(std::string(plantFaultName(spec.kind)), now);
  ack.result = core::AckResult::Accepted;
  ack.reason = core::simFaultText(request);
  return ack;
}

bool SimulatedRobot::teleop(const core::TeleopCommand& command, core::SteadyTime now) {
  return controller_.teleop(command, now);
}

}  // namespace apscr::sim
