#pragma once

#include "apscr/behaviors/fence_traverse.hpp"
#include "apscr/core/time.hpp"
#include "apscr/link/robot_link.hpp"
#include "apscr/localization/circle_detector.hpp"
#include "apscr/localization/ir_detector.hpp"
#include "apscr/localization/pose_solver.hpp"
#include "apscr/sim/fence_plant.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"

#include <chrono>
#include <optional>

namespace apscr::app {

struct OnboardOptions {
  std::chrono::milliseconds tick{20};              ///< controller period (50 Hz)
  int heartbeat_every_ticks = 5;                   ///< robot heartbeat at 10 Hz
  std::chrono::milliseconds station_timeout{500};  ///< station heartbeat age counted as lost
  double time_scale = 1.0;                         ///< plant seconds per real second
  double start_x_m = 0.0;
  behaviors::FenceTraverseOptions traverse;
  /// The simulated upward IR camera: a frame every this many ticks (10 Hz), rendered at the
  /// true pose, run through the detector and the pose solver, and published as a fix.
  int camera_every_ticks = 5;
  /// Which ceiling the simulated camera looks at: ir3x3 landmarks under the IR projector, or
  /// circle4x4 markers on a white ceiling.
  bool circle_markers = false;
  double camera_z_m = 1.2;
  localization::CameraModel camera;
  localization::LandmarkMap landmarks;
};

/// One controller tick of the walking skeleton: read (commands, heartbeats) -> update
/// (procedure, plant) -> write (acks, pose, heartbeat). Runs on the plant's clock.
class OnboardLoop {
 public:
  OnboardLoop(const OnboardOptions& options, link::RobotLink& link, core::ManualClock& plant_clock);

  /// Runs one tick and advances the plant clock by one tick of plant time.
  void tick();

  [[nodiscard]] const behaviors::FenceTraverse& procedure() const { return procedure_; }
  [[nodiscard]] bool stationConnected() const { return station_connected_; }
  [[nodiscard]] const core::LocalizationFix& lastFix() const { return last_fix_; }

 private:
  OnboardOptions options_;
  link::RobotLink& link_;
  core::ManualClock& clock_;
  sim::FencePlant plant_;
  behaviors::FenceTraverse procedure_;
  sim::IrCameraRenderer ir_camera_;
  localization::IrLandmarkDetector detector_;
  localization::IrDetectorResult detections_;
  localization::CircleMarkerDetector circle_detector_;
  localization::CircleDetectorResult circle_detections_;
  core::LocalizationFix last_fix_;
  std::uint64_t ticks_ = 0;
  std::optional<core::SteadyTime> last_station_heartbeat_;
  bool station_connected_ = false;
};

}  // namespace apscr::app
