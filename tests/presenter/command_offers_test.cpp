// What the station offers the operator, and its manual drive's deadman: the presenter's
// decisions, without a display or a link (the drive's output is recorded, not sent).
#include "apscr/presenter/command_offers.hpp"
#include "apscr/presenter/teleop_driver.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace apscr::presenter {
namespace {

using core::CommandKind;

core::RobotStatus manualHeldBy(const std::string& holder) {
  core::RobotStatus st;
  st.mode = core::Mode::Manual;
  st.control_holder = holder;
  return st;
}

TEST(CommandOffers, TheReasonsInTheOperatorsLanguageAreTheEnglishOnesWithoutATranslator) {
  EXPECT_EQ(reviewingWhy(), kReviewingWhy);
  EXPECT_EQ(signedOutWhy(), kSignedOutWhy);
}

TEST(CommandOffers, TheRobotsBlockersTheLinkAndTheStatesAgeDecide) {
  core::RobotStatus st;
  st.command_blockers[static_cast<std::size_t>(CommandKind::Resume)] = "nothing is paused";
  const CommandOffers live = commandOffers(st, true, true, "", "me@1");
  EXPECT_TRUE(live.of(CommandKind::AutonomousMode).enabled);
  EXPECT_FALSE(live.of(CommandKind::Resume).enabled);
  EXPECT_EQ(live.of(CommandKind::Resume).why, "nothing is paused");
  for (const auto& [fresh, up, why] : {std::tuple{true, false, "the link to the robot is down"},
                                       std::tuple{false, true, "the robot's state is stale"}}) {
    const CommandOffers o = commandOffers(st, fresh, up, "", "me@1");
    EXPECT_FALSE(o.of(CommandKind::AutonomousMode).enabled);
    EXPECT_EQ(o.of(CommandKind::AutonomousMode).why, why);
    EXPECT_TRUE(o.of(CommandKind::EmergencyStop).enabled) << "the stop is never disabled";
  }
  EXPECT_EQ(commandOffers(std::nullopt, false, true, "", "me").of(CommandKind::Reset).why,
            "waiting for the robot's state");
}

TEST(CommandOffers, AReviewOffersNothingButTheEmergencyStop) {
  // A recorded state that would accept everything: still nothing goes to the live robot.
  const CommandOffers o = commandOffers(manualHeldBy("me@1"), true, true, kReviewingWhy, "me@1");
  for (int i = 0; i < core::kCommandKindCount; ++i) {
    const auto kind = static_cast<CommandKind>(i);
    if (kind == CommandKind::EmergencyStop) {
      EXPECT_TRUE(o.of(kind).enabled);
    } else {
      EXPECT_FALSE(o.of(kind).enabled) << core::commandKindName(kind);
      EXPECT_EQ(o.of(kind).why, kReviewingWhy);
    }
  }
  EXPECT_FALSE(o.drive.enabled);
}

TEST(CommandOffers, ControlIsTakenByAnotherStationAndDrivenAndReleasedByItsHolder) {
  const CommandOffers mine = commandOffers(manualHeldBy("me@1"), true, true, "", "me@1");
  EXPECT_TRUE(mine.this_station_holds);
  EXPECT_TRUE(mine.drive.enabled);
  EXPECT_TRUE(mine.of(CommandKind::ReleaseControl).enabled);
  EXPECT_FALSE(mine.of(CommandKind::TakeControl).enabled);
  const CommandOffers theirs = commandOffers(manualHeldBy("other@2"), true, true, "", "me@1");
  EXPECT_FALSE(theirs.drive.enabled);
  EXPECT_FALSE(theirs.of(CommandKind::ReleaseControl).enabled);
  EXPECT_TRUE(theirs.of(CommandKind::TakeControl).enabled);
  EXPECT_NE(theirs.control_text.find("other@2"), std::string::npos) << theirs.control_text;
  // A latched fault: the holder may not drive.
  core::RobotStatus faulted = manualHeldBy("me@1");
  faulted.faults.push_back({core::FaultCause::EmergencyStop, "pressed", 1});
  EXPECT_FALSE(commandOffers(faulted, true, true, "", "me@1").drive.enabled);
}

class Driver : public ::testing::Test {
 protected:
  std::vector<link::TeleopInput> sent_;
  TeleopDriver driver_{[this](const link::TeleopInput& in) { sent_.push_back(in); }};
  widgets::model::GamepadTeleop idle_pad_;
};

TEST_F(Driver, AHeldDirectionIsSaidAgainEachRefreshAndLetGoWithOneStop) {
  driver_.hold(1, 0.2);
  EXPECT_TRUE(sent_.empty()) << "nothing is held before this station may drive";
  EXPECT_EQ(driver_.heldDirection(), 0);
  driver_.refresh(true, 0.2, idle_pad_);
  driver_.hold(1, 0.2);
  ASSERT_EQ(sent_.size(), 1u);
  EXPECT_TRUE(sent_.back().deadman);
  EXPECT_DOUBLE_EQ(sent_.back().drive_mps, 0.2);
  driver_.refresh(true, 0.2, idle_pad_);
  driver_.refresh(true, 0.2, idle_pad_);
  EXPECT_EQ(sent_.size(), 3u) << "said again at every refresh, so a frozen window lets go";
  driver_.hold(0, 0.2);
  ASSERT_EQ(sent_.size(), 4u);
  EXPECT_FALSE(sent_.back().deadman);
  driver_.refresh(true, 0.2, idle_pad_);
  EXPECT_EQ(sent_.size(), 4u) << "one explicit stop, then nothing";
}

TEST_F(Driver, LosingTheRightToDriveLetsGoAtOnce) {
  driver_.refresh(true, 0.3, idle_pad_);
  driver_.hold(-1, 0.3);
  EXPECT_LT(sent_.back().drive_mps, 0.0);
  driver_.refresh(false, 0.3, idle_pad_);  // control taken, a fault, the link down, a review
  ASSERT_FALSE(sent_.empty());
  EXPECT_FALSE(sent_.back().deadman);
  EXPECT_EQ(driver_.heldDirection(), 0);
  const std::size_t n = sent_.size();
  driver_.refresh(true, 0.3, idle_pad_);
  EXPECT_EQ(sent_.size(), n) << "given back, nothing moves until a direction is held again";
}

TEST_F(Driver, TheGamepadDrivesWhileItsDeadmanIsHeldAndNoDirectionIs) {
  widgets::model::GamepadTeleop pad;
  pad.deadman = true;
  pad.drive_mps = 0.1;
  pad.boom_mps = 0.05;
  driver_.refresh(true, 0.3, pad);
  ASSERT_EQ(sent_.size(), 1u);
  EXPECT_DOUBLE_EQ(sent_.back().boom_mps, 0.05);
  // A held direction takes over; the gamepad is not heard while it is held.
  driver_.hold(1, 0.3);
  driver_.refresh(true, 0.3, pad);
  EXPECT_DOUBLE_EQ(sent_.back().drive_mps, 0.3);
  EXPECT_DOUBLE_EQ(sent_.back().boom_mps, 0.0);
  driver_.hold(0, 0.3);
  driver_.refresh(true, 0.3, pad);
  EXPECT_DOUBLE_EQ(sent_.back().drive_mps, 0.1) << "the gamepad again";
  // Its deadman let go: one stop.
  driver_.refresh(true, 0.3, idle_pad_);
  EXPECT_FALSE(sent_.back().deadman);
  const std::size_t n = sent_.size();
  driver_.refresh(true, 0.3, idle_pad_);
  EXPECT_EQ(sent_.size(), n);
  // Held while this station may not drive: nothing.
  driver_.refresh(false, 0.3, pad);
  EXPECT_EQ(sent_.size(), n);
}

TEST_F(Driver, AReviewOpeningLetsGoAtOnceAndNothingDrivesUntilTheNextRefreshAllows) {
  widgets::model::GamepadTeleop pad;
  pad.deadman = true;
  pad.drive_mps = 0.1;
  driver_.refresh(true, 0.3, pad);
  ASSERT_TRUE(driver_.deadmanOut());
  driver_.letGo();  // a review opens between two refreshes
  ASSERT_EQ(sent_.size(), 2u);
  EXPECT_FALSE(sent_.back().deadman) << "one explicit stop at once";
  driver_.hold(1, 0.3);
  EXPECT_EQ(sent_.size(), 2u) << "a pad press before the next refresh drives nothing";
  EXPECT_EQ(driver_.heldDirection(), 0);
}

TEST_F(Driver, AGamepadHeldThroughTheLossOfControlNeedsANewPress) {
  widgets::model::GamepadTeleop pad;
  pad.deadman = true;
  pad.drive_mps = 0.1;
  driver_.refresh(true, 0.3, pad);
  driver_.refresh(false, 0.3, pad);  // the link drops, the state goes stale, control is taken
  EXPECT_FALSE(sent_.back().deadman);
  const std::size_t n = sent_.size();
  driver_.refresh(true, 0.3, pad);  // given back, the deadman still held: nothing moves
  EXPECT_EQ(sent_.size(), n);
  driver_.refresh(true, 0.3, idle_pad_);  // released
  driver_.refresh(true, 0.3, pad);        // and pressed again: it drives
  EXPECT_TRUE(sent_.back().deadman);
}

}  // namespace
}  // namespace apscr::presenter
