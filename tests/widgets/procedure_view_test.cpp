#include "apscr/widgets/model/procedure_view.hpp"

#include <gtest/gtest.h>

namespace apscr::widgets::model {
namespace {

core::RobotStatus waitingForTheMovesRelease() {
  core::RobotStatus s;
  s.mode = core::Mode::Autonomous;
  s.status = core::ProcedureStatus::Running;
  s.behavior = core::BehaviorId::MovingNextCuttingPosition;
  s.step = "release of the move (confirm each move only)";
  s.step_index = 0;
  s.step_count = 2;
  s.step_elapsed_s = 12.0;
  s.step_timeout_s = -1.0;
  s.cut = 2;
  s.cuts = 3;
  s.awaiting = core::Awaiting::ReleaseMove;
  for (auto& b : s.command_blockers) b = "not now";
  s.command_blockers[static_cast<int>(core::CommandKind::ReleaseMove)].clear();
  return s;
}

TEST(CommandOffer, FollowsTheRobotsBlockersOnlyWhileTheLinkIsUpAndTheStateFresh) {
  const auto state = std::optional<core::RobotStatus>(waitingForTheMovesRelease());
  EXPECT_TRUE(commandOffer(state, true, true, core::CommandKind::ReleaseMove).enabled);
  const CommandOffer no = commandOffer(state, true, true, core::CommandKind::MovingForward);
  EXPECT_FALSE(no.enabled);
  EXPECT_EQ(no.why, "not now");
  EXPECT_FALSE(commandOffer(state, false, true, core::CommandKind::ReleaseMove).enabled);
  EXPECT_NE(commandOffer(state, true, false, core::CommandKind::ReleaseMove).why.find("link"),
            std::string::npos);
  EXPECT_FALSE(commandOffer(std::nullopt, true, true, core::CommandKind::ReleaseMove).enabled);
}

TEST(ProcedureText, SaysTheCutTheBehaviorTheStepItsTimerAndWhatTheRobotWaitsFor) {
  core::RobotStatus s = waitingForTheMovesRelease();
  const std::string text = procedureText(s);
  EXPECT_NE(text.find("Cut 2 of 3"), std::string::npos) << text;
  EXPECT_NE(text.find("MovingNextCuttingPosition"), std::string::npos) << text;
  EXPECT_NE(text.find("step 1/2"), std::string::npos) << text;
  EXPECT_NE(text.find("12 s"), std::string::npos) << text;
  EXPECT_NE(text.find("RELEASE THE MOVE"), std::string::npos) << text;
  EXPECT_EQ(text.find("MOVING FORWARD"), std::string::npos) << text;
  s.awaiting = core::Awaiting::MovingForward;  // after preheat: the source's Moving Forward
  EXPECT_NE(procedureText(s).find("PREHEAT OK? MOVING FORWARD"), std::string::npos)
      << procedureText(s);
  s.awaiting = core::Awaiting::Nothing;
  s.step_timeout_s = 60.0;
  EXPECT_NE(procedureText(s).find("12 / 60 s"), std::string::npos) << procedureText(s);
  EXPECT_EQ(procedureText(s).find("MOVING FORWARD"), std::string::npos);
  EXPECT_EQ(procedureText(s).find("RELEASE"), std::string::npos);
}

TEST(SafetyText, ListsEveryLatchedFaultWithItsCause) {
  core::RobotStatus s;
  EXPECT_EQ(safetyText(s).rfind("Safe", 0), 0u);
  s.faults.push_back({core::FaultCause::FlameLost, "flame lost while the gas valves are open", 0});
  s.faults.push_back({core::FaultCause::LinkLost, "station heartbeat lost", 0});
  const std::string text = safetyText(s);
  EXPECT_EQ(text.rfind("FAULT", 0), 0u);
  EXPECT_NE(text.find("flame-lost: flame lost"), std::string::npos) << text;
  EXPECT_NE(text.find("link-lost"), std::string::npos) << text;
}

using core::BehaviorId;
const std::vector<BehaviorId> kStart = {BehaviorId::SelfWalkThrough, BehaviorId::CheckDistance10cm,
                                        BehaviorId::InitialAlignmentWithLane,
                                        BehaviorId::MeasureDepthOfPoorStrip};
const std::vector<BehaviorId> kCut = {
    BehaviorId::CheckSensorStatus4Navigation, BehaviorId::MovingNextCuttingPosition,
    BehaviorId::CheckDistance10cm, BehaviorId::Preheating4Cutting};

TEST(ProcedureRows, TheStartSequenceIsDoneAndTheCutsCurrentBehaviorShowsItsStepAndTimer) {
  core::RobotStatus s = waitingForTheMovesRelease();
  s.start_sequence = false;
  s.sequence_index = 1;
  s.procedure_elapsed_s = 90.0;
  const auto rows = procedureRows(s, kStart, kCut);
  ASSERT_EQ(rows.size(), 8u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[i].state, StepState::Done) << i;
  EXPECT_EQ(rows[4].state, StepState::Done);
  EXPECT_EQ(rows[5].state, StepState::Current);
  EXPECT_EQ(rows[5].sequence, "Cut 2");
  EXPECT_EQ(rows[5].detail,
            "step 1/2: release of the move (confirm each move only) (12 s) - waits for the "
            "release of the move");
  EXPECT_EQ(rows[5].progress, -1.0) << "no timeout: no progress bar";
  EXPECT_EQ(rows[6].state, StepState::Next);
  // A step with a timeout fills its bar; a paused one says so.
  s.step_timeout_s = 48.0;
  s.status = core::ProcedureStatus::Paused;
  s.awaiting = core::Awaiting::Nothing;
  const auto paused = procedureRows(s, kStart, kCut);
  EXPECT_NEAR(paused[5].progress, 0.25, 1e-12);
  EXPECT_NE(paused[5].detail.find("12 / 48 s) [paused]"), std::string::npos) << paused[5].detail;
}

TEST(ProcedureRows, NothingIsCurrentBeforeTheStartAndEverythingIsDoneAtTheEnd) {
  core::RobotStatus s;
  s.status = core::ProcedureStatus::NotStarted;
  for (const ProcedureRow& r : procedureRows(s, kStart, kCut)) EXPECT_EQ(r.state, StepState::Next);
  s.status = core::ProcedureStatus::Running;
  s.procedure_elapsed_s = 1.0;
  s.start_sequence = true;
  s.sequence_index = 1;
  s.behavior = core::BehaviorId::CheckDistance10cm;
  const auto rows = procedureRows(s, kStart, kCut);
  EXPECT_EQ(rows[1].state, StepState::Current);
  EXPECT_EQ(rows[6].state, StepState::Next) << "the same behavior in the cut is not current";
  s.status = core::ProcedureStatus::Finished;
  for (const ProcedureRow& r : procedureRows(s, kStart, kCut)) EXPECT_EQ(r.state, StepState::Done);
}

TEST(ProcedureRows, ThePlanIsShownAgainstTheHour) {
  core::RobotStatus s;
  EXPECT_EQ(planText(s), "No cut plan yet (the strip is measured first)");
  s.cut = 2;
  s.cuts = 5;
  s.cuts_done = 1;
  s.pieces = 6;
  s.piece_mass_t = 18.25;
  s.procedure_elapsed_s = 760.0;
  s.plan_total_s = 2880.0;
  EXPECT_EQ(planText(s),
            "Cut 2 of 5, 1 done; 6 pieces of 18.2 t · 12:40 used of 1:00:00 · plan 48:00, fits");
  s.procedure_elapsed_s = 3700.0;
  s.plan_fits = false;
  s.plan_warning = "9 cuts need 1:10:00";
  const std::string late = planText(s);
  EXPECT_NE(late.find("1:01:40 used of 1:00:00 (OVER THE HOUR)"), std::string::npos) << late;
  EXPECT_NE(late.find("does not fit: 9 cuts need 1:10:00"), std::string::npos) << late;
  EXPECT_EQ(clockText(59.6), "1:00");
}

}  // namespace
}  // namespace apscr::widgets::model
