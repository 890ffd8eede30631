#include "apscr/presenter/event_log.hpp"

#include <cstdio>
#include <utility>

namespace apscr::presenter {
namespace {
std::string plantSeconds(std::int64_t robot_ns) {
  char text[48];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(robot_ns) / 1e9);
  return text;
}
}  // namespace

std::string EventLogEntry::timeText() const {
  return utc ? localTimeOfDay(*utc) : "plant " + plantSeconds(robot_ns);
}

std::string EventLogEntry::plantText() const { return "plant time " + plantSeconds(robot_ns); }

void EventLog::add(const std::vector<core::RobotEvent>& events, const RobotClock& clock) {
  if (events.empty()) return;
  for (const core::RobotEvent& e : events) {
    entries_.push_front({e.kind, e.text, e.stamp_ns, clock.toWall(e.stamp_ns)});
  }
  while (entries_.size() > capacity_) entries_.pop_back();
  ++revision_;
}

void EventLog::setFilter(widgets::model::EventFilter filter) {
  if (filter.kind == filter_.kind && filter.text == filter_.text) return;
  filter_ = std::move(filter);
  ++revision_;
}

bool EventLog::shows(const EventLogEntry& e) const {
  return widgets::model::eventMatches(filter_, e.kind, e.text);
}

}  // namespace apscr::presenter
