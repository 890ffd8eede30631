#include "apscr/presenter/robot_clock.hpp"

#include <cstdio>
#include <ctime>

namespace apscr::presenter {

void RobotClock::observe(std::int64_t robot_ns, std::int64_t wall_ns) {
  if (robot_ns < 0 || wall_ns < 0) return;
  const std::int64_t offset = wall_ns - robot_ns;
  if (!offset_ || offset < *offset_ || offset - *offset_ > kRestartJump) offset_ = offset;
}

std::optional<std::int64_t> RobotClock::toWall(std::int64_t robot_ns) const {
  if (!offset_) return std::nullopt;
  return robot_ns + *offset_;
}

std::string localTimeOfDay(std::int64_t utc_ns, bool tenths) {
  // Floor division, so a time before 1970 (never a real one here) still formats sanely.
  std::int64_t secs = utc_ns / 1'000'000'000;
  std::int64_t rest = utc_ns % 1'000'000'000;
  if (rest < 0) {
    --secs;
    rest += 1'000'000'000;
  }
  const auto t = static_cast<std::time_t>(secs);
  std::tm tm{};
  localtime_r(&t, &tm);
  char text[32];
  if (tenths) {
    std::snprintf(text, sizeof text, "%02d:%02d:%02d.%d", tm.tm_hour, tm.tm_min, tm.tm_sec,
                  static_cast<int>(rest / 100'000'000));
  } else {
    std::snprintf(text, sizeof text, "%02d:%02d:%02d", tm.tm_hour, tm.tm_min, tm.tm_sec);
  }
  return text;
}

}  // namespace apscr::presenter
