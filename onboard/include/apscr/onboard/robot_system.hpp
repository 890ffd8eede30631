#pragma once

#include "apscr/behaviors/controller.hpp"
#include "apscr/behaviors/hardware.hpp"
#include "apscr/behaviors/run_record.hpp"
#include "apscr/core/commands.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/status.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apscr::onboard {

/// What the onboard loop drives: the controller on some hardware, one tick at a time.
class RobotSystem {
 public:
  virtual ~RobotSystem() = default;
  /// One controller tick at `now`: read every sensor, run the controller and its supervisor,
  /// write the result.
  virtual void tick(core::SteadyTime now, bool link_ok) = 0;
  /// Answers one operator command; an emergency stop reaches the hardware at once.
  [[nodiscard]] virtual core::CommandAck handle(const core::OperatorCommand& command,
                                                core::SteadyTime now) = 0;
  virtual bool teleop(const core::TeleopCommand& command, core::SteadyTime now) = 0;
  /// A station's request for a plant fault: only the plant simulator has them.
  [[nodiscard]] virtual core::CommandAck inject(const core::SimFaultRequest& request,
                                                core::SteadyTime now) = 0;
  /// The faults inject() takes (empty: a real robot).
  [[nodiscard]] virtual std::vector<std::string> simFaults() const { return {}; }
  /// Latches a fault found by the loop (a stall, outputs not written).
  virtual void latchFault(behaviors::FaultCause cause, std::string detail,
                          core::SteadyTime now) = 0;
  /// Writes the safe state to the hardware at once (a signal, an exception, exit).
  [[nodiscard]] virtual core::Status writeSafe(core::SteadyTime now) = 0;
  /// The localization's newest fused position, for the controller's positioning.
  virtual void setFusedPosition(std::optional<behaviors::FusedPosition> fused) = 0;

  [[nodiscard]] virtual const behaviors::Controller& controller() const = 0;
  [[nodiscard]] virtual const behaviors::SensorFrame& lastSensors() const = 0;
  [[nodiscard]] virtual const behaviors::ActuatorCommand& lastOutput() const = 0;
  /// The run so far: phases and latched faults with their response times (the dry run's).
  [[nodiscard]] virtual const behaviors::RunRecorder& record() const = 0;
  /// The simulated radio is down (station samples are lost on the air).
  [[nodiscard]] virtual bool radioDown(core::SteadyTime /*now*/) const { return false; }
  /// The procedure will not move on by itself: finished, refused, aborted or halted.
  [[nodiscard]] bool settled() const;
};

/// The controller on a real robot's hardware (the I/O board over its field bus): nothing of
/// the simulator. A write that does not reach the actuators latches a fault.
class HardwareRobot final : public RobotSystem {
 public:
  HardwareRobot(behaviors::ControllerOptions options, behaviors::CuttingTables tables,
                behaviors::Hardware& hardware);
  void tick(core::SteadyTime now, bool link_ok) override;
  core::CommandAck handle(const core::OperatorCommand& command, core::SteadyTime now) override;
  bool teleop(const core::TeleopCommand& command, core::SteadyTime now) override;
  core::CommandAck inject(const core::SimFaultRequest& request, core::SteadyTime now) override;
  void latchFault(behaviors::FaultCause cause, std::string detail, core::SteadyTime now) override;
  core::Status writeSafe(core::SteadyTime now) override;
  void setFusedPosition(std::optional<behaviors::FusedPosition> fused) override {
    controller_.setFusedPosition(fused);
  }
  const behaviors::Controller& controller() const override { return controller_; }
  const behaviors::SensorFrame& lastSensors() const override { return sensors_; }
  const behaviors::ActuatorCommand& lastOutput() const override { return output_; }
  const behaviors::RunRecorder& record() const override { return record_; }
  /// The last write's failure, if the last write failed.
  [[nodiscard]] const std::optional<std::string>& writeProblem() const { return write_problem_; }

 private:
  void write(core::SteadyTime now);
  behaviors::Controller controller_;
  behaviors::Hardware& hardware_;
  behaviors::SensorFrame sensors_;
  behaviors::ActuatorCommand output_;
  bool last_link_ = false;
  std::optional<std::string> write_problem_;
  behaviors::RunRecorder record_;
};

}  // namespace apscr::onboard
