#include "apscr/behaviors/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace apscr::behaviors {
namespace {

/// A Moving Forward is refused when less than this is left of its wait (the control tick is at
/// most 100 ms): the timeout would latch before a step could use it.
constexpr double kLateCommandMarginS = 0.2;

/// Index of a behavior in the cut sequence.
std::size_t cutIndexOf(BehaviorId id) {
  const auto seq = cutSequence();
  return static_cast<std::size_t>(std::find(seq.begin(), seq.end(), id) - seq.begin());
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", s);
  return text;
}

/// The answer to a command at or below its origin's last accepted sequence number: the same
/// command again gets the original acknowledgement, an older one `ack` (rejected) saying so.
core::CommandAck answerRepeat(const core::OperatorCommand& command, std::uint32_t last_seq,
                              const core::CommandAck& last_ack, core::CommandAck ack) {
  if (command.seq == last_seq && command.command_id == last_ack.command_id) {
    // The same command again: answered with the original acknowledgement.
    core::CommandAck original = last_ack;
    original.duplicate = true;
    return original;
  }
  ack.duplicate = true;
  ack.reason = "an old command, not executed (" + command.sender + " seq " +
               std::to_string(command.seq) + ", last accepted " + std::to_string(last_seq) + ")";
  return ack;
}

}  // namespace

Controller::Controller(ControllerOptions options, CuttingTables tables)
    : options_(std::move(options)),
      tables_(std::move(tables)),
      supervisor_(options_.supervisor),
      positioning_(options_.positioning) {
  data_.strip = options_.strip;
  data_.plan_options = options_.plan;
  data_.plan_options.travel_speed_mps = options_.procedure.travel_speed_mps;
}

std::span<const BehaviorId> Controller::sequence() const {
  return in_start_sequence_ ? startSequence() : cutSequence();
}

std::optional<BehaviorId> Controller::behavior() const {
  if (mode_ != Mode::Autonomous) return std::nullopt;
  if (status_ != ProcedureStatus::Running && status_ != ProcedureStatus::Paused &&
      status_ != ProcedureStatus::Halted) {
    return std::nullopt;
  }
  return sequence()[behavior_index_];
}

bool Controller::torchOff() const {
  const SensorFrame& s = last_sensors_;
  return !supervisor_.torchLit() && !held_.anyGasValve() && !s.flame.value &&
         !s.lpg_valve_open.value && !s.preheat_oxygen_valve_open.value &&
         !s.cutting_oxygen_valve_open.value;
}

SupervisorContext Controller::supervisorContext(bool link_ok) const {
  SupervisorContext context;
  context.link_required = mode_ != Mode::Idle;
  context.link_ok = link_ok;
  context.parameters = data_.parameters;
  context.measured_thickness_m = data_.measured_thickness_m;
  context.max_thickness_m = tables_.maxThicknessM();
  context.cut = data_.cut_index + 1;
  return context;
}

void Controller::startProcedure(core::SteadyTime now) {
  mode_ = Mode::Autonomous;
  status_ = ProcedureStatus::Running;
  in_start_sequence_ = true;
  procedure_started_ = now;
  navigation_guard_ = cutting_guard_ = false;
  data_.moving_forward_given = false;
  data_.move_released = false;
  enterBehavior(0, now);
}

void Controller::enterBehavior(std::size_t index, core::SteadyTime now) {
  behavior_index_ = index;
  step_index_ = 0;
  behavior_started_ = step_started_ = now;
  data_.condition_since.reset();
  data_.awaiting = Awaiting::Nothing;
  data_.note.clear();
  if (sequence()[index] == BehaviorId::MeasureDepthOfPoorStrip) navigation_guard_ = false;
}

