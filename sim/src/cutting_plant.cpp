#include "apscr/sim/cutting_plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace apscr::sim {
namespace {

constexpr std::array<std::string_view, kPlantFaultCount> kFaultNames = {
    "flame-loss",    "flame-sensor-clogged", "backfire", "obstacle",  "ultrasonic-failure",
    "pressure-drop", "stuck-valve",          "tilt",     "link-loss", "estop"};

/// Moves `value` toward `target` by at most `max_step`.
double approach(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}

template <typename T>
core::Stamped<T> stamped(T value, core::SteadyTime now, bool valid = true) {
  return {value, now, valid};
}

}  // namespace

std::string_view plantFaultName(PlantFault fault) {
  const auto i = static_cast<std::size_t>(fault);
  return i < kFaultNames.size() ? kFaultNames[i] : std::string_view{"unknown"};
}

std::optional<PlantFault> parsePlantFault(std::string_view name) {
  for (std::size_t i = 0; i < kFaultNames.size(); ++i) {
    if (kFaultNames[i] == name) return static_cast<PlantFault>(i);
  }
  return std::nullopt;
}

CuttingPlant::CuttingPlant(CuttingPlantOptions options, core::SteadyTime start)
    : options_(std::move(options)),
      now_(start),
      rng_(options_.seed),
      x_m_(options_.start_x_m),
      lateral_m_(0.10 - options_.start_fence_distance_m),
      yaw_rad_(options_.start_yaw_rad),
      derrick_m_(options_.start_derrick_m),
      encoder_(options_.travel_encoder, options_.start_x_m) {}

TravelEncoder::TravelEncoder(const TravelEncoderOptions& options, double start_x_m)
    : options_(options), start_x_m_(start_x_m), rng_(options.seed) {}

void TravelEncoder::move(double dx_m) {
  if (dx_m == 0.0) return;
  double slip = 0.0;
  if (options_.slip_per_sqrt_m > 0.0) {
    slip = std::normal_distribution<double>(
        0.0, options_.slip_per_sqrt_m * std::sqrt(std::abs(dx_m)))(rng_);
  }
  counted_m_ += dx_m * (1.0 + options_.scale_error) + slip;
}

double TravelEncoder::reading() const {
  const double counted =
      options_.resolution_m > 0.0
          ? std::round(counted_m_ / options_.resolution_m) * options_.resolution_m
          : counted_m_;
  return start_x_m_ + counted;
}

double CuttingPlant::gauss(double sigma) {
  return sigma > 0.0 ? std::normal_distribution<double>(0.0, sigma)(rng_) : 0.0;
}

bool CuttingPlant::faultActive(PlantFault fault, core::SteadyTime now) const {
  const auto& until = fault_until_[static_cast<std::size_t>(fault)];
  return until && now < *until;
}

void CuttingPlant::inject(PlantFault fault, core::Duration duration, core::SteadyTime now) {
  fault_until_[static_cast<std::size_t>(fault)] = now + duration;
  if (fault == PlantFault::FlameLoss) {
    // Blown out at this instant; gas keeps flowing until the valves close.
    flame_ = false;
    spark_s_ = 0.0;
  }
}

double CuttingPlant::preheatNeededS() const {
  const double hot =
      std::clamp(1.0 - 0.3 * (options_.strip_temperature_c - 20.0) / 500.0, 0.4, 1.0);
  return options_.preheat_s_per_mm * options_.strip_thickness_m * 1000.0 * hot;
}

double CuttingPlant::maxCutSpeedMps() const {
  const double t_mm = options_.strip_thickness_m * 1000.0;
  return options_.max_cut_speed_a / (1.0 + t_mm / options_.max_cut_speed_b) / 60000.0;
}

double CuttingPlant::torchY() const {
  return options_.layout.robot_lane_y_m + lateral_m_ + options_.layout.boom_base_m + boom_m_;
}

bool CuttingPlant::overStrip() const {
  const core::FloorRect& s = options_.layout.strip;
  return x_m_ >= s.min_x_m && x_m_ <= s.max_x_m && torchY() >= s.min_y_m - 0.01 &&
         torchY() <= s.max_y_m;
}

