#pragma once

#include "apscr/behaviors/cut_plan.hpp"
#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/time.hpp"

#include <array>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

namespace apscr::sim {

/// The faults the simulator can inject (the dry-run's --fault KIND@CUT:PHASE).
enum class PlantFault : std::uint8_t {
  FlameLoss = 0,           ///< the flame blows out while gas flows
  FlameSensorClogged = 1,  ///< the detector reads "no flame" while the torch burns
  Backfire = 2,
  Obstacle = 3,           ///< something on the fence track ahead of the robot
  UltrasonicFailure = 4,  ///< the ultrasonic sensors report invalid
  PressureDrop = 5,       ///< the oxygen line pressure falls to half
  StuckValve = 6,         ///< the LPG valve sticks where it is
  Tilt = 7,               ///< the base tilts beyond the limit
  LinkLoss = 8,           ///< the radio drops: no station heartbeat reaches the robot
  EmergencyStop = 9,      ///< someone presses an e-stop
};
inline constexpr int kPlantFaultCount = 10;
[[nodiscard]] std::string_view plantFaultName(PlantFault fault);  ///< "flame-loss", ...
[[nodiscard]] std::optional<PlantFault> parsePlantFault(std::string_view name);

/// The travel encoder's own error model (the localization filter's noise model is the robot's
/// belief, and is not this): a scale error (a worn or evenly slipping wheel), a random slip that
/// grows with the square root of the distance, and the counter's resolution.
struct TravelEncoderOptions {
  double scale_error = 0.0;       ///< reading per metre travelled, less one
  double slip_per_sqrt_m = 3e-4;  ///< sigma of the slip, metres per sqrt(metre) travelled
  double resolution_m = 1e-4;     ///< one count
  std::uint64_t seed = 17;
};

/// The simulated travel encoder: counts the true travel along the fence through its error model
/// and reads as the world x of the robot origin it started at.
class TravelEncoder {
 public:
  TravelEncoder(const TravelEncoderOptions& options, double start_x_m);
  /// The robot truly moved `dx_m` along the fence.
  void move(double dx_m);
  [[nodiscard]] double reading() const;

 private:
  TravelEncoderOptions options_;
  double start_x_m_;
  double counted_m_ = 0.0;  ///< what the wheel measured, before the counter's resolution
  std::mt19937_64 rng_;
};

/// The simulated plant: its geometry, physics and noise. Every constant lives here.
struct CuttingPlantOptions {
  core::PlantLayout layout = core::defaultPlantLayout();
  double strip_thickness_m = 0.10;
  double strip_temperature_c = 350.0;
  double start_x_m = 0.5;                ///< robot origin beside the strip's start
  double start_fence_distance_m = 0.13;  ///< before CheckDistance10cm
  double start_yaw_rad = 0.006;          ///< before InitialAlignmentWithLane
  double drive_max_speed_mps = 0.6;
  double drive_max_accel_mps2 = 0.5;
  double brake_decel_mps2 = 1.5;  ///< with drive power removed (stop category 0)
  double boom_max_extension_m = 3.3;
  double boom_max_speed_mps = 0.3;
  double derrick_min_m = 0.0;
  double derrick_max_m = 0.8;
  double derrick_max_speed_mps = 0.1;
  double start_derrick_m = 0.4;
  double tip_rate_radps = 1.0;
  double igniter_travel_s = 1.2;  ///< stepping motor, home to the tip
  double ignition_delay_s = 0.6;  ///< sparking with gas before the flame catches
  /// The torch model: seconds of preheat the starting point needs per millimetre of
  /// thickness at 20 C (hotter steel needs less), and the fastest travel that still cuts
  /// through, in mm/min at a thickness t mm: max_cut_speed_a / (1 + t / max_cut_speed_b).
  double preheat_s_per_mm = 0.6;
  double max_cut_speed_a = 900.0;
  double max_cut_speed_b = 60.0;
  double valve_delay_s = 0.05;
  double pressure_tau_s = 0.5;
  double roller_lead_m = 0.005;  ///< the roller touches the strip this far ahead of the tip
  double fence_sensor_baseline_m = 1.2;
  double ultrasonic_max_m = 5.0;
  double drift_per_m = 0.0005;  ///< lateral random walk per metre driven, std
  // Sensor noise, standard deviations.
  double fence_noise_m = 0.0003;
  double ultrasonic_noise_m = 0.005;
  double thickness_noise_m = 0.0003;
  double pressure_noise_bar = 0.01;
  double tilt_noise_rad = 0.0005;
  /// The floor under the fence is not level: the base rolls by this much at most, rising and
  /// falling over tilt_wavelength_m along the fence (pitch half as much, a quarter wave later);
  /// the inclinometer reads it, the upward camera looks through it. 0: level.
  double tilt_amplitude_rad = 0.0;
  double tilt_wavelength_m = 12.0;
  double gap_noise_m = 0.0002;
  TravelEncoderOptions travel_encoder;
  // Faults.
  double obstacle_ahead_m = 0.5;  ///< where an injected obstacle appears
  double tilt_fault_rad = 0.14;   ///< 8 degrees
  std::uint32_t seed = 1;
};

/// Lays the strip on the conveyor from its start (the operator's --strip): its length and
/// width, the conveyor long enough to hold it, and its thickness.
void placeStrip(CuttingPlantOptions& options, const behaviors::StripSpec& strip);

/// What the simulator knows that the robot's sensors may not tell (for the invariant monitor
/// and the dry-run's report).
struct PlantTruth {
  bool gas_flowing = false;  ///< LPG or preheat oxygen actually open with the master open
  bool flame_lit = false;
  bool cutting_oxygen = false;
  double drive_speed_mps = 0.0;
  double boom_speed_mps = 0.0;
  double derrick_speed_mps = 0.0;
  bool base_moving = false;     ///< any base axis moving
  bool any_motion = false;      ///< base, boom or derrick moving
  bool tip_moving = false;      ///< the torch-tip turret turned in the last step
  bool igniter_moving = false;  ///< the igniter arm travelled in the last step
  bool motor_power = false;     ///< drive_enable as last written: the motors have power
  double torch_y_m = 0.0;
  bool torch_moved_back = false;  ///< while the cutting oxygen was on, back over the kerf
};

/// One finished or partial kerf.
struct Kerf {
  double x_m = 0.0;
  double from_y_m = 0.0;
  double to_y_m = 0.0;
  bool pierced = true;  ///< the start was preheated enough when the cutting oxygen came on
  bool lost = false;    ///< the torch travelled faster than the steel cuts at some point
  [[nodiscard]] bool through(const core::FloorRect& strip) const {
    return pierced && !lost && from_y_m <= strip.min_y_m + 0.01 && to_y_m >= strip.max_y_m - 0.001;
  }
};

/// The simulated robot on the fence beside a hot poor strip: drive, steering, boom and
/// derrick, torch tip, igniter, valves, regulators and flame, with every sensor of the real
/// machine and a fault injector. Time is given to every call; it never reads a clock.
class CuttingPlant final : public behaviors::Hardware {
 public:
  CuttingPlant(CuttingPlantOptions options, core::SteadyTime start);

