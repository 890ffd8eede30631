#include "apscr/presenter/shown_names.hpp"

#include "apscr/core/text.hpp"

namespace apscr::presenter {

std::string shownAlarmPriority(AlarmPriority p) {
  switch (p) {
    case AlarmPriority::High: return text::translate("Alarms", "HIGH");
    case AlarmPriority::Medium: return text::translate("Alarms", "MEDIUM");
    case AlarmPriority::Low: return text::translate("Alarms", "LOW");
  }
  return "?";
}

std::string shownAlarmState(AlarmState s) {
  switch (s) {
    case AlarmState::Unacknowledged: return text::translate("Alarms", "active, unacknowledged");
    case AlarmState::Acknowledged: return text::translate("Alarms", "active, acknowledged");
    case AlarmState::ClearedUnacknowledged:
      return text::translate("Alarms", "cleared, unacknowledged");
    case AlarmState::Cleared: return text::translate("Alarms", "cleared");
  }
  return "?";
}

}  // namespace apscr::presenter
