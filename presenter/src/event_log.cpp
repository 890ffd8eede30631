#include "apscr/presenter/event_log.hpp"

#include "apscr/core/text.hpp"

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
  return utc ? localTimeOfDay(*utc)
             : text::arg(text::translate("EventLog", "plant %1"), {plantSeconds(robot_ns)});
}

std::string EventLogEntry::plantText() const {
  return station
             ? text::translate("EventLog", "this station's journal")
             : text::arg(text::translate("EventLog", "plant time %1"), {plantSeconds(robot_ns)});
}

void EventLog::push(EventLogEntry e) {
  entries_.push_front(std::move(e));
  ++added_;
}

void EventLog::trim() {
  while (entries_.size() > capacity_) entries_.pop_back();
  ++revision_;
}

void EventLog::add(const std::vector<core::RobotEvent>& events, const RobotClock& clock) {
  if (events.empty()) return;
  for (const core::RobotEvent& e : events)
    push({e.kind, e.text, e.stamp_ns, clock.toWall(e.stamp_ns)});
  trim();
}

void EventLog::addAlarms(const std::vector<AlarmJournalEntry>& entries) {
  if (entries.empty()) return;
  for (const AlarmJournalEntry& a : entries) {
    EventLogEntry e{core::RobotEventKind::Fault, a.line(), 0, a.utc};
    e.station = true;
    e.alarm = true;
    e.priority = a.priority;
    push(std::move(e));
  }
  trim();
}

void EventLog::addStation(const std::vector<StationJournalEntry>& entries) {
  if (entries.empty()) return;
  for (const StationJournalEntry& j : entries) {
    EventLogEntry e{core::RobotEventKind::Command, j.text, 0, j.utc};
    e.station = true;
    push(std::move(e));
  }
  trim();
}

void EventLog::setFilter(widgets::model::EventFilter filter, bool station_only) {
  if (filter.kind == filter_.kind && filter.text == filter_.text && station_only == station_only_)
    return;
  filter_ = std::move(filter);
  station_only_ = station_only;
  ++revision_;
  ++filter_revision_;
}

bool EventLog::shows(const EventLogEntry& e) const {
  if (station_only_) {
    widgets::model::EventFilter text_only{std::nullopt, filter_.text};
    return e.station && widgets::model::eventMatches(text_only, e.kind, e.text);
  }
  if (e.station && filter_.kind) return false;  // a kind of the robot's events was asked for
  return widgets::model::eventMatches(filter_, e.kind, e.text);
}

}  // namespace apscr::presenter
