#pragma once

#include "apscr/presenter/alarms.hpp"
#include "apscr/widgets/model/shown_names.hpp"

#include <string>

// What the station shows a person of an enumeration, in the operator's language
// (text::translate); in English exactly what the *Name function says, which stays the name in
// files, journals, alarm keys and on the wire. The robot's enumerations are widgets/model's
// (the view models below the presenter show them too); the alarms' are the presenter's.
namespace apscr::presenter {

using widgets::model::shownAwaiting;
using widgets::model::shownCommandKind;
using widgets::model::shownCommandState;
using widgets::model::shownFaultCause;
using widgets::model::shownMode;
using widgets::model::shownProcedureStatus;
using widgets::model::shownRobotEventKind;
using widgets::model::shownSensorState;

/// "HIGH", "MEDIUM", "LOW" (alarmPriorityName, which the alarm journal writes).
[[nodiscard]] std::string shownAlarmPriority(AlarmPriority p);
/// "active, unacknowledged", ..., "cleared" (alarmStateName).
[[nodiscard]] std::string shownAlarmState(AlarmState s);

}  // namespace apscr::presenter
