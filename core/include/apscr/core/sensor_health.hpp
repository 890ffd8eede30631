#pragma once

#include "apscr/core/cpu_use.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::core {

/// How one sensor is doing (wire values are stable).
enum class SensorState : std::uint8_t {
  Ok = 0,       ///< valid and fresh
  Invalid = 1,  ///< the device says its reading is not valid
  Stale = 2,    ///< valid, but older than the limit
  NoData = 3,   ///< nothing received yet
};
inline constexpr int kSensorStateCount = 4;
[[nodiscard]] std::string_view sensorStateName(SensorState state);

/// One sensor of the robot: a field of the hardware's sensor frame or a camera.
struct SensorStatus {
  std::string name;  ///< "torch_gap_m", "ceiling_camera", ...
  SensorState state = SensorState::NoData;
  double value = 0.0;        ///< the reading (booleans 0 / 1; cameras: frames per second)
  double age_s = -1.0;       ///< since its stamp, on the robot's clock; -1: no data yet
  double limit_s = 0.0;      ///< older than this is stale
  std::uint32_t faults = 0;  ///< times it went from ok to invalid or stale since the start
};

/// Every sensor's state at one moment (apscr_sensor_health).
struct SensorHealth {
  std::int64_t stamp_ns = 0;  ///< the robot's clock
  std::vector<SensorStatus> sensors;
  /// The onboard program's CPU by subsystem over the last second or more (not measured: all
  /// zero, as in recordings from before it was sent).
  CpuUse cpu;

  [[nodiscard]] std::size_t okCount() const;
  /// "all 27 sensors ok", or the ones that are not ("torch_gap_m invalid, ceiling_camera
  /// stale 1.2 s").
  [[nodiscard]] std::string summary() const;
};

/// At most this many sensors travel in one message.
inline constexpr std::size_t kMaxSensors = 32;

}  // namespace apscr::core
