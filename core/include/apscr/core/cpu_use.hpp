#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace apscr::core {

/// The parts of the onboard program whose CPU is measured (wire order: stable, append only).
enum class CpuSubsystem : std::uint8_t {
  /// The control ticks: the controller and its supervisor, the wheels' odometry into the
  /// filter, and with --sim the plant's physics.
  Controller = 0,
  LinkAndLoop = 1,       ///< the rest of the control loop's thread: link takes and publishes
  Fusion = 2,            ///< the landmark fixes and the visual odometry into the filter
  CeilingCapture = 3,    ///< taking a ceiling frame: the simulator's rendering, a driver's copy
  CeilingDetection = 4,  ///< the landmark detector and the pose solve
  ForwardCapture = 5,    ///< taking an RGB-D frame: the simulator's rendering, a driver's copy
  Odometry = 6,          ///< the RGB-D odometry and its preview
  Other = 7,             ///< every other thread of the process: DDS's own, logging, recording
};
inline constexpr std::size_t kCpuSubsystemCount = 8;
/// "controller", "link and loop", ..., "other threads".
[[nodiscard]] std::string_view cpuSubsystemName(CpuSubsystem subsystem);

/// What the onboard program spent, in percent of one core, over a stretch of wall time (the
/// exit summary's: the whole run; a sensor-health sample's: the last second or more).
struct CpuUse {
  std::array<float, kCpuSubsystemCount> percent{};  ///< by CpuSubsystem
  float total_percent = 0.0F;                       ///< the whole process
  [[nodiscard]] bool measured() const { return total_percent > 0.0F; }
  [[nodiscard]] float of(CpuSubsystem s) const { return percent[static_cast<std::size_t>(s)]; }
  /// "total 12.3 %: controller 1.2 %, link and loop 0.8 %, ..." (every subsystem, in order).
  [[nodiscard]] std::string summary() const;
};

}  // namespace apscr::core
