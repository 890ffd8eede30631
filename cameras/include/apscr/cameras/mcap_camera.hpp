#pragma once
// A ceiling camera that replays the full-resolution frames of an MCAP recording
// (apscr-onboard --record-frames) at their recorded times: the robot localizes a recorded run
// again, through the same worker, detector and filter as from a live camera.

#include "apscr/cameras/opencv_cameras.hpp"
#include "apscr/core/status.hpp"
#include "apscr/localization/camera_source.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace apscr::cameras {

/// Free-running: each recorded frame comes when its time (its capture stamp, relative to the
/// first, divided by the time scale) is due, stamped on the robot's clock as it is taken.
/// The file is read on a thread of its own, a few frames ahead; a damaged file plays what is
/// intact. `frame_rate_hz` of the options is not used (the recording's times are).
class McapCamera final : public localization::CeilingCameraSource {
 public:
  ~McapCamera() override;
  /// Refuses a file that cannot be read or holds no full-resolution ceiling frame.
  [[nodiscard]] static core::Expected<std::unique_ptr<McapCamera>> open(
      const std::filesystem::path& file, const PlaybackOptions& options);

  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::CameraFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;
  [[nodiscard]] bool freeRunning() const override { return true; }

 private:
  struct Impl;
  explicit McapCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::cameras
