#pragma once
// A free-running camera's frames on the robot's clock: the robot's time at the last trigger,
// carried forward by this machine's monotonic clock (times the time scale).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>

namespace apscr::cameras {

class RobotClockMap {
 public:
  explicit RobotClockMap(double time_scale) : time_scale_(time_scale) {}
  [[nodiscard]] static std::int64_t steadyNowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  /// The robot's clock reads `robot_ns` now.
  void trigger(std::int64_t robot_ns) {
    robot_ns_ = robot_ns;
    steady_ns_ = steadyNowNs();
  }
  [[nodiscard]] bool started() const { return robot_ns_.has_value(); }
  /// The robot's time of a moment of the monotonic clock; nullopt before the first trigger
  /// or when it would not fit the clock (a wild time stamp).
  [[nodiscard]] std::optional<std::int64_t> robotNs(std::int64_t steady_ns) const {
    if (!robot_ns_) return std::nullopt;
    const double t =
        static_cast<double>(*robot_ns_) +
        (static_cast<double>(steady_ns) - static_cast<double>(steady_ns_)) * time_scale_;
    if (!std::isfinite(t) || t < 0.0 || t > 9.0e18) return std::nullopt;
    return static_cast<std::int64_t>(t);
  }

 private:
  double time_scale_;
  std::optional<std::int64_t> robot_ns_;
  std::int64_t steady_ns_ = 0;
};

}  // namespace apscr::cameras
