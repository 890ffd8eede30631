#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace apscr::presenter {

/// The robot's clock as this station sees it: the offset from the robot's stamps (its own
/// monotonic clock, or the plant simulator's) to this station's wall clock (UTC), learned from
/// samples as they arrive. A sample arrives late, never early, so the smallest "wall at arrival
/// minus stamp" is the best estimate; it is late by the link's fastest delay (milliseconds on
/// a plant network). When that difference grows by more than `kRestartJump` at once, the
/// robot's clock started again (a reboot, or another robot on the link): the estimate starts
/// over from that sample. Qt-free; one thread.
class RobotClock {
 public:
  static constexpr std::int64_t kRestartJump = 2'000'000'000;  ///< ns

  /// A sample stamped `robot_ns` arrived when this station's wall clock read `wall_ns`.
  /// Negative stamps or wall times are invalid and ignored.
  void observe(std::int64_t robot_ns, std::int64_t wall_ns);
  [[nodiscard]] bool known() const { return offset_.has_value(); }
  /// The wall time (UTC ns) of the robot's `robot_ns`; nullopt before any sample.
  [[nodiscard]] std::optional<std::int64_t> toWall(std::int64_t robot_ns) const;

 private:
  std::optional<std::int64_t> offset_;  ///< wall minus robot, ns
};

/// A UTC time as this station's local time of day: "14:32:05.3" (tenths) or "14:32:05"
/// (`tenths` false); the time zone is the process's (TZ, or the system's).
[[nodiscard]] std::string localTimeOfDay(std::int64_t utc_ns, bool tenths = true);

}  // namespace apscr::presenter