void Controller::advance(core::SteadyTime now) {
  const BehaviorId finished = sequence()[behavior_index_];
  if (finished == BehaviorId::CheckSensorStatus4Navigation) navigation_guard_ = true;
  if (finished == BehaviorId::CheckSensorStatus4Cutting) cutting_guard_ = true;
  if (finished == BehaviorId::SetFinishingPosition4Cutting) cutting_guard_ = false;
  std::size_t next = behavior_index_ + 1;
  if (in_start_sequence_ && next == startSequence().size()) {
    in_start_sequence_ = false;
    next = 0;
    if (data_.plan && data_.cut_index >= static_cast<int>(data_.plan->cut_x_m.size())) {
      status_ = ProcedureStatus::Finished;
      data_.note = "no cut needed: every piece is within the crane's capacity";
      return;
    }
  } else if (!in_start_sequence_ && next == cutSequence().size()) {
    ++data_.cut_index;
    data_.moving_forward_given = false;
    next = 0;
    if (data_.cut_index >= static_cast<int>(data_.plan->cut_x_m.size())) {
      status_ = ProcedureStatus::Finished;
      data_.note = "every cut of the plan is done";
      return;
    }
  }
  enterBehavior(next, now);
}

void Controller::latchFault(FaultCause cause, std::string detail, core::SteadyTime now) {
  supervisor_.latch(cause, std::move(detail), now);
  halt(now);
  held_.extinguish();
  held_.stopMotion();
  held_.igniter_arm_out = false;
}

void Controller::halt(core::SteadyTime /*now*/) {
  if (status_ == ProcedureStatus::Running || status_ == ProcedureStatus::Paused) {
    status_ = ProcedureStatus::Halted;
  }
  data_.awaiting = Awaiting::Nothing;
  paused_at_.reset();
}

void Controller::runProcedure(const SensorFrame& sensors, ActuatorCommand& out,
                              core::SteadyTime now) {
  const BehaviorId id = sequence()[behavior_index_];
  // The CheckSensorStatus guards run every tick beside the behaviors they cover.
  if (navigation_guard_) {
    if (const std::string problem = navigationSensorProblem(sensors); !problem.empty()) {
      supervisor_.latch(FaultCause::BehaviorFailed, "CheckSensorStatus4Navigation: " + problem,
                        now);
      return;
    }
  }
  if (cutting_guard_) {
    if (const std::string problem = cuttingSensorProblem(sensors, data_); !problem.empty()) {
      supervisor_.latch(FaultCause::BehaviorFailed, "CheckSensorStatus4Cutting: " + problem, now);
      return;
    }
  }
  const BehaviorSpec spec = behaviorSpec(id);
  const PrimitiveAction& action = spec.actions[step_index_];
  const double elapsed_s = core::toSeconds(now - step_started_);
  const double timeout_s = action.timeout_s(data_, options_.procedure);
  if (timeout_s >= 0.0 && elapsed_s > timeout_s) {
    std::string detail = std::string(behaviorName(id)) + ": '" + std::string(action.name) +
                         "' timed out after " + seconds(timeout_s);
    if (!data_.note.empty()) detail += " (" + data_.note + ")";
    supervisor_.latch(FaultCause::Timeout, std::move(detail), now);
    return;
  }
  data_.purge_remaining_s = core::toSeconds(supervisor_.purgeRemaining(now));
  TickContext context{sensors, out, now, elapsed_s, data_, options_.procedure, tables_};
  StepResult result = action.step(context);
  if (result.outcome == Outcome::Failure) {
    if (result.refusal) {
      supervisor_.latch(FaultCause::ThicknessRefused, std::move(result.reason), now);
      status_ = ProcedureStatus::Refused;
    } else {
      supervisor_.latch(FaultCause::BehaviorFailed,
                        std::string(behaviorName(id)) + ": " + result.reason, now);
    }
    return;
  }
  if (result.outcome == Outcome::Success) {
    ++step_index_;
    step_started_ = now;
    data_.condition_since.reset();
    if (step_index_ == spec.actions.size()) advance(now);
  }
}

