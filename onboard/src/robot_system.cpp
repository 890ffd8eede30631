#include "apscr/onboard/robot_system.hpp"

#include <cmath>

namespace apscr::onboard {

using behaviors::ProcedureStatus;

bool RobotSystem::settled() const {
  const ProcedureStatus s = controller().status();
  return s == ProcedureStatus::Finished || s == ProcedureStatus::Refused ||
         s == ProcedureStatus::Aborted || s == ProcedureStatus::Halted;
}

// --- HardwareRobot ------------------------------------------------------------------------------

HardwareRobot::HardwareRobot(behaviors::ControllerOptions options, behaviors::CuttingTables tables,
                             behaviors::Hardware& hardware)
    : controller_(std::move(options), std::move(tables)), hardware_(hardware) {}

void HardwareRobot::write(core::SteadyTime now) {
  const core::Status s = hardware_.write(output_, now);
  if (s.ok()) {
    write_problem_.reset();
    return;
  }
  write_problem_ = s.message();
  // The actuators may not hold what the controller believes: stop, latched until a reset.
  controller_.latchFault(behaviors::FaultCause::BehaviorFailed,
                         "outputs not written: " + s.message(), now);
}

void HardwareRobot::tick(core::SteadyTime now, bool link_ok) {
  last_link_ = link_ok;
  const std::optional<behaviors::BehaviorId> behavior = controller_.behavior();
  sensors_ = hardware_.read(now);
  output_ = controller_.tick(sensors_, link_ok, now);
  write(now);
  // Moving, as far as the robot can tell: anything commanded, or the drive's encoder not still
  // (or not known to be).
  constexpr double kStillMps = 0.005;
  const bool moving = output_.anyMotion() || !sensors_.drive_speed_mps.valid ||
                      !(std::abs(sensors_.drive_speed_mps.value) < kStillMps);
  record_.observe(controller_, behavior, output_, moving, now);
}

core::CommandAck HardwareRobot::handle(const core::OperatorCommand& command, core::SteadyTime now) {
  core::CommandAck ack = controller_.handle(command, now);
  if (command.kind == core::CommandKind::EmergencyStop && !ack.duplicate) {
    // The stop reaches the actuators at once: one supervised pass on the last sensors.
    output_ = controller_.tick(sensors_, last_link_, now);
    write(now);
  }
  return ack;
}

bool HardwareRobot::teleop(const core::TeleopCommand& command, core::SteadyTime now) {
  return controller_.teleop(command, now);
}

core::CommandAck HardwareRobot::inject(const core::SimFaultRequest& request, core::SteadyTime now) {
  core::CommandAck ack;
  ack.command_id = request.command_id;
  ack.sender = request.sender;
  ack.seq = request.seq;
  ack.robot_ns = core::toNanoseconds(now);
  ack.result = core::AckResult::Rejected;
  ack.reason = "this robot runs on real hardware, not the plant simulator: no fault to inject";
  return ack;
}

void HardwareRobot::latchFault(behaviors::FaultCause cause, std::string detail,
                               core::SteadyTime now) {
  controller_.latchFault(cause, std::move(detail), now);
}

core::Status HardwareRobot::writeSafe(core::SteadyTime now) {
  output_ = behaviors::ActuatorCommand{};
  return hardware_.writeSafe(now);
}

}  // namespace apscr::onboard
