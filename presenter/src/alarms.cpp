#include "apscr/presenter/alarms.hpp"

#include "apscr/core/text.hpp"
#include "apscr/presenter/robot_clock.hpp"
#include "apscr/presenter/shown_names.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <set>
#include <tuple>
#include <utility>

namespace apscr::presenter {

std::string_view alarmPriorityName(AlarmPriority p) {
  switch (p) {
    case AlarmPriority::High: return "HIGH";
    case AlarmPriority::Medium: return "MEDIUM";
    case AlarmPriority::Low: return "LOW";
  }
  return "?";
}

std::string_view alarmStateName(AlarmState s) {
  switch (s) {
    case AlarmState::Unacknowledged: return "active, unacknowledged";
    case AlarmState::Acknowledged: return "active, acknowledged";
    case AlarmState::ClearedUnacknowledged: return "cleared, unacknowledged";
    case AlarmState::Cleared: return "cleared";
  }
  return "?";
}

namespace {

/// A journal entry's `what` (the journal's own English, kept in the file) as the event log
/// shows it.
std::string shownWhat(const std::string& what) {
  if (what == "raised") return text::translate("Alarms", "raised");
  if (what == "cleared") return text::translate("Alarms", "cleared");
  if (what == "acknowledged") return text::translate("Alarms", "acknowledged");
  if (what == "unshelved") return text::translate("Alarms", "unshelved");
  // "shelved for 10 min" (AlarmBook::shelve)
  constexpr std::string_view shelved = "shelved for ";
  constexpr std::string_view minutes = " min";
  if (what.size() > shelved.size() + minutes.size() && what.starts_with(shelved) &&
      what.ends_with(minutes)) {
    const std::string count =
        what.substr(shelved.size(), what.size() - shelved.size() - minutes.size());
    return text::arg(text::translate("Alarms", "shelved for %1 min"), {count});
  }
  return what;
}

}  // namespace

std::string AlarmJournalEntry::line() const {
  std::string s = what == "raised" ? text::arg(text::translate("Alarms", "%1 raised"),
                                               {shownAlarmPriority(priority)})
                                   : shownWhat(what);
  if (!who.empty()) s = text::arg(text::translate("Alarms", "%1 by %2"), {s, who});
  return text::arg(text::translate("Alarms", "ALARM %1: %2"), {s, text});
}

std::string alarmJournalJson(const AlarmJournalEntry& e, const std::string& station) {
  const nlohmann::json j{
      {"utc", utcIsoText(e.utc)}, {"key", e.key},
      {"what", e.what},           {"priority", std::string(alarmPriorityName(e.priority))},
      {"text", e.text},           {"who", e.who},
      {"station", station}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

core::Status appendAlarmJournal(const std::filesystem::path& file,
                                const std::vector<AlarmJournalEntry>& entries,
                                const std::string& station) {
  if (entries.empty()) return {};
  std::ofstream out(file, std::ios::app | std::ios::binary);
  if (!out) {
    return {core::ErrorCode::Unavailable,
            text::arg(text::translate("Files", "cannot open %1"), {file.string()})};
  }
  for (const AlarmJournalEntry& e : entries) out << alarmJournalJson(e, station) << '\n';
  out.flush();
  if (!out) {
    return {core::ErrorCode::Unavailable,
            text::arg(text::translate("Files", "cannot write %1"), {file.string()})};
  }
  return {};
}

void AlarmBook::journal(const Alarm& a, std::string what, std::int64_t utc, std::string who) {
  journal_.push_back({utc, a.condition.key, std::move(what), a.condition.priority, a.condition.text,
                      std::move(who)});
  ++revision_;
}

void AlarmBook::retire(std::int64_t /*utc*/) {
  for (auto it = alarms_.begin(); it != alarms_.end();) {
    if (it->second.state == AlarmState::Cleared) {
      history_.push_front(std::move(it->second));
      it = alarms_.erase(it);
    } else {
      ++it;
    }
  }
  while (history_.size() > keep_cleared_) history_.pop_back();
}

void AlarmBook::update(const std::vector<AlarmCondition>& holding, core::SteadyTime now,
                       std::int64_t utc) {
  std::set<std::string> held;
  for (const AlarmCondition& c : holding) {
    held.insert(c.key);
    clearing_.erase(c.key);
    if (const auto it = alarms_.find(c.key); it != alarms_.end()) {
      Alarm& a = it->second;
      if (a.event) continue;  // a one-off's key held as a condition: not the same alarm
      if (a.state == AlarmState::ClearedUnacknowledged) {  // back before anyone acknowledged
        a.state = AlarmState::Unacknowledged;
        a.cleared_utc.reset();
        ++a.occurrences;
        a.condition.text = c.text;
        journal(a, "raised", utc);
      } else if (c.priority < a.condition.priority && a.state == AlarmState::Acknowledged) {
        a.condition.text = c.text;  // worse than when acknowledged: it asks again
        a.condition.priority = c.priority;
        a.state = AlarmState::Unacknowledged;
        ++a.occurrences;
        journal(a, "raised", utc);
      } else if (a.condition.text != c.text || a.condition.priority != c.priority) {
        a.condition.text = c.text;
        a.condition.priority = c.priority;
        ++revision_;
      }
      continue;
    }
    const auto delay = c.safety ? std::chrono::milliseconds(0) : c.on_delay;
    if (delay.count() > 0) {
      const auto [pending, inserted] = raising_.try_emplace(c.key, Pending{now});
      if (now - pending->second.since < delay) continue;
    }
    raising_.erase(c.key);
    Alarm a;
    a.condition = c;
    a.raised_utc = utc;
    journal(a, "raised", utc);
    alarms_.emplace(c.key, std::move(a));
  }
  std::erase_if(raising_, [&](const auto& p) { return held.count(p.first) == 0; });
  for (auto& [key, a] : alarms_) {
    const bool active =
        a.state == AlarmState::Unacknowledged || a.state == AlarmState::Acknowledged;
    if (a.event || !active || held.count(key) != 0) continue;
    // A safety alarm is raised at once, but may wait out an off-delay (it stays raised).
    const auto delay = a.condition.off_delay;
    if (delay.count() > 0) {
      const auto [pending, inserted] = clearing_.try_emplace(key, Pending{now});
      if (now - pending->second.since < delay) continue;
    }
    clearing_.erase(key);
    a.cleared_utc = utc;
    a.state = a.state == AlarmState::Acknowledged ? AlarmState::Cleared
                                                  : AlarmState::ClearedUnacknowledged;
    a.shelved_until.reset();
    journal(a, "cleared", utc);
  }
  for (auto& [key, a] : alarms_) {
    if (a.shelved_until && now >= *a.shelved_until) {
      a.shelved_until.reset();
      journal(a, "unshelved", utc);
    }
  }
  retire(utc);
}

void AlarmBook::raise(const AlarmCondition& condition, core::SteadyTime /*now*/, std::int64_t utc) {
  if (const auto it = alarms_.find(condition.key); it != alarms_.end()) {
    Alarm& a = it->second;
    ++a.occurrences;
    a.condition.text = condition.text;
    a.state = AlarmState::Unacknowledged;
    journal(a, "raised", utc);
    return;
  }
  Alarm a;
  a.condition = condition;
  a.event = true;
  a.raised_utc = utc;
  journal(a, "raised", utc);
  alarms_.emplace(condition.key, std::move(a));
}

bool AlarmBook::acknowledge(const std::string& key, const std::string& who, std::int64_t utc) {
  const auto it = alarms_.find(key);
  if (it == alarms_.end()) return false;
  Alarm& a = it->second;
  if (a.state == AlarmState::Unacknowledged) {
    a.state = a.event ? AlarmState::Cleared : AlarmState::Acknowledged;
    if (a.event) a.cleared_utc = utc;
  } else if (a.state == AlarmState::ClearedUnacknowledged) {
    a.state = AlarmState::Cleared;
  } else {
    return false;
  }
  a.acknowledged_utc = utc;
  a.acknowledged_by = who;
  journal(a, "acknowledged", utc, who);
  retire(utc);
  return true;
}

std::size_t AlarmBook::acknowledgeAll(const std::string& who, std::int64_t utc) {
  std::vector<std::string> keys;
  for (const auto& [key, a] : alarms_) {
    if (a.state == AlarmState::Unacknowledged || a.state == AlarmState::ClearedUnacknowledged)
      keys.push_back(key);
  }
  std::size_t n = 0;
  for (const std::string& k : keys) n += acknowledge(k, who, utc) ? 1 : 0;
  return n;
}

core::Status AlarmBook::shelve(const std::string& key, const std::string& who,
                               std::chrono::minutes duration, core::SteadyTime now,
                               std::int64_t utc) {
  const auto it = alarms_.find(key);
  if (it == alarms_.end() || (it->second.state != AlarmState::Unacknowledged &&
                              it->second.state != AlarmState::Acknowledged)) {
    return {core::ErrorCode::Refused,
            text::arg(text::translate("Alarms", "no active alarm \"%1\" to shelve"), {key})};
  }
  Alarm& a = it->second;
  if (a.condition.safety) {
    return {core::ErrorCode::Refused,
            text::arg(text::translate("Alarms", "\"%1\" is a safety alarm: it cannot be shelved"),
                      {a.condition.text})};
  }
  if (duration.count() <= 0) {
    return {core::ErrorCode::InvalidArgument,
            text::translate("Alarms", "a shelving lasts a positive number of minutes")};
  }
  a.shelved_until = now + duration;
  a.shelved_by = who;
  journal(a, "shelved for " + std::to_string(duration.count()) + " min", utc, who);
  return {};
}

std::vector<const Alarm*> AlarmBook::list() const {
  std::vector<const Alarm*> out;
  for (const auto& [key, a] : alarms_) out.push_back(&a);
  const auto group = [](const Alarm& a) {
    switch (a.state) {
      case AlarmState::Unacknowledged:
      case AlarmState::ClearedUnacknowledged: return 0;
      case AlarmState::Acknowledged: return 1;
      case AlarmState::Cleared: return 2;
    }
    return 2;
  };
  std::sort(out.begin(), out.end(), [&](const Alarm* x, const Alarm* y) {
    return std::make_tuple(group(*x), static_cast<int>(x->condition.priority), -x->raised_utc) <
           std::make_tuple(group(*y), static_cast<int>(y->condition.priority), -y->raised_utc);
  });
  for (const Alarm& a : history_) out.push_back(&a);
  return out;
}

std::optional<AlarmPriority> AlarmBook::sounding() const {
  std::optional<AlarmPriority> p;
  for (const auto& [key, a] : alarms_) {
    if (a.state != AlarmState::Unacknowledged || a.shelved_until) continue;
    if (!p || a.condition.priority < *p) p = a.condition.priority;
  }
  return p;
}

std::size_t AlarmBook::unacknowledged() const {
  return static_cast<std::size_t>(std::count_if(alarms_.begin(), alarms_.end(), [](const auto& p) {
    return p.second.state == AlarmState::Unacknowledged ||
           p.second.state == AlarmState::ClearedUnacknowledged;
  }));
}

std::size_t AlarmBook::unacknowledgedUnshelved() const {
  return static_cast<std::size_t>(std::count_if(alarms_.begin(), alarms_.end(), [](const auto& p) {
    return !p.second.shelved_until && (p.second.state == AlarmState::Unacknowledged ||
                                       p.second.state == AlarmState::ClearedUnacknowledged);
  }));
}

const Alarm* AlarmBook::find(const std::string& key) const {
  const auto it = alarms_.find(key);
  return it != alarms_.end() ? &it->second : nullptr;
}

std::vector<AlarmJournalEntry> AlarmBook::takeJournal() {
  std::vector<AlarmJournalEntry> out;
  out.swap(journal_);
  return out;
}

}  // namespace apscr::presenter