void Controller::runTeleop(ActuatorCommand& out, core::SteadyTime now) {
  const double dt_s = std::max(0.0, core::toSeconds(now - last_tick_));
  double drive = 0.0;
  const bool fresh = deadmanHeld(now);
  if (!fresh) {
    // Released deadman, silence or no holder: the drive is commanded to stop at once (the
    // drive brakes at its own limit); the acceleration limit applies only while driving.
    teleop_drive_mps_ = 0.0;
  } else {
    drive = std::clamp(teleop_->drive_mps, -options_.teleop_max_drive_mps,
                       options_.teleop_max_drive_mps);
    out.boom_speed_mps =
        std::clamp(teleop_->boom_mps, -options_.teleop_max_boom_mps, options_.teleop_max_boom_mps);
    out.derrick_speed_mps = std::clamp(teleop_->derrick_mps, -options_.teleop_max_derrick_mps,
                                       options_.teleop_max_derrick_mps);
  }
  const double max_dv = options_.teleop_max_accel_mps2 * dt_s;
  teleop_drive_mps_ += std::clamp(drive - teleop_drive_mps_, -max_dv, max_dv);
  // Released deadman or silence: the commanded speed ramps to zero at the limit; the plant's
  // own drive limit does the rest.
  out.drive_speed_mps = std::abs(teleop_drive_mps_) < 1e-6 ? 0.0 : teleop_drive_mps_;
}

ActuatorCommand Controller::tick(const SensorFrame& sensors, bool link_ok, core::SteadyTime now) {
  // Where the robot is: the fused pose, or the travel encoder carried on from it. A
  // disagreement between the two stops an active robot, naming what it distrusts.
  positioning_.update(sensors.drive_position_m, now);
  data_.position_m = positioning_.x();
  if (positioning_.disagreement() && mode_ != Mode::Idle) {
    supervisor_.latch(FaultCause::PositionDisagreement, *positioning_.disagreement(), now);
  }
  ActuatorCommand out = held_;
  out.stopMotion();
  out.spark = false;
  out.drive_enable = true;
  const bool running = mode_ == Mode::Autonomous && status_ == ProcedureStatus::Running;
  if (running && !supervisor_.faulted()) {
    runProcedure(sensors, out, now);
  } else if (mode_ == Mode::Manual && !supervisor_.faulted()) {
    runTeleop(out, now);
  }
  if (!running) {
    // Outside the running procedure the torch is always out.
    out.extinguish();
    out.igniter_arm_out = false;
  }
  if (mode_ != Mode::Manual && !control_holder_.empty()) dropControl();
  const ActuatorCommand filtered =
      supervisor_.filter(sensors, out, supervisorContext(link_ok), now);
  if (supervisor_.faulted()) {
    halt(now);
    // Motion after the fault starts again from a standstill and a fresh press of the deadman.
    teleop_drive_mps_ = 0.0;
    deadman_rearm_ = true;
  }
  held_ = filtered;
  last_sensors_ = sensors;
  last_link_ok_ = link_ok;
  last_tick_ = now;
  return filtered;
}

bool Controller::teleop(const core::TeleopCommand& command, core::SteadyTime now) {
  const bool obeyed = mode_ == Mode::Manual && !control_holder_.empty() &&
                      command.sender == control_holder_ &&
                      (!teleop_ || teleop_->sender != command.sender || command.seq > teleop_->seq);
  if (!obeyed) {
    ++teleop_ignored_;
    return false;
  }
  teleop_ = command;
  teleop_received_ = now;
  if (!command.deadman) deadman_rearm_ = false;  // released: the next press may drive
  return true;
}

bool Controller::deadmanHeld(core::SteadyTime now) const {
  return mode_ == Mode::Manual && !deadman_rearm_ && teleop_ && teleop_->deadman &&
         teleop_->sender == control_holder_ && now - teleop_received_ <= options_.teleop_timeout;
}

void Controller::dropControl() {
  control_holder_.clear();
  teleop_.reset();
  teleop_drive_mps_ = 0.0;
}

