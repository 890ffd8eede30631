// What the station shows of an enumeration is, in English, exactly the name the files and the
// wire carry (the shown_names functions are the translation's source texts).
#include "apscr/widgets/model/shown_names.hpp"
#include "apscr/widgets/model/command_tracker.hpp"

#include <gtest/gtest.h>

#include <string>

namespace apscr::widgets::model {
namespace {

template <typename E, typename Shown, typename Name>
void expectSame(int count, Shown shown, Name name, const char* what) {
  for (int i = 0; i < count; ++i) {
    const auto e = static_cast<E>(i);
    EXPECT_EQ(shown(e), std::string(name(e))) << what << " " << i;
  }
}

TEST(ShownNames, InEnglishEachIsTheNameTheFilesAndTheWireCarry) {
  expectSame<core::Mode>(core::kModeCount, shownMode, core::modeName, "mode");
  expectSame<core::ProcedureStatus>(core::kProcedureStatusCount, shownProcedureStatus,
                                    core::procedureStatusName, "procedure status");
  expectSame<core::Awaiting>(core::kAwaitingCount, shownAwaiting, core::awaitingName, "awaiting");
  expectSame<core::FaultCause>(core::kFaultCauseCount, shownFaultCause, core::faultCauseName,
                               "fault cause");
  expectSame<core::CommandKind>(core::kCommandKindCount, shownCommandKind, core::commandKindName,
                                "command kind");
  expectSame<core::SensorState>(core::kSensorStateCount, shownSensorState, core::sensorStateName,
                                "sensor state");
  expectSame<core::RobotEventKind>(core::kRobotEventKindCount, shownRobotEventKind,
                                   core::robotEventKindName, "robot event kind");
  expectSame<CommandState>(6, shownCommandState, commandStateName, "command state");
}

}  // namespace
}  // namespace apscr::widgets::model
