#pragma once
// Ceiling camera sources through OpenCV: V4L2 devices and video files (VideoCapture), and a
// folder of images. All free-running: frames paced at their rate, stamped on the robot's clock
// (the moment a frame is taken, carried over from the last trigger). OpenCV stays behind this
// header.

#include "apscr/core/status.hpp"
#include "apscr/localization/camera_source.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace apscr::cameras {

struct PlaybackOptions {
  /// Frames a second; 0: a video file's own rate (10 when it has none), a device's own.
  double frame_rate_hz = 0.0;
  double time_scale = 1.0;  ///< plant seconds per real second (the robot's clock)
  bool loop = false;        ///< a file or folder starts over at its end
};

/// A V4L2 device (`/dev/videoN`) or a video file through OpenCV's VideoCapture; colour frames
/// are turned grey, 16-bit ones scaled to 8 bits.
class VideoCaptureCamera final : public localization::CeilingCameraSource {
 public:
  ~VideoCaptureCamera() override;
  [[nodiscard]] static core::Expected<std::unique_ptr<VideoCaptureCamera>> openFile(
      const std::filesystem::path& file, const PlaybackOptions& options);
  /// A V4L2 device. VideoCapture's read blocks until the device gives a frame (V4L2 has no
  /// read timeout in OpenCV): a device that stops shows as frames that stop coming.
  [[nodiscard]] static core::Expected<std::unique_ptr<VideoCaptureCamera>> openDevice(
      const std::string& device, const PlaybackOptions& options);

  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::CameraFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;
  [[nodiscard]] bool freeRunning() const override { return true; }

 private:
  struct Impl;
  explicit VideoCaptureCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Every image of a folder (PNG, PGM, JPEG, TIFF, BMP), in the order of their names, at the
/// configured rate (10 a second by default). A file that does not read as an image is reported
/// by name, counted as dropped and passed over.
class FolderCamera final : public localization::CeilingCameraSource {
 public:
  ~FolderCamera() override;
  [[nodiscard]] static core::Expected<std::unique_ptr<FolderCamera>> open(
      const std::filesystem::path& folder, const PlaybackOptions& options);

  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::CameraFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;
  [[nodiscard]] bool freeRunning() const override { return true; }
  /// Images in the folder.
  [[nodiscard]] std::size_t size() const;

 private:
  struct Impl;
  explicit FolderCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::cameras
