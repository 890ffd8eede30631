#pragma once

#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace apscr::presenter {

/// An alarm's priority, as a control room ranks them (ISA-18.2 / EEMUA 191: few priorities,
/// each with its own response): High first.
enum class AlarmPriority : std::uint8_t { High = 0, Medium = 1, Low = 2 };
[[nodiscard]] std::string_view alarmPriorityName(AlarmPriority p);

/// Where an alarm is in its life (ISA-18.2's states).
enum class AlarmState : std::uint8_t {
  Unacknowledged,         ///< active, not acknowledged: it sounds
  Acknowledged,           ///< active, acknowledged
  ClearedUnacknowledged,  ///< back to normal before anyone acknowledged it: it waits
  Cleared,                ///< back to normal and acknowledged: kept as history
};
[[nodiscard]] std::string_view alarmStateName(AlarmState s);

/// A condition that is an alarm while it holds.
struct AlarmCondition {
  std::string key;   ///< stable: "fault:backfire", "link", "stream:pose", "ir-quality"
  std::string text;  ///< what the operator reads; may change while it holds
  AlarmPriority priority = AlarmPriority::Medium;
  bool safety = false;  ///< a safety alarm: never shelved, never raised late
  /// A non-safety condition must hold this long before it is an alarm (a safety one is raised
  /// at once); any must be gone this long before its alarm clears (so a flickering one does
  /// not chatter).
  std::chrono::milliseconds on_delay{0};
  std::chrono::milliseconds off_delay{0};
};

struct Alarm {
  AlarmCondition condition;
  AlarmState state = AlarmState::Unacknowledged;
  bool event = false;  ///< a one-off (a refused command): active until acknowledged
  std::int64_t raised_utc = 0;
  std::optional<std::int64_t> cleared_utc;
  std::optional<std::int64_t> acknowledged_utc;
  std::string acknowledged_by;
  std::optional<core::SteadyTime> shelved_until;
  std::string shelved_by;
  std::uint32_t occurrences = 1;  ///< raised again while it waited for acknowledgement
};

/// One line of the alarm journal: what the event log and the station's journal file keep.
struct AlarmJournalEntry {
  std::int64_t utc = 0;
  std::string key;
  std::string what;  ///< "raised", "cleared", "acknowledged", "shelved", "unshelved"
  AlarmPriority priority = AlarmPriority::Medium;
  std::string text;
  std::string who;  ///< who acknowledged or shelved; empty otherwise
  /// "ALARM HIGH raised: Fault latched: backfire", "ALARM acknowledged by Kim: ...".
  [[nodiscard]] std::string line() const;
};

/// One journal entry as the JSON object appendAlarmJournal writes a line of.
[[nodiscard]] std::string alarmJournalJson(const AlarmJournalEntry& e, const std::string& station);

/// Appends `entries` to a JSON-lines journal (the file made when missing), one object per
/// line: "utc" (ISO 8601), "key", "what", "priority", "text", "who", "station". The reason,
/// with the file, when it cannot be written.
[[nodiscard]] core::Status appendAlarmJournal(const std::filesystem::path& file,
                                              const std::vector<AlarmJournalEntry>& entries,
                                              const std::string& station);

/// The station's alarms: raised from conditions, acknowledged by the operator, cleared when
/// their condition is gone, each change journaled with who and when. Qt-free; one thread.
class AlarmBook {
 public:
  explicit AlarmBook(std::size_t keep_cleared = 50) : keep_cleared_(keep_cleared) {}

  /// Every condition that holds now (all of them, each refresh): a new one raises its alarm
  /// (after its on-delay), one that is gone clears its alarm (after its off-delay), one back
  /// after clearing is raised again. `utc` is the wall time the journal says.
  void update(const std::vector<AlarmCondition>& holding, core::SteadyTime now, std::int64_t utc);
  /// A one-off alarm (a command the operator asked for and the robot refused): active until
  /// acknowledged. A key already active counts another occurrence.
  void raise(const AlarmCondition& condition, core::SteadyTime now, std::int64_t utc);
  /// Acknowledges the alarm `key` (one action); false when it waits for no acknowledgement.
  bool acknowledge(const std::string& key, const std::string& who, std::int64_t utc);
  /// Every alarm waiting for acknowledgement; how many.
  std::size_t acknowledgeAll(const std::string& who, std::int64_t utc);
  /// Silences a non-safety alarm for `duration` (it stays listed, marked); refused, with the
  /// reason, for a safety alarm or one that is not active.
  [[nodiscard]] core::Status shelve(const std::string& key, const std::string& who,
                                    std::chrono::minutes duration, core::SteadyTime now,
                                    std::int64_t utc);

  /// The alarm list: those waiting for acknowledgement first (by priority, newest first), then
  /// the acknowledged active ones, then the cleared history (newest first).
  [[nodiscard]] std::vector<const Alarm*> list() const;
  /// The highest priority waiting for acknowledgement and not shelved: what sounds now.
  [[nodiscard]] std::optional<AlarmPriority> sounding() const;
  [[nodiscard]] std::size_t unacknowledged() const;
  /// Of those, the ones not shelved: what the status bar flashes for.
  [[nodiscard]] std::size_t unacknowledgedUnshelved() const;
  [[nodiscard]] const Alarm* find(const std::string& key) const;
  /// The journal since the last call, oldest first.
  [[nodiscard]] std::vector<AlarmJournalEntry> takeJournal();
  /// Counts every change of the list: a view redraws when it moved.
  [[nodiscard]] std::uint64_t revision() const { return revision_; }

 private:
  struct Pending {
    core::SteadyTime since;
  };
  void journal(const Alarm& a, std::string what, std::int64_t utc, std::string who = {});
  void retire(std::int64_t utc);  ///< moves cleared and acknowledged alarms to the history

  std::size_t keep_cleared_;
  std::map<std::string, Alarm> alarms_;      ///< not yet history, by key
  std::map<std::string, Pending> raising_;   ///< holding, within its on-delay
  std::map<std::string, Pending> clearing_;  ///< gone, within its off-delay
  std::deque<Alarm> history_;                ///< cleared and acknowledged, newest first
  std::vector<AlarmJournalEntry> journal_;
  std::uint64_t revision_ = 0;
};

}  // namespace apscr::presenter