core::Pose2 CuttingPlant::truePose() const {
  return {x_m_, options_.layout.robot_lane_y_m + lateral_m_, yaw_rad_};
}

std::pair<double, double> CuttingPlant::trueRollPitch(core::SteadyTime now) const {
  double roll = faultActive(PlantFault::Tilt, now) ? options_.tilt_fault_rad : 0.0;
  double pitch = 0.0;
  if (options_.tilt_amplitude_rad != 0.0 && options_.tilt_wavelength_m > 0.0) {
    const double phase = 2.0 * std::numbers::pi * x_m_ / options_.tilt_wavelength_m;
    roll += options_.tilt_amplitude_rad * std::sin(phase);
    pitch += 0.5 * options_.tilt_amplitude_rad * std::cos(phase);
  }
  return {roll, pitch};
}

PlantTruth CuttingPlant::truth() const {
  PlantTruth t;
  t.gas_flowing = master_.open && (lpg_.open || preheat_.open);
  t.flame_lit = flame_;
  t.cutting_oxygen = master_.open && cutting_.open;
  t.drive_speed_mps = speed_mps_;
  t.boom_speed_mps = boom_rate_;
  t.derrick_speed_mps = derrick_rate_;
  t.base_moving =
      std::abs(speed_mps_) > 0.001 || std::abs(lateral_rate_) > 1e-4 || std::abs(yaw_rate_) > 1e-4;
  t.any_motion = t.base_moving || std::abs(boom_rate_) > 1e-4 || std::abs(derrick_rate_) > 1e-4;
  t.tip_moving = tip_moving_;
  t.igniter_moving = igniter_moving_;
  t.motor_power = command_.drive_enable;
  t.torch_y_m = torchY();
  t.torch_moved_back = moved_back_;
  return t;
}

behaviors::SensorFrame CuttingPlant::read(core::SteadyTime now) {
  step(now);
  const core::FloorRect& strip = options_.layout.strip;
  const double thickness = options_.strip_thickness_m;
  behaviors::SensorFrame f;
  f.emergency_stop = stamped(faultActive(PlantFault::EmergencyStop, now), now);
  f.flame = stamped(flame_ && !faultActive(PlantFault::FlameSensorClogged, now), now);
  f.backfire = stamped(faultActive(PlantFault::Backfire, now), now);
  const bool ultrasonic_ok = !faultActive(PlantFault::UltrasonicFailure, now);
  const double half = 0.5 * options_.layout.robot_length_m;
  double ahead = options_.ultrasonic_max_m;
  if (const auto& until = fault_until_[static_cast<std::size_t>(PlantFault::Obstacle)];
      until && now < *until) {
    ahead = options_.obstacle_ahead_m;
  }
  (void)half;
  f.ultrasonic_front_m = stamped(ahead + gauss(options_.ultrasonic_noise_m), now, ultrasonic_ok);
  f.ultrasonic_rear_m =
      stamped(options_.ultrasonic_max_m + gauss(options_.ultrasonic_noise_m), now, ultrasonic_ok);
  const double b = 0.5 * options_.fence_sensor_baseline_m;
  f.fence_front_m = stamped(0.10 - lateral_m_ - yaw_rad_ * b + gauss(options_.fence_noise_m), now);
  f.fence_rear_m = stamped(0.10 - lateral_m_ + yaw_rad_ * b + gauss(options_.fence_noise_m), now);
  const double ty = torchY();
  const bool beside_strip = x_m_ >= strip.min_x_m && x_m_ <= strip.max_x_m;
  const bool roller = beside_strip && ty >= strip.min_y_m - options_.roller_lead_m &&
                      ty <= strip.max_y_m && derrick_m_ <= thickness + 0.02;
  f.roller_switch = stamped(roller, now);
  f.strip_thickness_m = stamped(beside_strip ? thickness + gauss(options_.thickness_noise_m) : 0.0,
                                now, beside_strip);
  const auto [roll, pitch] = trueRollPitch(now);
  f.inclinometer_roll_rad = stamped(roll + gauss(options_.tilt_noise_rad), now);
  f.inclinometer_pitch_rad = stamped(pitch + gauss(options_.tilt_noise_rad), now);
  f.oxygen_pressure_bar = stamped(oxygen_bar_ + gauss(options_.pressure_noise_bar), now);
  f.lpg_pressure_bar = stamped(lpg_bar_ + gauss(options_.pressure_noise_bar * 0.2), now);
  f.drive_position_m = stamped(encoder_.reading(), now);
  f.drive_speed_mps = stamped(speed_mps_, now);
  f.boom_extension_m = stamped(boom_m_, now);
  f.derrick_height_m = stamped(derrick_m_, now);
  f.torch_gap_m = stamped(
      (overStrip() ? derrick_m_ - thickness : derrick_m_) + gauss(options_.gap_noise_m), now);
  f.torch_tip_angle_rad = stamped(tip_rad_, now);
  f.igniter_arm_out = stamped(igniter_ >= 1.0, now);
  f.igniter_arm_home = stamped(igniter_ <= 0.0, now);
  f.lpg_valve_open = stamped(lpg_.open, now);
  f.preheat_oxygen_valve_open = stamped(preheat_.open, now);
  f.cutting_oxygen_valve_open = stamped(cutting_.open, now);
  f.master_shutoff_open = stamped(master_.open, now);
  return f;
}

