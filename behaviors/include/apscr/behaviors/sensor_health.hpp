#pragma once

#include "apscr/behaviors/hardware.hpp"
#include "apscr/core/sensor_health.hpp"
#include "apscr/core/time.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>

namespace apscr::behaviors {

/// The robot's cameras, as sensor health lists them after the sensor frame's fields.
enum class Camera : std::uint8_t { Ceiling = 0, Forward = 1 };

struct SensorHealthOptions {
  /// A field older than this is stale: the supervisor's own limit (SupervisorOptions).
  core::Duration max_sensor_age = std::chrono::milliseconds(50);
  /// A sample stamped later than now by more than this is invalid (SupervisorOptions).
  core::Duration max_future_stamp = std::chrono::milliseconds(5);
  /// A camera with no frame for this long is stale (10 Hz cameras; their rate falls under load
  /// before a frame is really missing).
  core::Duration max_camera_age = std::chrono::seconds(1);
  /// Which cameras the robot has (one it has not is not listed).
  bool ceiling_camera = true;
  bool forward_camera = true;
};

/// Keeps every sensor's state (ok, invalid, stale, no data), how often each went bad, and the
/// cameras' frame rates, for apscr_sensor_health. Read-only towards the controller: the safety
/// supervisor makes its own decisions from the same frame.
class SensorHealthMonitor {
 public:
  explicit SensorHealthMonitor(SensorHealthOptions options = {});

  /// The frame read at `now`; true when any sensor's state changed since the last update.
  bool update(const SensorFrame& frame, core::SteadyTime now);
  /// A camera frame captured at `stamp`.
  void cameraFrame(Camera camera, core::SteadyTime stamp);
  /// Every sensor at the last update: the 25 fields in their declaration order, then the
  /// ceiling and the forward camera (those it has).
  [[nodiscard]] const core::SensorHealth& health() const { return health_; }

  static constexpr std::size_t kFieldCount = kSensorFieldCount;
  static constexpr std::size_t kCameraCount = 2;

 private:
  struct CameraTrack {
    std::deque<core::SteadyTime> frames;  ///< the last two seconds' capture stamps
    std::optional<core::SteadyTime> last;
    std::size_t index = 0;  ///< in health_.sensors; 0: not listed
  };
  SensorHealthOptions options_;
  std::array<CameraTrack, kCameraCount> cameras_;
  core::SensorHealth health_;
};

}  // namespace apscr::behaviors