std::string Controller::blocker(core::CommandKind kind, const std::string& sender) const {
  if (std::string why = blocker(kind); !why.empty()) return why;
  if (kind == core::CommandKind::TakeControl && sender == control_holder_) {
    return sender + " already holds control";
  }
  if (kind == core::CommandKind::ReleaseControl && sender != control_holder_) {
    return "only " + control_holder_ + ", which holds control, may release it";
  }
  return {};
}

std::string Controller::blocker(core::CommandKind kind) const {
  using core::CommandKind;
  const bool faulted = supervisor_.faulted();
  const bool running = mode_ == Mode::Autonomous && status_ == ProcedureStatus::Running;
  const std::string where = std::string(" (mode ") + std::string(modeName(mode_)) + ", procedure " +
                            std::string(procedureStatusName(status_)) + ")";
  const std::optional<BehaviorId> current = behavior();
  switch (kind) {
    case CommandKind::ReleaseMove:
      if (!options_.procedure.confirm_each_move) {
        return "confirm each move is off: the robot moves to each next cut by itself";
      }
      if (faulted) return "a fault is latched: reset it first";
      if (!running || data_.awaiting != Awaiting::ReleaseMove) {
        return "release-move applies only while the robot waits to move to the next cut" + where;
      }
      return {};
    case CommandKind::MovingForward:
      if (faulted) return "a fault is latched: reset it first";
      if (running && current == BehaviorId::Preheating4Cutting && step_index_ == 0) {
        return "still preheating: " + data_.note +
               "; the robot asks for Moving Forward when the table's preheat time has passed";
      }
      if (!running || data_.awaiting != Awaiting::MovingForward) {
        return "Moving Forward applies only after preheat, while the robot asks for it" + where;
      }
      return {};
    case CommandKind::Pause: {
      if (!running) return "nothing runs to pause" + where;
      const BehaviorId id = *current;
      const bool travel =
          id == BehaviorId::MovingNextCuttingPosition || id == BehaviorId::CheckDistance10cm ||
          id == BehaviorId::InitialAlignmentWithLane ||
          id == BehaviorId::CheckSensorStatus4Navigation || id == BehaviorId::SelfWalkThrough ||
          id == BehaviorId::MeasureDepthOfPoorStrip;
      if (!travel || !torchOff()) {
        return "a cut cannot pause with the torch in use (" + std::string(behaviorName(id)) +
               "); abort puts the torch out";
      }
      return {};
    }
    case CommandKind::Resume:
      if (!last_link_ok_) return "no heartbeat from the station: the link is not up yet";
      if (status_ == ProcedureStatus::Paused) {
        return faulted ? "a fault is latched: reset it first" : std::string{};
      }
      if (status_ == ProcedureStatus::Halted && mode_ == Mode::Autonomous) {
        return faulted ? "a fault is latched: reset it first" : std::string{};
      }
      return "nothing is paused or halted" + where;
    case CommandKind::Abort:
      if (mode_ == Mode::Autonomous &&
          (status_ == ProcedureStatus::Running || status_ == ProcedureStatus::Paused ||
           status_ == ProcedureStatus::Halted)) {
        return {};
      }
      if (mode_ == Mode::Manual) return {};  // ends manual mode
      return "no procedure to abort" + where;
    case CommandKind::Reset:
      if (!faulted) return "no fault is latched";
      return {};  // whether the conditions have cleared is decided when it is applied
    case CommandKind::AutonomousMode:
      if (faulted) return "a fault is latched: reset it first";
      if (!last_link_ok_) return "no heartbeat from the station: the link is not up yet";
      if (mode_ == Mode::Autonomous && status_ != ProcedureStatus::Aborted &&
          status_ != ProcedureStatus::Refused && status_ != ProcedureStatus::NotStarted) {
        return "already in autonomous mode" + where;
      }
      if (status_ == ProcedureStatus::Finished) return "every cut of the plan is done";
      if (!torchOff()) return "the torch is not out";
      return {};
    case CommandKind::EmergencyStop: return {};
    case CommandKind::TakeControl:
      if (mode_ != Mode::Manual) return "control is taken in manual mode only" + where;
      if (!control_holder_.empty() && deadmanHeld(last_tick_)) {
        return control_holder_ + " is driving (deadman held): it must let go first";
      }
      return {};
    case CommandKind::ReleaseControl:
      if (mode_ != Mode::Manual) return "control is released in manual mode only" + where;
      if (control_holder_.empty()) return "no station holds control";
      return {};
    case CommandKind::ManualMode:
      if (faulted) return "a fault is latched: reset it first";
      if (!last_link_ok_) return "no heartbeat from the station: the link is not up yet";
      if (mode_ == Mode::Manual) {
        return "already in manual mode (" +
               (control_holder_.empty() ? std::string("nobody") : control_holder_) +
               " holds control; take-control hands it over)";
      }
      if (running) return "the procedure is running: pause or abort it first";
      if (!torchOff()) return "the torch is not out";
      return {};
  }
  return "unknown command";
}

