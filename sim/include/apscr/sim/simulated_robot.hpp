#pragma once

#include "apscr/behaviors/controller.hpp"
#include "apscr/behaviors/run_record.hpp"
#include "apscr/core/status.hpp"
#include "apscr/sim/cutting_plant.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace apscr::sim {

/// A fault to inject when the procedure enters a phase of a cut ("flame-loss@2:StartFiring").
struct FaultSpec {
  PlantFault kind = PlantFault::FlameLoss;
  int cut = 1;  ///< counts from 1
  behaviors::BehaviorId phase = behaviors::BehaviorId::Preheating4Cutting;
  core::Duration duration = std::chrono::seconds(10);  ///< how long the hazard lasts
};
/// Parses KIND@CUT:PHASE; InvalidArgument naming the part that is wrong.
[[nodiscard]] core::Expected<FaultSpec> parseFaultSpec(std::string_view text);

/// An invariant of the controller that was seen broken.
struct Violation {
  std::string what;
  core::SteadyTime at{};
};

/// Watches the plant's truth and the controller's output every tick and records every
/// breach of the safety invariants: no gas without flame beyond the ignition window, no base
/// motion while the torch burns, no output and no restart while a fault is latched or before
/// the operator resumes, every hazard latched within two ticks, no fault cleared without a
/// reset, and the torch never back over a finished part of a cut.
class InvariantMonitor {
 public:
  explicit InvariantMonitor(core::Duration ignition_window = std::chrono::seconds(3));
  void observe(const behaviors::Controller& controller, const CuttingPlant& plant,
               const behaviors::ActuatorCommand& output, bool link_ok, core::SteadyTime now);
  /// Every command and its answer, so resumes and resets are known.
  void onCommand(const core::OperatorCommand& command, const core::CommandAck& ack);
  [[nodiscard]] const std::vector<Violation>& violations() const { return violations_; }

 private:
  void record(std::string what, core::SteadyTime now);
  core::Duration ignition_window_;
  std::vector<Violation> violations_;
  std::optional<core::SteadyTime> unlit_gas_since_;
  bool unlit_gas_reported_ = false;
  bool moving_lit_reported_ = false;
  bool lit_since_gas_ = false;
  bool moved_back_reported_ = false;
  int unlatched_hazard_ticks_ = 0;
  bool prev_faulted_ = false;
  bool prev_estop_ = false;
  double prev_speed_ = 0.0;
  bool estop_motion_reported_ = false;
  bool power_kept_reported_ = false;
  std::optional<core::SteadyTime> faulted_since_;
  behaviors::ProcedureStatus prev_status_ = behaviors::ProcedureStatus::NotStarted;
  bool resume_accepted_ = false;
  bool reset_accepted_ = false;
  /// A Moving Forward accepted and not yet used by an opening of the cutting oxygen.
  bool moving_forward_accepted_ = false;
  /// Under confirm each move: a release-move accepted in this MovingNextCuttingPosition.
  bool release_accepted_ = false;
  bool unreleased_move_reported_ = false;
  bool prev_cutting_oxygen_ = false;
};

/// One behavior as it ran, and one latched fault with its response times (RunRecorder).
using PhaseRecord = behaviors::PhaseRecord;
using FaultRecord = behaviors::FaultRecord;

/// One injected fault and when it started.
struct InjectionRecord {
  FaultSpec spec;
  core::SteadyTime at{};
};

/// Settings of a simulated robot.
struct SimulatedRobotOptions {
  behaviors::ControllerOptions controller;
  CuttingPlantOptions plant;
  std::vector<FaultSpec> faults;
};

/// The controller on the simulated plant, with the fault injector and the invariant monitor:
/// what apscr-onboard --sim runs, and what the tests drive through hours of plant time.
/// Copyable. Single-threaded; time is given to every call.
class SimulatedRobot {
 public:
  SimulatedRobot(SimulatedRobotOptions options, behaviors::CuttingTables tables,
                 core::SteadyTime start);

  /// One controller tick at `now`: inject due faults, read every sensor, run the controller
  /// and its supervisor, write the result to the plant, check the invariants.
  void tick(core::SteadyTime now, bool link_ok = true);
  /// Answers one operator command; an emergency stop is also applied to the plant at once
  /// (one supervised pass at `now`), not at the next tick.
  core::CommandAck handle(const core::OperatorCommand& command, core::SteadyTime now);
  bool teleop(const core::TeleopCommand& command, core::SteadyTime now);
  /// Answers a station's request to start a plant fault now (apscr_sim_fault): accepted
  /// ("flame-loss for 10 s") and injected at once, or rejected naming what is wrong (an
  /// unknown fault, with the list). A request numbered not above the sender's last is a
  /// duplicate: not injected, not answered again.
  core::CommandAck inject(const core::SimFaultRequest& request, core::SteadyTime now);

  [[nodiscard]] behaviors::Controller& controller() { return controller_; }
  [[nodiscard]] const behaviors::Controller& controller() const { return controller_; }
  [[nodiscard]] CuttingPlant& plant() { return plant_; }
  [[nodiscard]] const CuttingPlant& plant() const { return plant_; }
  [[nodiscard]] const InvariantMonitor& monitor() const { return monitor_; }
  [[nodiscard]] const behaviors::RunRecorder& record() const { return record_; }
  [[nodiscard]] const std::vector<PhaseRecord>& phases() const { return record_.phases(); }
  [[nodiscard]] const std::vector<FaultRecord>& faults() const { return record_.faults(); }
  [[nodiscard]] const std::vector<InjectionRecord>& injections() const { return injections_; }
  [[nodiscard]] const behaviors::ActuatorCommand& lastOutput() const { return output_; }
  [[nodiscard]] const behaviors::SensorFrame& lastSensors() const { return sensors_; }
  /// The procedure will not move on by itself: finished, refused, aborted or halted.
  [[nodiscard]] bool settled() const;

 private:
  behaviors::Controller controller_;
  CuttingPlant plant_;
  InvariantMonitor monitor_;
  std::vector<FaultSpec> pending_faults_;
  std::vector<InjectionRecord> injections_;
  behaviors::RunRecorder record_;
  behaviors::ActuatorCommand output_;
  behaviors::SensorFrame sensors_;
  bool last_link_ = true;
  std::map<std::string, std::uint32_t> last_request_seq_;  ///< per sender, of inject()
};

}  // namespace apscr::sim
