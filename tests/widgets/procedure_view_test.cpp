#include "apscr/widgets/model/procedure_view.hpp"

#include <gtest/gtest.h>

namespace apscr::widgets::model {
namespace {

core::RobotStatus waitingForMovingForward() {
  core::RobotStatus s;
  s.mode_name = "autonomous";
  s.status_name = "running";
  s.behavior_name = "MovingNextCuttingPosition";
  s.step = "wait for the operator's Moving Forward";
  s.step_index = 0;
  s.step_count = 2;
  s.step_elapsed_s = 12.0;
  s.step_timeout_s = -1.0;
  s.cut = 2;
  s.cuts = 3;
  s.awaiting = 2;
  for (auto& b : s.command_blockers) b = "not now";
  s.command_blockers[static_cast<int>(core::CommandKind::MovingForward)].clear();
  return s;
}

TEST(CommandOffer, FollowsTheRobotsBlockersOnlyWhileTheLinkIsUpAndTheStateFresh) {
  const auto state = std::optional<core::RobotStatus>(waitingForMovingForward());
  EXPECT_TRUE(commandOffer(state, true, true, core::CommandKind::MovingForward).enabled);
  const CommandOffer no = commandOffer(state, true, true, core::CommandKind::ConfirmPreheat);
  EXPECT_FALSE(no.enabled);
  EXPECT_EQ(no.why, "not now");
  EXPECT_FALSE(commandOffer(state, false, true, core::CommandKind::MovingForward).enabled);
  EXPECT_NE(commandOffer(state, true, false, core::CommandKind::MovingForward).why.find("link"),
            std::string::npos);
  EXPECT_FALSE(commandOffer(std::nullopt, true, true, core::CommandKind::MovingForward).enabled);
}

TEST(ProcedureText, SaysTheCutTheBehaviorTheStepItsTimerAndWhatTheRobotWaitsFor) {
  core::RobotStatus s = waitingForMovingForward();
  const std::string text = procedureText(s);
  EXPECT_NE(text.find("Cut 2 of 3"), std::string::npos) << text;
  EXPECT_NE(text.find("MovingNextCuttingPosition"), std::string::npos) << text;
  EXPECT_NE(text.find("step 1/2"), std::string::npos) << text;
  EXPECT_NE(text.find("12 s"), std::string::npos) << text;
  EXPECT_NE(text.find("MOVING FORWARD"), std::string::npos) << text;
  s.awaiting = 0;
  s.step_timeout_s = 60.0;
  EXPECT_NE(procedureText(s).find("12 / 60 s"), std::string::npos) << procedureText(s);
  EXPECT_EQ(procedureText(s).find("MOVING FORWARD"), std::string::npos);
}

TEST(SafetyText, ListsEveryLatchedFaultWithItsCause) {
  core::RobotStatus s;
  EXPECT_EQ(safetyText(s).rfind("Safe", 0), 0u);
  s.faults.push_back({1, "flame-lost", "flame lost while the gas valves are open", 0});
  s.faults.push_back({8, "link-lost", "station heartbeat lost", 0});
  const std::string text = safetyText(s);
  EXPECT_EQ(text.rfind("FAULT", 0), 0u);
  EXPECT_NE(text.find("flame-lost: flame lost"), std::string::npos) << text;
  EXPECT_NE(text.find("link-lost"), std::string::npos) << text;
}

}  // namespace
}  // namespace apscr::widgets::model