core::CommandAck Controller::handle(const core::OperatorCommand& command, core::SteadyTime now) {
  core::CommandAck ack{
      command.command_id,      command.sender, command.seq, core::AckResult::Rejected, {},
      core::toNanoseconds(now)};
  // Each command once: a repeat (the network's or a replay's) is recognised by its origin's
  // sequence number and not executed again. The origin is the link's (the writing participant,
  // robot_link's OriginResolver), so no one can number commands for another; a sequence
  // number counts only once a command is accepted, so a refused one consumes nothing.
  auto seen = std::find_if(answered_.begin(), answered_.end(),
                           [&](const Answered& a) { return a.origin == command.sender; });
  // An emergency stop is never taken for a replay: stopping twice is harmless, ignoring one
  // is not.
  const bool estop = command.kind == core::CommandKind::EmergencyStop;
  // Step 1. A repeat or an old command: answered, not executed again.
  if (!estop && seen != answered_.end() && command.seq <= seen->seq) {
    return answerRepeat(command, seen->seq, seen->ack, std::move(ack));
  }
  // Step 2. Whether the command applies now: the first reason against it is the answer.
  if (std::string why = refusalReason(command, now); !why.empty()) {
    ack.reason = std::move(why);
    return ack;
  }
  // Step 3. The command's own work.
  ack.result = core::AckResult::Accepted;
  applyCommand(command, now, ack);
  // Step 4. Its sequence number counts once it is accepted.
  if (ack.result == core::AckResult::Accepted && !estop) rememberAccepted(command, seen, ack);
  return ack;
}

std::string Controller::refusalReason(const core::OperatorCommand& command,
                                      core::SteadyTime now) const {
  if (std::string why = blocker(command.kind, command.sender); !why.empty()) return why;
  if (command.kind == core::CommandKind::MovingForward) {
    // A go so late that the wait's timeout latches before the next step could use it would be
    // answered "cutting oxygen opens" and then put the torch out: refused instead.
    const PrimitiveAction& wait = behaviorSpec(*behavior()).actions[step_index_];
    const double left_s =
        wait.timeout_s(data_, options_.procedure) - core::toSeconds(now - step_started_);
    if (left_s < kLateCommandMarginS) {
      return "too late: the wait for Moving Forward has run out; the robot latches a "
             "timeout and puts the torch out";
    }
  }
  return {};
}

