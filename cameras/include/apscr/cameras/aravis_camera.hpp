#pragma once
// GenICam cameras (GigE Vision, USB3 Vision) through Aravis, as a ceiling camera source; and
// Aravis's in-process fake camera (its Fake interface: no network at all) fed by a FrameFeed.
// Aravis and GLib stay behind this header.

#include "apscr/core/status.hpp"
#include "apscr/localization/camera_source.hpp"

#include <memory>
#include <string>

namespace apscr::cameras {

struct AravisCameraOptions {
  /// The camera's device id as Aravis names it ("Basler-21234567", "Fake_1").
  std::string device_id;
  int width = 0;   ///< region of interest from the top left; 0: the sensor's
  int height = 0;  ///< 0: the sensor's
  double frame_rate_hz = 10.0;
  double exposure_us = 0.0;  ///< 0: as the camera has it
  double gain = -1.0;        ///< negative: as the camera has it
  /// Mono8, or Mono12 / Mono16 (scaled to 8 bits: the detector reads grey levels).
  std::string pixel_format = "Mono8";
  int buffers = 8;  ///< the stream's buffer pool
  /// Plant seconds per real second: the robot's clock runs this much faster than the camera's.
  double time_scale = 1.0;
};

/// What the camera has delivered and lost, by the camera's own frame ids.
struct AravisStats {
  std::uint64_t frames = 0;       ///< complete frames taken
  std::uint64_t incomplete = 0;   ///< buffers that came back not complete (counted, dropped)
  std::uint64_t missing_ids = 0;  ///< frame ids skipped between frames taken (lost upstream)
  std::uint64_t underruns = 0;    ///< Aravis had no free buffer for a frame
  /// Frames passed over for a newer one because the worker was behind (ours, not the camera's).
  std::uint64_t skipped = 0;
  std::uint64_t first_frame_id = 0;  ///< of the first frame taken, the camera's own
  /// Of the last frame taken, counted on from the first past a wrap of GigE Vision's 16-bit
  /// ids (65535 is followed by 1): last - first + 1 frames were made in between.
  std::uint64_t last_frame_id = 0;
};

/// A GenICam camera through Aravis, free-running at its frame rate: grab() takes every frame
/// in order, stamped on the robot's clock (the frame's system time mapped through the last
/// trigger's robot time), or the stamp the fake camera's feed gave it.
class AravisCamera final : public localization::CeilingCameraSource {
 public:
  ~AravisCamera() override;
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  /// Opens a real camera by its device id. On a GigE Vision network Aravis finds it by
  /// discovery, a broadcast on every interface of the machine (the station's radio link
  /// included: the robot's computer needs the camera on a network of its own, and nothing in
  /// tests or the demo calls this).
  [[nodiscard]] static core::Expected<std::unique_ptr<AravisCamera>> open(
      const AravisCameraOptions& options);
  /// Aravis's fake camera, in-process: the Fake interface alone is enabled (GigE Vision and
  /// USB3 Vision disabled first: no discovery, no traffic), every frame drawn by `feed`, which
  /// must outlive the camera.
  [[nodiscard]] static core::Expected<std::unique_ptr<AravisCamera>> openFake(
      AravisCameraOptions options, localization::FrameFeed& feed);

  void trigger(std::int64_t stamp_ns) override;
  [[nodiscard]] std::optional<localization::CameraFrame> grab(
      std::chrono::milliseconds timeout) override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] localization::CameraSourceStats stats() const override;
  [[nodiscard]] std::string lastError() const override;
  [[nodiscard]] bool freeRunning() const override { return true; }
  [[nodiscard]] AravisStats aravisStats() const;
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;

 private:
  struct Impl;
  explicit AravisCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::cameras
