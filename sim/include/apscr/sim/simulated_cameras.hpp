#pragma once

#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/localization/camera_source.hpp"
#include "apscr/localization/landmark_map.hpp"
#include "apscr/sim/ir_camera_renderer.hpp"
#include "apscr/sim/rgbd_renderer.hpp"

#include <condition_variable>
#include <functional>
#include <mutex>

namespace apscr::sim {

/// Where the simulated robot truly is when a camera is triggered (the plant's pose, or a
/// test's trajectory). Called on the onboard loop's thread, inside trigger().
using TruePoseSource = std::function<core::Pose2()>;
/// The simulated robot's true roll and pitch at a trigger (the camera looks through them).
using TrueAttitudeSource = std::function<localization::Attitude()>;

struct SimulatedCeilingCameraOptions {
  localization::CameraModel lens;     ///< the simulated lens (the robot's camera file may differ)
  localization::LandmarkMap ceiling;  ///< what the ceiling really has (the map may differ)
  bool circle_markers = false;        ///< circle4x4 on a white ceiling, else ir3x3 under IR
  double camera_z_m = 1.2;
  TrueAttitudeSource attitude;  ///< null: the robot stands level
};

/// The upward camera of the simulated robot as a camera source: trigger() notes the robot's
/// true pose, grab() renders the frame there (on the camera's worker thread). The robot's side
/// sees frames only, never the pose they were rendered at.
class SimulatedCeilingCamera final : public localization::CeilingCameraSource {
 public:
  SimulatedCeilingCamera(TruePoseSource pose, SimulatedCeilingCameraOptions options);
  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::CameraFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;

 private:
  struct Pending {
    core::Pose2 pose;
    localization::Attitude attitude;
    std::int64_t stamp_ns = 0;
    std::uint64_t seed = 0;
  };
  TruePoseSource pose_;
  SimulatedCeilingCameraOptions options_;
  IrCameraRenderer renderer_;  ///< the worker thread's only
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<Pending> pending_;
  localization::CameraSourceStats stats_;
  std::string error_;
};

/// The simulated ceiling as the pixels of a camera that a camera library fakes in-process
/// (Aravis's fake camera): trigger() notes the robot's true pose and the robot's clock, draw()
/// renders the ceiling there on the camera library's thread and returns that stamp. Each instant
/// is drawn once: a camera faster than the triggers gets a black frame and no stamp between
/// them (the camera source drops it).
class RenderedCeilingFeed final : public localization::FrameFeed {
 public:
  RenderedCeilingFeed(TruePoseSource pose, SimulatedCeilingCameraOptions options);
  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<std::int64_t> draw(std::uint8_t* pixels, int width, int height,
                                                 std::ptrdiff_t stride) override;
  [[nodiscard]] std::uint64_t drawn() const;

 private:
  TruePoseSource pose_;
  SimulatedCeilingCameraOptions options_;
  IrCameraRenderer renderer_;  ///< the drawing thread's only
  mutable std::mutex mutex_;
  struct Instant {
    core::Pose2 pose;
    localization::Attitude attitude;
    std::int64_t stamp_ns = 0;
  };
  std::optional<Instant> latest_;
  std::optional<std::int64_t> drawn_at_;
  std::uint64_t drawn_ = 0;
};

/// The forward RGB-D camera of the simulated robot, ray-cast at the true pose as above.
class SimulatedRgbdCamera final : public localization::RgbdCameraSource {
 public:
  SimulatedRgbdCamera(TruePoseSource pose, const core::PlantLayout& layout,
                      const RgbdMount& mount = {});
  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::RgbdFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;
  [[nodiscard]] const localization::CameraModel& camera() const override {
    return renderer_.camera();
  }
  [[nodiscard]] Eigen::Isometry3d robotFromCamera() const override {
    return renderer_.mount().robotFromCamera();
  }
  [[nodiscard]] Eigen::Vector3d upInCamera() const override {
    return renderer_.mount().upInCamera();
  }

 private:
  struct Pending {
    core::Pose2 pose;
    std::int64_t stamp_ns = 0;
  };
  TruePoseSource pose_;
  RgbdRenderer renderer_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<Pending> pending_;
  localization::CameraSourceStats stats_;
  std::string error_;
};

}  // namespace apscr::sim
