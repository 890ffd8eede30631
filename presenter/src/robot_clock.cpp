#include "apscr/presenter/robot_clock.hpp"

#include <cstdio>
#include <ctime>

namespace apscr::presenter {

void RobotClock::observe(std::int64_t robot_ns, std::int64_t wall_ns) {
  // A robot's clock counts from its start: a stamp past this station's wall clock is no
  // robot's (a hostile or broken sample) and would move every time shown.
  if (robot_ns < 0 || wall_ns < 0 || robot_ns > wall_ns) return;
  if (last_robot_ && robot_ns < *last_robot_ - kBackwards) {  // the robot's clock restarted
    current_.reset();
    previous_.reset();
    bucket_start_.reset();
  }
  last_robot_ = robot_ns;
  const std::int64_t offset = wall_ns - robot_ns;
  if (!bucket_start_ || wall_ns - *bucket_start_ >= kWindow || wall_ns < *bucket_start_) {
    previous_ = current_;
    current_.reset();
    bucket_start_ = wall_ns;
  }
  if (!current_ || offset < *current_) current_ = offset;
}

std::optional<std::int64_t> RobotClock::toWall(std::int64_t robot_ns) const {
  std::optional<std::int64_t> offset = current_;
  if (previous_ && (!offset || *previous_ < *offset)) offset = previous_;
  std::int64_t wall = 0;
  if (!offset || __builtin_add_overflow(robot_ns, *offset, &wall)) return std::nullopt;
  return wall;
}

std::string utcIsoText(std::int64_t utc_ns) {
  const auto t = static_cast<std::time_t>(utc_ns / 1000000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[48];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>((utc_ns / 1000000) % 1000));
  return text;
}

std::string localTimeOfDay(std::int64_t utc_ns, bool tenths) {
  // Floor division, so a time before 1970 (never a real one here) still formats sanely.
  std::int64_t secs = utc_ns / 1000000000;
  std::int64_t rest = utc_ns % 1000000000;
  if (rest < 0) {
    --secs;
    rest += 1000000000;
  }
  const auto t = static_cast<std::time_t>(secs);
  std::tm tm{};
  localtime_r(&t, &tm);
  char text[32];
  if (tenths) {
    std::snprintf(text, sizeof text, "%02d:%02d:%02d.%d", tm.tm_hour, tm.tm_min, tm.tm_sec,
                  static_cast<int>(rest / 100000000));
  } else {
    std::snprintf(text, sizeof text, "%02d:%02d:%02d", tm.tm_hour, tm.tm_min, tm.tm_sec);
  }
  return text;
}

}  // namespace apscr::presenter
