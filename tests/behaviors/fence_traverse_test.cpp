#include "apscr/behaviors/fence_traverse.hpp"

#include <gtest/gtest.h>

namespace apscr::behaviors {
namespace {

core::OperatorCommand command(core::CommandKind kind, std::uint32_t seq = 1) {
  return {"station#" + std::to_string(seq), "station", seq, kind, 0};
}

TEST(FenceTraverse, DrivesAtSteadySpeedUntilTheCuttingPosition) {
  FenceTraverse t({.speed_mps = 0.25, .cut_pitch_m = 5.0, .end_x_m = 60.0}, 0.0);
  EXPECT_EQ(t.phase(), TraversePhase::Driving);
  EXPECT_DOUBLE_EQ(t.targetX(), 5.0);
  EXPECT_DOUBLE_EQ(t.update(0.0, {}), 0.25);
  EXPECT_DOUBLE_EQ(t.update(3.0, {}), 0.25);
  // Slows down on the last stretch, never below the creep speed.
  EXPECT_LT(t.update(4.9, {}), 0.25);
  EXPECT_GT(t.update(4.985, {}), 0.0);
  EXPECT_DOUBLE_EQ(t.update(4.995, {}), 0.0);
  EXPECT_EQ(t.phase(), TraversePhase::WaitingForMovingForward);
  EXPECT_EQ(t.positionsReached(), 1);
  EXPECT_DOUBLE_EQ(t.update(4.995, {}), 0.0);  // stays stopped while waiting
}

TEST(FenceTraverse, MovingForwardWhileDrivingIsRejectedAndChangesNothing) {
  FenceTraverse t({}, 0.0);
  const double target = t.targetX();
  const core::CommandAck ack = t.handle(command(core::CommandKind::MovingForward, 7), {});
  EXPECT_EQ(ack.result, core::AckResult::Rejected);
  EXPECT_EQ(ack.command_id, "station#7");
  EXPECT_EQ(ack.seq, 7u);
  EXPECT_NE(ack.reason.find("waits at a cutting position"), std::string::npos) << ack.reason;
  EXPECT_EQ(t.phase(), TraversePhase::Driving);
  EXPECT_DOUBLE_EQ(t.targetX(), target);
}

TEST(FenceTraverse, MovingForwardWhileWaitingDrivesToTheNextPosition) {
  FenceTraverse t({.cut_pitch_m = 5.0}, 0.0);
  (void)t.update(5.0, {});
  ASSERT_EQ(t.phase(), TraversePhase::WaitingForMovingForward);
  const core::CommandAck ack = t.handle(command(core::CommandKind::MovingForward), {});
  EXPECT_EQ(ack.result, core::AckResult::Accepted);
  EXPECT_EQ(t.phase(), TraversePhase::Driving);
  EXPECT_DOUBLE_EQ(t.targetX(), 10.0);
}

TEST(FenceTraverse, PauseAndResume) {
  FenceTraverse t({}, 0.0);
  EXPECT_EQ(t.handle(command(core::CommandKind::Resume), {}).result, core::AckResult::Rejected);
  EXPECT_EQ(t.handle(command(core::CommandKind::Pause), {}).result, core::AckResult::Accepted);
  EXPECT_EQ(t.phase(), TraversePhase::Paused);
  EXPECT_DOUBLE_EQ(t.update(1.0, {}), 0.0);
  EXPECT_EQ(t.handle(command(core::CommandKind::Pause), {}).result, core::AckResult::Rejected);
  EXPECT_EQ(t.handle(command(core::CommandKind::Resume), {}).result, core::AckResult::Accepted);
  EXPECT_GT(t.update(1.0, {}), 0.0);
}

TEST(FenceTraverse, CuttingCommandsAreRejectedWithAReason) {
  FenceTraverse t({}, 0.0);
  for (auto kind :
       {core::CommandKind::ConfirmPreheat, core::CommandKind::Abort, core::CommandKind::Reset}) {
    const core::CommandAck ack = t.handle(command(kind), {});
    EXPECT_EQ(ack.result, core::AckResult::Rejected);
    EXPECT_FALSE(ack.reason.empty());
  }
  EXPECT_EQ(t.phase(), TraversePhase::Driving);
}

TEST(FenceTraverse, FinishesAtTheEndOfTheStrip) {
  FenceTraverse t({.cut_pitch_m = 5.0, .end_x_m = 7.0}, 0.0);
  (void)t.update(5.0, {});
  ASSERT_EQ(t.phase(), TraversePhase::WaitingForMovingForward);
  ASSERT_EQ(t.handle(command(core::CommandKind::MovingForward), {}).result,
            core::AckResult::Accepted);
  EXPECT_DOUBLE_EQ(t.targetX(), 7.0);  // clamped to the strip's end
  (void)t.update(7.0, {});
  EXPECT_EQ(t.phase(), TraversePhase::Finished);
  EXPECT_EQ(t.handle(command(core::CommandKind::MovingForward), {}).result,
            core::AckResult::Rejected);
}

}  // namespace
}  // namespace apscr::behaviors
