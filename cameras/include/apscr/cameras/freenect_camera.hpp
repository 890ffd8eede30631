#pragma once
// The forward RGB-D camera as a Kinect (the sensor of 001_ebc308bbc40e22a7.txt) through
// libfreenect: its colour stream turned grey, its raw 11-bit disparity turned into metres and
// registered to the colour camera. libfreenect's own playback (fakenect: the same API, a
// recorded directory played as the device) exercises it without a Kinect. libfreenect stays
// behind this header.

#include "apscr/cameras/opencv_cameras.hpp"
#include "apscr/core/status.hpp"
#include "apscr/localization/camera_model.hpp"
#include "apscr/localization/camera_source.hpp"

#include <memory>
#include <string>

namespace apscr::cameras {

struct FreenectOptions {
  int device_index = 0;
  /// The colour camera's lens (the forward camera file): depth is registered to it.
  localization::CameraModel color_lens;
  /// The depth (IR) camera's lens; unset (width 0): the colour lens (registration by the
  /// baseline alone).
  localization::CameraModel depth_lens;
  /// Where the depth camera sits seen from the colour camera (metres, colour camera frame):
  /// a Kinect's IR camera is about 2.5 cm beside its colour camera.
  Eigen::Vector3d depth_in_color_m{-0.025, 0.0, 0.0};
  Eigen::Isometry3d robot_from_camera = Eigen::Isometry3d::Identity();
  double time_scale = 1.0;
};

/// Raw 11-bit Kinect disparity in metres (OpenKinect's fit, 0.1236 tan(d / 2842.5 + 1.1863));
/// 0 for no reading (2047) or a value outside the sensor's range.
[[nodiscard]] double kinectDisparityToMetres(unsigned raw);
/// Its inverse, rounded (for writing a playback directory); 2047 for no reading.
[[nodiscard]] unsigned kinectMetresToDisparity(double metres);

/// Triggered: each trigger asks for the next frame pair (a colour frame newer than the last
/// pair given, with the depth frame nearest it by the device's stamps), stamped with the
/// trigger's robot time.
class FreenectRgbdCamera final : public localization::RgbdCameraSource {
 public:
  ~FreenectRgbdCamera() override;
  /// Opens the device (or, with libfreenect's playback library loaded, the recording that
  /// FAKENECT_PATH names) and starts both streams; refused with the reason when there is no
  /// such device or its modes cannot be set.
  [[nodiscard]] static core::Expected<std::unique_ptr<FreenectRgbdCamera>> open(
      const FreenectOptions& options);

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
  explicit FreenectRgbdCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::cameras
