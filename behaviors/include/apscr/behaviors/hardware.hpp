#pragma once

#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace apscr::behaviors {

/// The robot's sensors as the motion controller samples them (the source's Figures 3-5 and
/// section 3.2: digital inputs, ADC channels, serial devices). Every value carries the time it
/// was measured and whether the device reported it valid; the supervisor refuses stale ones.
/// Frames: x along the fence (world +x), "out" across the strip (world +y), heights up.
struct SensorFrame {
  core::Stamped<bool> emergency_stop;  ///< DI: true while any e-stop button is pressed
  core::Stamped<bool> flame;           ///< DI: UV flame detector sees the torch flame
  core::Stamped<bool> backfire;        ///< DI: flashback arrestor's trip contact
  /// Ultrasonic obstacle ranges along the fence, metres to the nearest echo (serial).
  core::Stamped<double> ultrasonic_front_m;  ///< looking world +x
  core::Stamped<double> ultrasonic_rear_m;   ///< looking world -x
  /// Guide-fence distance sensors at the front and rear of the base, metres (ADC).
  core::Stamped<double> fence_front_m;
  core::Stamped<double> fence_rear_m;
  core::Stamped<bool> roller_switch;            ///< DI: torch-holder roller touches the strip
  core::Stamped<double> strip_thickness_m;      ///< thickness gauge under the boom (serial)
  core::Stamped<double> inclinometer_roll_rad;  ///< two-axis inclinometer (serial)
  core::Stamped<double> inclinometer_pitch_rad;
  core::Stamped<double> oxygen_pressure_bar;  ///< regulated oxygen line pressure (ADC)
  core::Stamped<double> lpg_pressure_bar;     ///< regulated LPG line pressure (ADC)
  core::Stamped<double> drive_position_m;     ///< travel encoder, world x of the robot origin
  core::Stamped<double> drive_speed_mps;
  core::Stamped<double> boom_extension_m;     ///< boom encoder: 0 = parked over the base
  core::Stamped<double> derrick_height_m;     ///< torch tip height above the conveyor rollers
  core::Stamped<double> torch_gap_m;          ///< torch tip to the strip surface (gap sensor)
  core::Stamped<double> torch_tip_angle_rad;  ///< torch-tip rotation encoder
  core::Stamped<bool> igniter_arm_out;        ///< DI: igniter arm at the torch tip
  core::Stamped<bool> igniter_arm_home;       ///< DI: igniter arm parked
  /// Valve position feedback contacts (DI): true = open.
  core::Stamped<bool> lpg_valve_open;
  core::Stamped<bool> preheat_oxygen_valve_open;
  core::Stamped<bool> cutting_oxygen_valve_open;
  core::Stamped<bool> master_shutoff_open;  ///< the tanks' master solenoid
};

/// Everything the controller commands in one tick (DO, DAC, stepper, serial). Motion rates are
/// rates for this tick; valves and setpoints hold until changed. The safe state is the value
/// every field has by default.
struct ActuatorCommand {
  bool drive_enable = false;         ///< drive power; false = stop category 0 (power removed)
  double drive_speed_mps = 0.0;      ///< along the fence
  double lateral_speed_mps = 0.0;    ///< steering correction toward (+) / away from the fence
  double yaw_rate_radps = 0.0;       ///< steering correction of heading
  double boom_speed_mps = 0.0;       ///< extension rate, + = out
  double derrick_speed_mps = 0.0;    ///< torch holder height rate, + = up
  double torch_tip_angle_rad = 0.0;  ///< torch-tip rotation setpoint (selects the tip)
  bool igniter_arm_out = false;      ///< stepping motor: roll the arm out to the tip
  bool spark = false;                ///< spark plug
  bool master_shutoff = false;       ///< open the tanks' master solenoid
  bool lpg_valve = false;
  bool preheat_oxygen_valve = false;
  bool cutting_oxygen_valve = false;
  double oxygen_setpoint_bar = 0.0;  ///< oxygen regulator (DAC)
  double lpg_setpoint_bar = 0.0;     ///< LPG regulator (DAC)

