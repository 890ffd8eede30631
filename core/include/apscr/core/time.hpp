#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace apscr::core {

/// Monotonic time of the robot or the plant. Never wall-clock time.
using SteadyTime = std::chrono::steady_clock::time_point;
using Duration = std::chrono::nanoseconds;

/// A source of SteadyTime. Every timing decision in the project reads an injected Clock,
/// so tests and the simulator can run hours of plant time in seconds.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual SteadyTime now() const = 0;
};

/// The real monotonic clock of this machine.
class SystemClock final : public Clock {
 public:
  [[nodiscard]] SteadyTime now() const override { return std::chrono::steady_clock::now(); }
};

/// A clock that only moves when told to. Thread-safe: one thread may advance it while others read.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(SteadyTime start = SteadyTime{})
      : now_ns_(start.time_since_epoch().count()) {}
  [[nodiscard]] SteadyTime now() const override { return SteadyTime{Duration{now_ns_.load()}}; }
  void advance(Duration by) { now_ns_.fetch_add(by.count()); }
  void set(SteadyTime to) { now_ns_.store(to.time_since_epoch().count()); }

 private:
  std::atomic<std::int64_t> now_ns_;
};

/// Nanoseconds since the clock's epoch, the form time takes on the link.
[[nodiscard]] inline std::int64_t toNanoseconds(SteadyTime t) {
  return std::chrono::duration_cast<Duration>(t.time_since_epoch()).count();
}
[[nodiscard]] inline SteadyTime fromNanoseconds(std::int64_t ns) {
  return SteadyTime{Duration{ns}};
}

/// Seconds as a double, for display and JSON.
[[nodiscard]] inline double toSeconds(Duration d) {
  return std::chrono::duration<double>(d).count();
}

/// A value with the time it was measured and whether it is valid (sensor values, link samples).
template <typename T>
struct Stamped {
  T value{};
  SteadyTime stamp{};
  bool valid = false;
};

}  // namespace apscr::core
