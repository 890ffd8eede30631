#pragma once

#include "apscr/core/robot_events.hpp"
#include "apscr/presenter/alarms.hpp"
#include "apscr/presenter/operator_session.hpp"
#include "apscr/presenter/robot_clock.hpp"
#include "apscr/widgets/model/event_filter.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace apscr::presenter {

/// One line of the station's event log.
struct EventLogEntry {
  core::RobotEventKind kind = core::RobotEventKind::Behavior;
  std::string text;                 ///< the robot's ("fault: backfire (...)")
  std::int64_t robot_ns = 0;        ///< the robot's (plant's) clock
  std::optional<std::int64_t> utc;  ///< on this station's wall clock, once the offset is known
  /// This station's journal (an alarm, a sign-in, a command given), not the robot's event
  /// (`kind` then means nothing).
  bool station = false;
  bool alarm = false;                              ///< of the journal, an alarm's line
  AlarmPriority priority = AlarmPriority::Medium;  ///< an alarm's
  /// The time the operator reads: local time of day ("14:32:05.3"), or the plant seconds
  /// ("plant 12.3 s") while the robot's clock offset is not known yet.
  [[nodiscard]] std::string timeText() const;
  /// "14:32:05.3  fault: backfire (...)".
  [[nodiscard]] std::string line() const { return timeText() + "  " + text; }
  /// The plant seconds, for a tooltip beside the local time ("plant time 12.3 s").
  [[nodiscard]] std::string plantText() const;
};

/// The live robot's event log: the newest `capacity` events, newest first, with a filter on
/// kind and text. Qt-free; one thread (the window's refresh).
class EventLog {
 public:
  explicit EventLog(std::size_t capacity = 300) : capacity_(capacity) {}

  /// Events as they arrived (oldest first), each timed on the wall clock by `clock` when it
  /// knows the robot's offset. Changes the revision when there was one.
  void add(const std::vector<core::RobotEvent>& events, const RobotClock& clock);
  /// This station's alarm journal, each line where it happened among the robot's events.
  void addAlarms(const std::vector<AlarmJournalEntry>& entries);
  /// This station's other journal lines: sign-ins, commands given and by whom.
  void addStation(const std::vector<StationJournalEntry>& entries);
  /// Changes the revision when the filter changes. `station_only`: this station's journal
  /// alone (the kind is then not asked).
  void setFilter(widgets::model::EventFilter filter, bool station_only = false);
  [[nodiscard]] const widgets::model::EventFilter& filter() const { return filter_; }
  /// Every entry kept, newest first.
  [[nodiscard]] const std::deque<EventLogEntry>& entries() const { return entries_; }
  /// Whether the filter shows `e`.
  [[nodiscard]] bool shows(const EventLogEntry& e) const;
  /// Counts every change of what the log shows: a view redraws when it moved.
  [[nodiscard]] std::uint64_t revision() const { return revision_; }
  /// Every entry ever added (the newest `added() - before` are entries()'s first, up to its
  /// size): a view inserts only those, and keeps its reader's place.
  [[nodiscard]] std::uint64_t added() const { return added_; }
  /// Counts the changes of the filter: a view redraws whole when it moved.
  [[nodiscard]] std::uint64_t filterRevision() const { return filter_revision_; }

 private:
  void push(EventLogEntry e);  ///< newest first
  void trim();                 ///< to the capacity; the revision moves
  std::size_t capacity_;
  std::deque<EventLogEntry> entries_;
  widgets::model::EventFilter filter_;
  bool station_only_ = false;
  std::uint64_t revision_ = 0;
  std::uint64_t added_ = 0;
  std::uint64_t filter_revision_ = 0;
};

}  // namespace apscr::presenter