void Controller::applyCommand(const core::OperatorCommand& command, core::SteadyTime now,
                              core::CommandAck& ack) {
  using core::CommandKind;
  switch (command.kind) {
    case CommandKind::ReleaseMove:
      data_.move_released = true;
      ack.reason = "driving to the next cutting position";
      break;
    case CommandKind::MovingForward:
      data_.moving_forward_given = true;
      ack.reason = "preheat judged right: cutting oxygen opens, the torch moves across the strip";
      break;
    case CommandKind::Pause:
      status_ = ProcedureStatus::Paused;
      paused_at_ = now;
      ack.reason = "paused; motion stops";
      break;
    case CommandKind::Resume: ack.reason = applyResume(now); break;
    case CommandKind::Abort: ack.reason = applyAbort(); break;
    case CommandKind::Reset: applyReset(now, ack); break;
    case CommandKind::AutonomousMode:
      if (mode_ == Mode::Manual &&
          (status_ == ProcedureStatus::Halted || status_ == ProcedureStatus::Paused)) {
        mode_ = Mode::Autonomous;
        status_ = ProcedureStatus::Halted;
        ack.reason = "autonomous mode: the interrupted procedure waits for resume";
      } else {
        startProcedure(now);
        ack.reason = "autonomous procedure started";
      }
      break;
    case CommandKind::ManualMode:
      mode_ = Mode::Manual;
      if (status_ == ProcedureStatus::Running) status_ = ProcedureStatus::Paused;
      dropControl();
      control_holder_ = command.sender;
      ack.reason = "manual mode: " + command.sender + " holds control; hold the deadman to drive";
      break;
    case CommandKind::TakeControl: {
      const std::string from = control_holder_.empty() ? "nobody" : control_holder_;
      dropControl();
      control_holder_ = command.sender;
      ack.reason = "control handed over from " + from + " to " + command.sender;
      break;
    }
    case CommandKind::ReleaseControl:
      dropControl();
      ack.reason = "control released; motion stops until a station takes control";
      break;
    case CommandKind::EmergencyStop: ack.reason = applyEmergencyStop(command.sender, now); break;
  }
}

std::string Controller::applyResume(core::SteadyTime now) {
  if (status_ == ProcedureStatus::Paused) {
    // The timers stand still while paused.
    const core::Duration paused = now - paused_at_.value_or(now);
    step_started_ += paused;
    behavior_started_ += paused;
    data_.condition_since.reset();
    paused_at_.reset();
    status_ = ProcedureStatus::Running;
    return "resumed";
  }
  // After a fault and its reset: re-enter the cut where it is safe to.
  status_ = ProcedureStatus::Running;
  if (in_start_sequence_) {
    enterBehavior(0, now);
  } else if (behavior_index_ < cutIndexOf(BehaviorId::CheckSensorStatus4Cutting)) {
    navigation_guard_ = false;
    data_.move_released = false;  // confirm each move: the move is released again
    enterBehavior(0, now);
  } else {
    cutting_guard_ = false;
    data_.moving_forward_given = false;
    enterBehavior(cutIndexOf(BehaviorId::CheckSensorStatus4Cutting), now);
  }
  return "resumed at " + std::string(behaviorName(sequence()[behavior_index_]));
}

std::string Controller::applyAbort() {
  if (mode_ == Mode::Manual && status_ != ProcedureStatus::Paused &&
      status_ != ProcedureStatus::Halted) {
    mode_ = Mode::Idle;
    dropControl();
    return "manual mode ended: motion stops";
  }
  status_ = ProcedureStatus::Aborted;
  mode_ = Mode::Idle;
  // An ignition lockout may be reset once the procedure is given up.
  supervisor_.releaseIgnitionLockout();
  data_.awaiting = Awaiting::Nothing;
  navigation_guard_ = cutting_guard_ = false;
  return "aborted: the torch is out and motion stops";
}

void Controller::applyReset(core::SteadyTime now, core::CommandAck& ack) {
  const core::Status reset =
      supervisor_.reset(last_sensors_, supervisorContext(last_link_ok_), now);
  if (!reset.ok()) {
    ack.result = core::AckResult::Rejected;
    ack.reason = reset.message();
    return;
  }
  ack.reason = status_ == ProcedureStatus::Halted
                   ? "faults cleared; resume to continue, nothing restarts by itself"
                   : "faults cleared";
  if (status_ == ProcedureStatus::Refused) mode_ = Mode::Idle;
  positioning_.rebase();  // the two are compared afresh from here
  // A reset never starts motion: a deadman held through it must be released and pressed
  // again (a station that was not pressing it presses afresh), and the drive's ramp
  // starts from zero.
  deadman_rearm_ = teleop_.has_value() && teleop_->deadman;
  teleop_drive_mps_ = 0.0;
}