  /// True when any gas valve (not the master) is commanded open.
  [[nodiscard]] bool anyGasValve() const {
    return lpg_valve || preheat_oxygen_valve || cutting_oxygen_valve;
  }
  /// True when any axis is commanded to move.
  [[nodiscard]] bool anyMotion() const {
    return drive_speed_mps != 0.0 || lateral_speed_mps != 0.0 || yaw_rate_radps != 0.0 ||
           boom_speed_mps != 0.0 || derrick_speed_mps != 0.0;
  }
  /// Closes every valve (master included) and stops the spark: the torch goes out.
  void extinguish() {
    lpg_valve = preheat_oxygen_valve = cutting_oxygen_valve = false;
    master_shutoff = false;
    spark = false;
  }
  /// Zeroes every motion rate; the drives decelerate under their own limits.
  void stopMotion() {
    drive_speed_mps = lateral_speed_mps = yaw_rate_radps = 0.0;
    boom_speed_mps = derrick_speed_mps = 0.0;
  }
};

/// The robot's hardware, real or simulated: the onboard loop reads every sensor once per tick,
/// runs the controller, and writes the supervisor's output back (ros2_control's read/update/
/// write). Implementations block at most for their bounded bus timeout.
class Hardware {
 public:
  virtual ~Hardware() = default;
  /// Samples every sensor as of `now`. A sensor the hardware could not read is marked invalid,
  /// never left with an old value that looks fresh.
  [[nodiscard]] virtual SensorFrame read(core::SteadyTime now) = 0;
  /// Applies one tick's command. Not ok when the command did not reach the actuators (a bus
  /// error) or was refused (a value not finite or out of the output's range: then the safe state
  /// is written instead); the message names what and where.
  [[nodiscard]] virtual core::Status write(const ActuatorCommand& command,
                                           core::SteadyTime now) = 0;
  /// Writes the safe state (every valve and the master closed, spark off, every axis stopped,
  /// drive power off): on a fault of the loop, on a signal, on exit.
  [[nodiscard]] virtual core::Status writeSafe(core::SteadyTime now) {
    return write(ActuatorCommand{}, now);
  }
};

/// One field of SensorFrame by name: a contact (`bit`) or a measurement (`number`); exactly one
/// of the two is set. The one list of the robot's sensors: reports, the sensor health and the
/// field bus's register map all go through it.
struct SensorFieldRef {
  std::string_view name;
  core::Stamped<bool> SensorFrame::*bit = nullptr;
  core::Stamped<double> SensorFrame::*number = nullptr;
};
inline constexpr std::size_t kSensorFieldCount = 25;
/// Every field of SensorFrame, in declaration order.
[[nodiscard]] const std::array<SensorFieldRef, kSensorFieldCount>& sensorFieldRefs();

/// One field of ActuatorCommand by name: an on/off output (`bit`) or a number (`number`).
struct CommandFieldRef {
  std::string_view name;
  bool ActuatorCommand::*bit = nullptr;
  double ActuatorCommand::*number = nullptr;
};
inline constexpr std::size_t kCommandFieldCount = 15;
/// Every field of ActuatorCommand, in declaration order.
[[nodiscard]] const std::array<CommandFieldRef, kCommandFieldCount>& commandFieldRefs();

/// A sensor field of SensorFrame, for reports ("ultrasonic_front_m invalid").
struct SensorField {
  std::string_view name;
  bool valid;
  core::SteadyTime stamp;
  double value;  ///< booleans as 0 / 1
};
/// Every field of a frame with its name, validity and stamp, in declaration order.
[[nodiscard]] std::array<SensorField, kSensorFieldCount> sensorFields(const SensorFrame& frame);

/// How a sensor's sample stands at `now`. The one rule for the supervisor and the sensor health.
enum class SampleState : std::uint8_t {
  Ok = 0,
  ReportedInvalid = 1,  ///< the device (or the bus) says the sample is not good
  NotFinite = 2,        ///< a number that is NaN or infinite: every comparison would pass it
  FromTheFuture = 3,    ///< stamped later than now by more than the bound: it would never age
  Stale = 4,            ///< older than allowed
};
[[nodiscard]] SampleState sampleState(const SensorField& field, core::SteadyTime now,
                                      core::Duration max_age, core::Duration max_future);

}  // namespace apscr::behaviors