  [[nodiscard]] behaviors::SensorFrame read(core::SteadyTime now) override;
  [[nodiscard]] core::Status write(const behaviors::ActuatorCommand& command,
                                   core::SteadyTime now) override;

  /// Moves the plant on to time `now` under the last command.
  void step(core::SteadyTime now);

  /// Starts a fault now; it clears by itself after `duration` (the hazard goes away; the
  /// robot's latched fault does not).
  void inject(PlantFault fault, core::Duration duration, core::SteadyTime now);
  [[nodiscard]] bool faultActive(PlantFault fault, core::SteadyTime now) const;
  /// The radio is down (injected link loss): the onboard loop drops station heartbeats.
  [[nodiscard]] bool radioDown(core::SteadyTime now) const {
    return faultActive(PlantFault::LinkLoss, now);
  }

  [[nodiscard]] core::Pose2 truePose() const;
  /// The base's true roll and pitch (the uneven floor and an injected tilt), radians.
  [[nodiscard]] std::pair<double, double> trueRollPitch(core::SteadyTime now) const;
  [[nodiscard]] PlantTruth truth() const;
  [[nodiscard]] const std::vector<Kerf>& kerfs() const { return kerfs_; }
  [[nodiscard]] const CuttingPlantOptions& options() const { return options_; }
  [[nodiscard]] core::FloorRect strip() const { return options_.layout.strip; }
  [[nodiscard]] double torchY() const;
  /// The torch model at this strip: preheat needed, seconds; fastest cutting travel, m/s.
  [[nodiscard]] double preheatNeededS() const;
  [[nodiscard]] double maxCutSpeedMps() const;
  /// Seconds the lit torch has stood over the current starting point.
  [[nodiscard]] double preheatedS() const { return preheat_s_; }

 private:
  [[nodiscard]] double gauss(double sigma);
  [[nodiscard]] bool overStrip() const;

  CuttingPlantOptions options_;
  core::SteadyTime now_;
  std::mt19937 rng_;
  behaviors::ActuatorCommand command_;
  // Mechanics.
  double x_m_;
  double speed_mps_ = 0.0;
  double lateral_m_;  ///< toward the fence from the aligned lane
  double yaw_rad_;
  double lateral_rate_ = 0.0;
  double yaw_rate_ = 0.0;
  double boom_m_ = 0.0;
  double boom_rate_ = 0.0;
  double derrick_m_;
  double derrick_rate_ = 0.0;
  double tip_rad_ = 0.0;
  TravelEncoder encoder_;
  double igniter_ = 0.0;         ///< 0 home .. 1 at the tip
  bool tip_moving_ = false;      // in the last step
  bool igniter_moving_ = false;  // in the last step
  // Gas.
  struct Valve {
    bool open = false;
    double pending_s = 0.0;  ///< time the command has differed from the position
  };
  Valve lpg_, preheat_, cutting_, master_;
  double oxygen_bar_ = 0.0;
  double lpg_bar_ = 0.0;
  bool flame_ = false;
  double spark_s_ = 0.0;

  // Kerfs.
  std::vector<Kerf> kerfs_;
  bool kerf_active_ = false;
  double cut_max_y_ = 0.0;
  bool moved_back_ = false;
  double preheat_s_ = 0.0;
  double preheat_y_ = 0.0;
  // Faults: when each ends (none = not active).
  std::array<std::optional<core::SteadyTime>, kPlantFaultCount> fault_until_{};
};

}  // namespace apscr::sim
