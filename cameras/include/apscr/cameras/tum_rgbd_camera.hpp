#pragma once
// The forward RGB-D camera played from a TUM RGB-D sequence (rgb.txt, depth.txt, rgb/,
// depth/: the format of TUM's benchmark and of tests/data/tum_rgbd_fr1_rpy_excerpt): the real
// frames of a real sensor through the robot's own worker, odometry and filter.

#include "apscr/cameras/opencv_cameras.hpp"
#include "apscr/core/status.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/camera_source.hpp"

#include <filesystem>
#include <memory>

namespace apscr::cameras {

/// Triggered: each trigger asks for the frame that is due by then, the sequence's time (its
/// first RGB stamp onwards, scaled by the time scale) counted from the first trigger; frames in
/// between are passed over as a slower camera would, never counted lost. The frame is
/// stamped with the trigger's robot time. After the last frame: none (or from the start again
/// with `loop`).
class TumRgbdCamera final : public localization::RgbdCameraSource {
 public:
  ~TumRgbdCamera() override;
  /// Refuses a folder that is no TUM sequence, or whose frames are not `camera`'s size.
  [[nodiscard]] static core::Expected<std::unique_ptr<TumRgbdCamera>> open(
      const std::filesystem::path& directory, const localization::CameraModel& camera,
      const Eigen::Isometry3d& robot_from_camera, const PlaybackOptions& options);

  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::RgbdFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;
  [[nodiscard]] const localization::CameraModel& camera() const override;
  [[nodiscard]] Eigen::Isometry3d robotFromCamera() const override;
  [[nodiscard]] Eigen::Vector3d upInCamera() const override;

 private:
  struct Impl;
  explicit TumRgbdCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::cameras