void placeStrip(CuttingPlantOptions& options, const behaviors::StripSpec& strip) {
  core::PlantLayout& layout = options.layout;
  layout.strip.max_x_m = layout.strip.min_x_m + strip.length_m;
  layout.strip.max_y_m = layout.strip.min_y_m + strip.width_m;
  layout.conveyor.max_x_m = std::max(layout.conveyor.max_x_m, layout.strip.max_x_m + 4.0);
  options.strip_thickness_m = strip.thickness_m;
}

core::Status CuttingPlant::write(const behaviors::ActuatorCommand& command, core::SteadyTime now) {
  step(now);
  command_ = command;
  return {};
}

void CuttingPlant::step(core::SteadyTime now) {
  const double dt = core::toSeconds(now - now_);
  if (dt <= 0.0) return;
  now_ = now;
  const behaviors::ActuatorCommand& c = command_;

  // Drive along the fence: acceleration limit; without power the brake stops it.
  const double old_x = x_m_;
  if (c.drive_enable) {
    const double target =
        std::clamp(c.drive_speed_mps, -options_.drive_max_speed_mps, options_.drive_max_speed_mps);
    speed_mps_ = approach(speed_mps_, target, options_.drive_max_accel_mps2 * dt);
  } else {
    speed_mps_ = approach(speed_mps_, 0.0, options_.brake_decel_mps2 * dt);
  }
  x_m_ += speed_mps_ * dt;
  encoder_.move(x_m_ - old_x);
  lateral_m_ += gauss(options_.drift_per_m * std::sqrt(std::abs(x_m_ - old_x)));
  lateral_rate_ = c.drive_enable ? std::clamp(c.lateral_speed_mps, -0.05, 0.05) : 0.0;
  yaw_rate_ = c.drive_enable ? std::clamp(c.yaw_rate_radps, -0.05, 0.05) : 0.0;
  lateral_m_ += lateral_rate_ * dt;
  yaw_rad_ += yaw_rate_ * dt;

  // Boom, derrick, torch tip, igniter arm: drive_enable is the power of every motor, so
  // without it none of them moves whatever it is told (a category-0 stop).
  const double powered = c.drive_enable ? 1.0 : 0.0;
  boom_rate_ = powered * std::clamp(c.boom_speed_mps, -options_.boom_max_speed_mps,
                                    options_.boom_max_speed_mps);
  const double new_boom = std::clamp(boom_m_ + boom_rate_ * dt, 0.0, options_.boom_max_extension_m);
  boom_rate_ = (new_boom - boom_m_) / dt;
  boom_m_ = new_boom;
  derrick_rate_ = powered * std::clamp(c.derrick_speed_mps, -options_.derrick_max_speed_mps,
                                       options_.derrick_max_speed_mps);
  const double new_derrick =
      std::clamp(derrick_m_ + derrick_rate_ * dt, options_.derrick_min_m, options_.derrick_max_m);
  derrick_rate_ = (new_derrick - derrick_m_) / dt;
  derrick_m_ = new_derrick;
  const double old_tip = tip_rad_;
  const double old_igniter = igniter_;
  tip_rad_ = approach(tip_rad_, c.torch_tip_angle_rad, powered * options_.tip_rate_radps * dt);
  igniter_ = std::clamp(
      igniter_ + powered * (c.igniter_arm_out ? 1.0 : -1.0) * dt / options_.igniter_travel_s, 0.0,
      1.0);
  tip_moving_ = tip_rad_ != old_tip;
  igniter_moving_ = igniter_ != old_igniter;

  // Valves follow their command after the valve delay; a stuck one stays where it is.
  const auto move = [&](Valve& v, bool commanded, bool stuck) {
    if (stuck || v.open == commanded) {
      v.pending_s = 0.0;
      return;
    }
    v.pending_s += dt;
    if (v.pending_s >= options_.valve_delay_s) {
      v.open = commanded;
      v.pending_s = 0.0;
    }
  };
  move(lpg_, c.lpg_valve, faultActive(PlantFault::StuckValve, now));
  move(preheat_, c.preheat_oxygen_valve, false);
  move(cutting_, c.cutting_oxygen_valve, false);
  move(master_, c.master_shutoff, false);

  // Regulators: first order toward the setpoint while the master is open.
  const double alpha = 1.0 - std::exp(-dt / options_.pressure_tau_s);
  double oxygen_target = master_.open ? c.oxygen_setpoint_bar : 0.0;
  if (faultActive(PlantFault::PressureDrop, now)) oxygen_target *= 0.5;
  oxygen_bar_ += alpha * (oxygen_target - oxygen_bar_);
  lpg_bar_ += alpha * ((master_.open ? c.lpg_setpoint_bar : 0.0) - lpg_bar_);

  // Flame: catches after sparking at the tip with LPG and preheat oxygen flowing; goes out
  // without them, or when blown out.
  const bool fuel = master_.open && lpg_.open && preheat_.open && lpg_bar_ > 0.1;
  if (!fuel) {
    flame_ = false;
    spark_s_ = 0.0;
  } else if (!flame_) {
    spark_s_ = c.spark && igniter_ >= 1.0 ? spark_s_ + dt : 0.0;
    if (spark_s_ >= options_.ignition_delay_s) flame_ = true;
  }

  // Preheat: the lit torch standing over one spot of the strip, cutting oxygen off.
  const double ty = torchY();
  if (flame_ && !cutting_.open && overStrip() && std::abs(ty - preheat_y_) < 0.005) {
    preheat_s_ += dt;
  } else if (!cutting_.open) {
    preheat_s_ = 0.0;
    preheat_y_ = ty;
  }
  // The kerf: cutting oxygen on a lit torch over the strip.
  const bool cutting_now = flame_ && master_.open && cutting_.open && overStrip();
  if (cutting_now) {
    if (!kerf_active_) {
      // A new kerf, or the continuation of the one at this x.
      const auto it = std::find_if(kerfs_.begin(), kerfs_.end(),
                                   [&](const Kerf& k) { return std::abs(k.x_m - x_m_) < 0.01; });
      const bool pierced = preheat_s_ >= preheatNeededS();
      if (it == kerfs_.end()) {
        kerfs_.push_back({x_m_, ty, ty, pierced, false});
        cut_max_y_ = ty;
      } else {
        it->pierced = it->pierced && pierced;
        std::rotate(it, it + 1, kerfs_.end());  // the active kerf goes last
        cut_max_y_ = kerfs_.back().to_y_m;
        if (ty < cut_max_y_ - 0.005) moved_back_ = true;
      }
    }
    Kerf& k = kerfs_.back();
    if (ty < cut_max_y_ - 0.005) moved_back_ = true;
    if (boom_rate_ > maxCutSpeedMps()) k.lost = true;
    cut_max_y_ = std::max(cut_max_y_, ty);
    k.from_y_m = std::min(k.from_y_m, ty);
    k.to_y_m = std::max(k.to_y_m, ty);
  }
  kerf_active_ = cutting_now;
}

}  // namespace apscr::sim
