#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace apscr::presenter {

/// The robot's clock as this station sees it: the offset from the robot's stamps (its own
/// monotonic clock, or the plant simulator's) to this station's wall clock (UTC), learned from
/// samples as they arrive. A sample arrives late, never early, so the smallest "wall at arrival
/// minus stamp" is the best estimate; it is late by the link's fastest delay (milliseconds on
/// a plant network). The smallest is taken over the last 30 to 60 s of wall time, so a clock
/// that drifts, or a wall clock that is set, is followed within a minute, and a sample held
/// back by an outage moves nothing. A stamp more than a second before the last one means the
/// robot's clock started again (a reboot, another robot on the link): the estimate starts
/// over. Qt-free; one thread.
class RobotClock {
 public:
  static constexpr std::int64_t kWindow = 30000000000;    ///< ns of wall time per bucket
  static constexpr std::int64_t kBackwards = 1000000000;  ///< ns back: a restart

  /// A sample stamped `robot_ns` arrived when this station's wall clock read `wall_ns`.
  /// Negative stamps or wall times, and a stamp past the wall time (no robot's clock has run
  /// since 1970), are invalid and ignored.
  void observe(std::int64_t robot_ns, std::int64_t wall_ns);
  [[nodiscard]] bool known() const { return current_.has_value() || previous_.has_value(); }
  /// The wall time (UTC ns) of the robot's `robot_ns`; nullopt before any sample, or for a
  /// stamp so far off that it overflows.
  [[nodiscard]] std::optional<std::int64_t> toWall(std::int64_t robot_ns) const;

 private:
  std::optional<std::int64_t> last_robot_;
  std::optional<std::int64_t> bucket_start_;  ///< wall time the current bucket began
  std::optional<std::int64_t> current_;       ///< smallest offset (wall minus robot) in it
  std::optional<std::int64_t> previous_;      ///< in the bucket before
};

/// A UTC time as ISO 8601 with milliseconds: "2026-12-24T05:32:05.250Z".
[[nodiscard]] std::string utcIsoText(std::int64_t utc_ns);

/// A UTC time as this station's local time of day: "14:32:05.3" (tenths) or "14:32:05"
/// (`tenths` false); the time zone is the process's (TZ, or the system's).
[[nodiscard]] std::string localTimeOfDay(std::int64_t utc_ns, bool tenths = true);

}  // namespace apscr::presenter
