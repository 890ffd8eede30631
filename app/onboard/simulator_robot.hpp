#pragma once

#include "apscr/onboard/robot_system.hpp"
#include "apscr/sim/simulated_robot.hpp"

namespace apscr::app {

/// The built-in plant simulator (apscr-onboard --sim): the controller, the plant, its fault
/// injector and invariant monitor, all in sim::SimulatedRobot.
class SimulatorRobot final : public onboard::RobotSystem {
 public:
  explicit SimulatorRobot(sim::SimulatedRobot& robot) : robot_(robot) {}
  void tick(core::SteadyTime now, bool link_ok) override;
  core::CommandAck handle(const core::OperatorCommand& command, core::SteadyTime now) override;
  bool teleop(const core::TeleopCommand& command, core::SteadyTime now) override;
  core::CommandAck inject(const core::SimFaultRequest& request, core::SteadyTime now) override;
  std::vector<std::string> simFaults() const override;
  void latchFault(behaviors::FaultCause cause, std::string detail, core::SteadyTime now) override;
  core::Status writeSafe(core::SteadyTime now) override;
  void setFusedPosition(std::optional<behaviors::FusedPosition> fused) override {
    robot_.controller().setFusedPosition(fused);
  }
  const behaviors::Controller& controller() const override;
  const behaviors::SensorFrame& lastSensors() const override;
  const behaviors::ActuatorCommand& lastOutput() const override;
  const behaviors::RunRecorder& record() const override;
  bool radioDown(core::SteadyTime now) const override;
  [[nodiscard]] sim::SimulatedRobot& simulated() { return robot_; }
  [[nodiscard]] const sim::SimulatedRobot& simulated() const { return robot_; }

 private:
  sim::SimulatedRobot& robot_;
};

}  // namespace apscr::app
