#pragma once
// The whole onboard localization over the 60 m of the strip, as the simulated robot runs it:
// the ceiling camera rendered and read by the landmark detector and pose solver (with landmarks
// missing from the ceiling), the forward RGB-D camera's odometry, the wheels, the filter; wrong
// fixes slipped in; optionally a floor that tilts the base, which the inclinometer reads and
// the ceiling camera looks through. The fused pose against the plant's truth, all the way.
// Shared by the test (localization_run_test) and the bench (tilt_localization_bench).
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/onboard/attitude_history.hpp"
#include "apscr/onboard/camera_worker.hpp"
#include "apscr/onboard/localization_pipeline.hpp"
#include "apscr/sim/simulated_cameras.hpp"
#include "wheels_helper.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <set>

namespace apscr::onboard::test {

struct SixtyMetreRunOptions {
  /// The floor rolls the base by up to this (a sine along the fence) and pitches it by half,
  /// as the simulator's --sim-tilt-deg does; 0: level.
  double tilt_amplitude_rad = 0.0;
  double tilt_wavelength_m = 12.0;
  /// The inclinometer in the ceiling solve (read at 100 Hz with this noise); false: every
  /// frame solved as level.
  bool inclinometer = false;
  double inclinometer_noise_rad = 0.0005;
  std::uint64_t seed = 3;
};

struct SixtyMetreRunResult {
  double worst_m = 0.0;    ///< the fused position's largest error against the truth
  double worst_deg = 0.0;  ///< the fused heading's
  int fixes_ok = 0;
  int frames_without_fix = 0;
  int fixes_gated = 0;     ///< real fixes the filter refused
  int stamps_wrong = 0;    ///< results not stamped at their trigger
  int frames_missing = 0;  ///< results without a frame
  int wrong_sent = 0;      ///< misread IDs slipped in
  int wrong_accepted = 0;
  core::LocalizationHealth health;
};

constexpr std::int64_t kRunTickNs = 10'000'000;
constexpr double kRunSpeedMps = 1.0;

inline core::Pose2 runTruth(double t_s, double y0) {
  const double x = 1.0 + kRunSpeedMps * t_s;
  return {x, y0 + 0.015 * std::sin(x / 2.0), 0.0075 * std::cos(x / 2.0)};
}

inline SixtyMetreRunResult runSixtyMetres(const SixtyMetreRunOptions& o = {}) {
  const double y0 = core::defaultPlantLayout().robot_lane_y_m;
  const localization::LandmarkMap map =
      localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  // Five of the 26 landmarks are gone from the ceiling, two and three in a row (the robot's map
  // still has them): 7.5 m and 10 m between the landmarks left there. By their place in the
  // map (the 9th, 10th, 18th, 19th and 20th along the fence), whatever their IDs.
  const std::set<std::size_t> missing{8, 9, 17, 18, 19};
  std::vector<localization::MapLandmark> present;
  for (std::size_t k = 0; k < map.landmarks().size(); ++k) {
    if (missing.count(k) == 0) present.push_back(map.landmarks()[k]);
  }
  // The simulated cameras render where the robot truly is, tilted as it truly is, when
  // triggered; the ceiling lacks the missing landmarks.
  core::Pose2 truth_now = runTruth(0.0, y0);
  const auto attitude_at = [&o](double x) {
    const double phase = 2.0 * std::numbers::pi * x / o.tilt_wavelength_m;
    return localization::Attitude{o.tilt_amplitude_rad * std::sin(phase),
                                  0.5 * o.tilt_amplitude_rad * std::cos(phase)};
  };
  const sim::TruePoseSource true_pose = [&truth_now] { return truth_now; };
  sim::SimulatedCeilingCameraOptions ceiling;
  ceiling.lens = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  ceiling.ceiling = localization::LandmarkMap(present);
  if (o.tilt_amplitude_rad != 0.0) {
    ceiling.attitude = [&truth_now, &attitude_at] { return attitude_at(truth_now.x_m); };
  }
  sim::SimulatedCeilingCamera ceiling_camera(true_pose, ceiling);
  sim::SimulatedRgbdCamera forward_camera(true_pose, core::defaultPlantLayout());
  AttitudeHistory inclinometer;
  CameraWorkerOptions cameras;
  cameras.camera = ceiling.lens;
  cameras.landmarks = map;
  if (o.inclinometer) {
    cameras.attitude = &inclinometer;
    cameras.inclinometer_sigma_rad = o.inclinometer_noise_rad;
  }
  CameraWorker worker(cameras, &ceiling_camera, &forward_camera);

  LocalizationPipelineOptions options;
  options.start.pose = runTruth(0.0, y0);
  options.start.covariance = Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal();
  LocalizationPipeline pipeline(options, 0, forward_camera.robotFromCamera());
  MeasuredWheels wheels(options.start.pose, 0);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.inclinometer_noise_rad);

  SixtyMetreRunResult out;
  const auto ticks = static_cast<std::int64_t>(60.0 / kRunSpeedMps / 0.01);
  for (std::int64_t k = 0; k < ticks; ++k) {
    const core::Pose2 a = runTruth(static_cast<double>(k) * 0.01, y0);
    const core::Pose2 b = runTruth(static_cast<double>(k + 1) * 0.01, y0);
    const std::int64_t t1 = (k + 1) * kRunTickNs;
    wheels.tick(pipeline, a, b, k * kRunTickNs, t1);
    truth_now = b;
    if (o.inclinometer) {
      const localization::Attitude att = attitude_at(b.x_m);
      const core::SteadyTime at = core::fromNanoseconds(t1);
      inclinometer.add({att.roll_rad + noise(rng), at, true},
                       {att.pitch_rad + noise(rng), at, true});
    }
    // Forward camera at 10 Hz, ceiling camera at 5 Hz; the results come back stamped.
    if ((k + 1) % 10 == 0) worker.requestForward(t1, false);
    if ((k + 1) % 20 == 5) worker.requestCeiling(t1);
    if ((k + 1) % 10 == 0 || (k + 1) % 20 == 5) {
      worker.drain();
      for (const ForwardResult& r : worker.takeForward()) {
        pipeline.onVisualOdometry(r.stamp_ns, r.ok, r.restarted, r.world_from_camera, r.inliers);
      }
      for (const CeilingResult& r : worker.takeCeiling()) {
        if (!r.frame) ++out.frames_missing;
        if (r.fix.robot_ns != t1) ++out.stamps_wrong;  // stamped at the trigger
        if (!r.fix.ok) {
          ++out.frames_without_fix;
          continue;
        }
        ++out.fixes_ok;
        if (pipeline.onFix(r.fix) == localization::FixOutcome::RejectedGate) ++out.fixes_gated;
        if (out.fixes_ok % 10 == 0) {
          // A misread ID: the neighbour's position, with the solver's confidence.
          core::LocalizationFix wrong = r.fix;
          wrong.pose.pose.x_m += 2.5;
          ++out.wrong_sent;
          out.wrong_accepted += pipeline.onFix(wrong) == localization::FixOutcome::Applied ? 1 : 0;
        }
      }
    }
    const core::Pose2 est = pipeline.pose().pose;
    out.worst_m = std::max(out.worst_m, std::hypot(est.x_m - b.x_m, est.y_m - b.y_m));
    out.worst_deg = std::max(out.worst_deg,
                             std::abs(core::radToDeg(core::wrapAngleRad(est.yaw_rad - b.yaw_rad))));
  }
  out.health = pipeline.health();
  return out;
}

}  // namespace apscr::onboard::test
