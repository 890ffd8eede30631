#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

/// What a timeline marker marks (drawn in its own colour).
enum class MarkerKind { Fault, Command, Behavior, Mode };

struct TimelineEvent {
  std::int64_t at_ns = 0;
  MarkerKind kind = MarkerKind::Behavior;
  std::string text;
};

/// The review timeline: a recording's time span, its events, and where playback is. Times
/// are log times (ns); positions on the bar are fractions 0..1. Qt-free.
class Timeline {
 public:
  Timeline() = default;
  Timeline(std::int64_t start_ns, std::int64_t end_ns, std::vector<TimelineEvent> events = {});

  [[nodiscard]] std::int64_t start() const { return start_ns_; }
  [[nodiscard]] std::int64_t end() const { return end_ns_; }
  [[nodiscard]] const std::vector<TimelineEvent>& events() const { return events_; }
  void setEvents(std::vector<TimelineEvent> events);

  /// Where `t` is on the bar (clamped to 0..1), and the time at a bar position (clamped).
  [[nodiscard]] double fractionOf(std::int64_t t) const;
  [[nodiscard]] std::int64_t timeAt(double fraction) const;
  /// The first event after `t` (strictly), the last one before it; nullopt when none.
  [[nodiscard]] std::optional<TimelineEvent> nextEvent(std::int64_t t) const;
  [[nodiscard]] std::optional<TimelineEvent> previousEvent(std::int64_t t) const;
  /// Playback: the position after `elapsed` real time at `rate`, stopping at the end.
  [[nodiscard]] std::int64_t advance(std::int64_t position, std::chrono::nanoseconds elapsed,
                                     double rate) const;
  /// "12.3 s / 60.0 s".
  [[nodiscard]] std::string positionText(std::int64_t position) const;

 private:
  std::int64_t start_ns_ = 0;
  std::int64_t end_ns_ = 0;
  std::vector<TimelineEvent> events_;  // by time
};

}  // namespace apscr::widgets::model