std::string Controller::applyEmergencyStop(const std::string& sender, core::SteadyTime now) {
  const bool already =
      std::any_of(supervisor_.faults().begin(), supervisor_.faults().end(),
                  [](const Fault& f) { return f.cause == FaultCause::EmergencyStop; });
  if (!already) {
    supervisor_.latch(FaultCause::EmergencyStop, "emergency stop from " + sender, now,
                      StopCategory::Category0);
  }
  halt(now);
  dropControl();
  // What the hardware holds until the next tick: nothing moves, no gas, no spark.
  held_.stopMotion();
  held_.extinguish();
  held_.spark = false;
  return already ? "emergency stop already latched"
                 : "emergency stop latched: motion "
                   "stopped, gas shut; reset clears it";
}

void Controller::rememberAccepted(const core::OperatorCommand& command,
                                  std::vector<Answered>::iterator seen,
                                  const core::CommandAck& ack) {
  // Kept in the order of their last accepted command: the origin that has been silent
  // longest is forgotten first, never the one that holds control (a flood of new origins
  // cannot make the robot forget the station that drives it).
  if (seen != answered_.end()) answered_.erase(seen);
  if (answered_.size() >= kMaxOrigins) {
    auto oldest = std::find_if(answered_.begin(), answered_.end(),
                               [&](const Answered& a) { return a.origin != control_holder_; });
    if (oldest != answered_.end()) answered_.erase(oldest);
  }
  answered_.push_back({command.sender, command.seq, ack});
}

ControllerState Controller::state(core::SteadyTime now) const {
  ControllerState s;
  s.mode = mode_;
  s.status = status_;
  s.behavior = behavior();
  if (s.behavior) {
    const BehaviorSpec spec = behaviorSpec(*s.behavior);
    const std::size_t i = std::min(step_index_, spec.actions.size() - 1);
    s.step = spec.actions[i].name;
    s.step_index = static_cast<int>(i);
    s.step_count = static_cast<int>(spec.actions.size());
    const core::SteadyTime until =
        status_ == ProcedureStatus::Paused && paused_at_ ? *paused_at_ : now;
    s.behavior_elapsed_s = core::toSeconds(until - behavior_started_);
    s.step_elapsed_s = core::toSeconds(until - step_started_);
    s.step_timeout_s = spec.actions[i].timeout_s(data_, options_.procedure);
  }
  s.start_sequence = in_start_sequence_;
  s.sequence_index = static_cast<int>(behavior_index_);
  if (procedure_started_) s.procedure_elapsed_s = core::toSeconds(now - *procedure_started_);
  s.cut = data_.cut_index + 1;
  s.cuts = data_.plan ? static_cast<int>(data_.plan->cut_x_m.size()) : 0;
  s.cuts_done = std::min(data_.cut_index, s.cuts);
  s.awaiting = data_.awaiting;
  s.confirm_each_move = options_.procedure.confirm_each_move;
  s.note = data_.note;
  s.torch_lit = supervisor_.torchLit();
  s.faults = supervisor_.faults();
  s.plan = data_.plan;
  s.thickness_m = data_.measured_thickness_m;
  s.parameters = data_.parameters;
  for (int k = 0; k < core::kCommandKindCount; ++k) {
    s.command_blockers[static_cast<std::size_t>(k)] = blocker(static_cast<core::CommandKind>(k));
  }
  s.control_holder = control_holder_;
  s.deadman_held = deadmanHeld(now);
  s.teleop_ignored = teleop_ignored_;
  s.position_m = positioning_.x();
  s.position_source = positioning_.source();
  s.position_fallback = positioning_.fallbackReason();
  return s;
}

}  // namespace apscr::behaviors
