#pragma once

#include "apscr/behaviors/cutting_tables.hpp"
#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/robot_enums.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::behaviors {

// Why the supervisor stopped the robot: core's (shared with the link and the station).
using core::FaultCause;
using core::faultCauseName;
using core::kFaultCauseCount;

/// IEC 60204-1 stop categories: 0 removes drive power at once, 1 is a controlled stop.
enum class StopCategory : std::uint8_t { Category0 = 0, Category1 = 1 };

/// One latched fault.
struct Fault {
  FaultCause cause = FaultCause::BehaviorFailed;
  std::string detail;  ///< what was seen, with values ("flame lost with lpg valve open")
  core::SteadyTime at{};
  StopCategory stop = StopCategory::Category1;
};

/// Limits of the supervisor. Every constant of the safety rules lives here.
struct SupervisorOptions {
  core::Duration max_sensor_age = std::chrono::milliseconds(50);
  /// A sample stamped later than now by more than this is a fault (a clock gone wrong, a forged
  /// or corrupted stamp): it would never go stale.
  core::Duration max_future_stamp = std::chrono::milliseconds(5);
  core::Duration ignition_window = std::chrono::seconds(3);  ///< gas without flame allowed
  /// Ignition attempts (the LPG opening while the torch is out) allowed on one cut; one more
  /// latches a lockout that a reset does not clear until the procedure is aborted.
  int max_ignition_attempts = 3;
  /// After gas flowed without a flame, how long the gas stays shut before another attempt
  /// (the unburnt gas clears); an attempt sooner is refused.
  core::Duration purge_interval = std::chrono::seconds(10);
  core::Duration valve_travel = std::chrono::milliseconds(300);  ///< feedback may lag this long
  core::Duration pressure_grace = std::chrono::milliseconds(200);
  double obstacle_stop_m = 0.6;  ///< nearest echo allowed in the direction of travel
  double fence_target_m = 0.10;
  double fence_band_m = 0.04;         ///< allowed deviation while driving or burning
  double tilt_limit_rad = 0.0873;     ///< 5 degrees
  double oxygen_tolerance_bar = 0.3;  ///< around the insertion table's oxygen pressure
  double lpg_tolerance_bar = 0.05;    ///< beyond the table's LPG range
  double moving_speed_mps = 0.005;    ///< measured drive speed above this counts as moving
  /// A category-1 stop removes the motors' power once the robot stands still, no sooner than
  /// the axes' settling time (the boom, derrick and tip turret have no speed sensor) and at
  /// the latest this long after it latched (the drive stops from full speed in under 1 s).
  core::Duration category1_settle = std::chrono::milliseconds(300);
  core::Duration category1_power_off = std::chrono::seconds(2);
  double thickness_tolerance_m = 0.0005;  ///< gauge resolution above the tables' maximum
};

/// What the supervisor needs to know besides the sensors.
struct SupervisorContext {
  bool link_required = false;  ///< the robot is active: a lost station link stops it
  bool link_ok = true;
  /// The parameters the torch was set to, or none yet: ignition is refused without them.
  std::optional<CuttingParameters> parameters;
  std::optional<double> measured_thickness_m;
  double max_thickness_m = 0.150;
  /// The cut the procedure is on (from 1): ignition attempts are counted per cut.
  int cut = 0;
};

/// The safety layer every tick passes through after the active behavior has asked for its
/// outputs and before anything reaches the hardware. It is a filter on the command, not a
/// behavior: nothing a behavior or a command does skips it. A violation latches a fault and
/// forces the safe state (valves and master closed, spark off, every axis stopped, the tip
/// turret held where it is; motor power off at once for category 0, once stopped for category
/// 1) in the same tick, and the safe state holds until reset() succeeds.
/// Single-threaded: owned by the controller.
class SafetySupervisor {
 public:
  explicit SafetySupervisor(SupervisorOptions options = {});

  /// Applies every rule to this tick's request; returns what goes to the hardware.
  [[nodiscard]] ActuatorCommand filter(const SensorFrame& sensors, const ActuatorCommand& request,
                                       const SupervisorContext& context, core::SteadyTime now);

  /// Latches a fault found by a behavior (a timeout, a refusal) exactly as a rule would.
  void latch(FaultCause cause, std::string detail, core::SteadyTime now,
             StopCategory stop = StopCategory::Category1);

  /// Clears the latched faults when none of their conditions holds any more; otherwise
  /// Refused with the conditions that still hold, and nothing changes.
  [[nodiscard]] core::Status reset(const SensorFrame& sensors, const SupervisorContext& context,
                                   core::SteadyTime now);
  /// The procedure was aborted: the ignition lockout (and the count of attempts) may now be
  /// cleared by a reset. Nothing else changes.
  void releaseIgnitionLockout();
  [[nodiscard]] bool ignitionLockedOut() const { return lockout_; }
  /// How long the purge after unburnt gas still runs at `now` (zero: none).
  [[nodiscard]] core::Duration purgeRemaining(core::SteadyTime now) const;
  /// Ignition attempts so far on the current cut.
  [[nodiscard]] int ignitionAttempts() const { return ignition_attempts_; }

  [[nodiscard]] bool faulted() const { return !faults_.empty(); }
  [[nodiscard]] const std::vector<Fault>& faults() const { return faults_; }
  /// Every fault latched since construction, cleared or not, in order.
  [[nodiscard]] const std::vector<Fault>& history() const { return history_; }
  /// True once a flame has been seen since the gas opened (the torch is lit).
  [[nodiscard]] bool torchLit() const { return lit_; }
  /// The conditions that would stop the robot right now, one line each (for the safety panel
  /// and for reset()).
  [[nodiscard]] std::vector<std::string> activeConditions(const SensorFrame& sensors,
                                                          const SupervisorContext& context,
                                                          core::SteadyTime now) const;
  [[nodiscard]] const SupervisorOptions& options() const { return options_; }

 private:
  struct Violation {
    FaultCause cause;
    std::string detail;
    StopCategory stop;
  };
  void check(const SensorFrame& sensors, const ActuatorCommand& request,
             const SupervisorContext& context, core::SteadyTime now,
             std::vector<Violation>& found) const;
  void sensorChecks(const SensorFrame& sensors, core::SteadyTime now,
                    std::vector<Violation>& found) const;

  SupervisorOptions options_;
  std::vector<Fault> faults_;
  std::vector<Fault> history_;
  ActuatorCommand last_output_;
  bool lit_ = false;
  bool power_removed_ = false;      // a category-1 stop has stood still: motor power off
  std::optional<double> tip_hold_;  // the tip turret's angle when the fault latched
  // Ignition attempts on the current cut, when unburnt gas last stopped, the lockout.
  int ignition_cut_ = -1;
  int ignition_attempts_ = 0;
  std::optional<core::SteadyTime> unburnt_closed_at_;
  bool lockout_ = false;
  std::optional<core::SteadyTime> gas_open_since_;
  std::optional<core::SteadyTime> pressure_bad_since_;
  std::array<std::optional<core::SteadyTime>, 4> valve_mismatch_since_{};
};

}  // namespace apscr::behaviors
