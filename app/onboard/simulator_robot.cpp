#include "simulator_robot.hpp"

namespace apscr::app {

// --- SimulatorRobot -----------------------------------------------------------------------------

void SimulatorRobot::tick(core::SteadyTime now, bool link_ok) { robot_.tick(now, link_ok); }
core::CommandAck SimulatorRobot::handle(const core::OperatorCommand& command,
                                        core::SteadyTime now) {
  return robot_.handle(command, now);
}
bool SimulatorRobot::teleop(const core::TeleopCommand& command, core::SteadyTime now) {
  return robot_.teleop(command, now);
}
core::CommandAck SimulatorRobot::inject(const core::SimFaultRequest& request,
                                        core::SteadyTime now) {
  return robot_.inject(request, now);
}
std::vector<std::string> SimulatorRobot::simFaults() const {
  std::vector<std::string> names;
  for (int k = 0; k < sim::kPlantFaultCount; ++k) {
    names.emplace_back(sim::plantFaultName(static_cast<sim::PlantFault>(k)));
  }
  return names;
}
void SimulatorRobot::latchFault(behaviors::FaultCause cause, std::string detail,
                                core::SteadyTime now) {
  robot_.controller().latchFault(cause, std::move(detail), now);
}
core::Status SimulatorRobot::writeSafe(core::SteadyTime now) {
  return robot_.plant().writeSafe(now);
}
const behaviors::Controller& SimulatorRobot::controller() const { return robot_.controller(); }
const behaviors::SensorFrame& SimulatorRobot::lastSensors() const { return robot_.lastSensors(); }
const behaviors::ActuatorCommand& SimulatorRobot::lastOutput() const { return robot_.lastOutput(); }
bool SimulatorRobot::radioDown(core::SteadyTime now) const { return robot_.plant().radioDown(now); }

const behaviors::RunRecorder& SimulatorRobot::record() const { return robot_.record(); }

}  // namespace apscr::app
