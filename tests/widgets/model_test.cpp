#include "apscr/widgets/model/command_tracker.hpp"
#include "apscr/widgets/model/link_health.hpp"
#include "apscr/widgets/model/plant_scene.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace apscr::widgets::model {
namespace {

using std::chrono::milliseconds;

TEST(LinkHealth, WaitingThenDownWhenNothingArrives) {
  const core::SteadyTime start{};
  EXPECT_EQ(evaluateLinkHealth(start + milliseconds(200), start, std::nullopt).state,
            LinkState::Waiting);
  const LinkHealthView down = evaluateLinkHealth(start + milliseconds(1500), start, std::nullopt);
  EXPECT_EQ(down.state, LinkState::Down);
  EXPECT_FALSE(down.heartbeat_age.has_value());
  EXPECT_NE(down.text.find("no heartbeat"), std::string::npos) << down.text;
}

TEST(LinkHealth, UpStaleDownByHeartbeatAge) {
  const core::SteadyTime start{};
  const core::SteadyTime hb = start + milliseconds(100);
  EXPECT_EQ(evaluateLinkHealth(hb + milliseconds(50), start, hb).state, LinkState::Up);
  EXPECT_EQ(evaluateLinkHealth(hb + milliseconds(299), start, hb).state, LinkState::Up);
  EXPECT_EQ(evaluateLinkHealth(hb + milliseconds(300), start, hb).state, LinkState::Stale);
  const auto down = evaluateLinkHealth(hb + milliseconds(2500), start, hb);
  EXPECT_EQ(down.state, LinkState::Down);
  EXPECT_NE(down.text.find("2.5 s"), std::string::npos) << down.text;
  ASSERT_TRUE(down.heartbeat_age.has_value());
  EXPECT_EQ(*down.heartbeat_age, milliseconds(2500));
}

TEST(LinkHealth, AReplaysHeartbeatIsNeverALiveLink) {
  const core::SteadyTime start{};
  const core::SteadyTime hb = start + milliseconds(100);
  const LinkHealthView replay = evaluateLinkHealth(hb + milliseconds(50), start, hb, true);
  EXPECT_EQ(replay.state, LinkState::Replay);
  EXPECT_NE(replay.text.find("REPLAY, not a live robot"), std::string::npos) << replay.text;
  EXPECT_EQ(evaluateLinkHealth(hb + milliseconds(400), start, hb, true).state, LinkState::Replay);
  // A replay that has stopped is a link down like any other.
  EXPECT_EQ(evaluateLinkHealth(hb + milliseconds(2500), start, hb, true).state, LinkState::Down);
}

core::OperatorCommand cmd(std::uint32_t seq) {
  return {"st#" + std::to_string(seq), "st", seq, core::CommandKind::MovingForward, 0};
}

TEST(CommandTracker, PendingThenAnsweredOnce) {
  CommandTracker tracker(milliseconds(1000));
  const core::SteadyTime t0{};
  tracker.onSent(cmd(1), t0);
  EXPECT_EQ(tracker.latest()->state, CommandState::Pending);
  EXPECT_NE(tracker.latestText().find("pending"), std::string::npos);
  core::CommandAck ack{"st#1", "st", 1, core::AckResult::Rejected, "not now", 0};
  EXPECT_TRUE(tracker.onAck(ack, t0 + milliseconds(12)));
  EXPECT_EQ(tracker.latest()->state, CommandState::Rejected);
  EXPECT_EQ(tracker.latestText(), "moving-forward: rejected in 12 ms - not now");
  ack.result = core::AckResult::Accepted;
  EXPECT_FALSE(tracker.onAck(ack, t0 + milliseconds(20)));  // the first answer stands
  EXPECT_EQ(tracker.latest()->state, CommandState::Rejected);
  EXPECT_FALSE(tracker.onAck({"other#9", "other", 9, core::AckResult::Accepted, "", 0}, t0));
}

// A command whose write failed never left the station: shown as not sent with why, never
// waited for (no timeout turns it into "timed out"), and no answer can claim it.
TEST(CommandTracker, ACommandNotWrittenIsShownNotSentAndNeverWaitedFor) {
  CommandTracker tracker(milliseconds(1000));
  const core::SteadyTime t0{};
  tracker.onNotSent(cmd(1), "writing the command: DDS_RETCODE_TIMEOUT", t0);
  EXPECT_EQ(tracker.latest()->state, CommandState::NotSent);
  EXPECT_EQ(tracker.latestText(),
            "moving-forward: NOT SENT - writing the command: "
            "DDS_RETCODE_TIMEOUT");
  tracker.expire(t0 + milliseconds(5000));
  EXPECT_EQ(tracker.latest()->state, CommandState::NotSent);
  EXPECT_FALSE(tracker.onAck({"st#1", "st", 1, core::AckResult::Accepted, "", 0}, t0));
  EXPECT_EQ(tracker.latest()->state, CommandState::NotSent);
}

TEST(CommandTracker, TimesOutWithoutAnswer) {
  CommandTracker tracker(milliseconds(1000));
  const core::SteadyTime t0{};
  tracker.onSent(cmd(1), t0);
  tracker.onSent(cmd(2), t0 + milliseconds(600));
  tracker.expire(t0 + milliseconds(999));
  EXPECT_EQ(tracker.commands()[0].state, CommandState::Pending);
  tracker.expire(t0 + milliseconds(1000));
  EXPECT_EQ(tracker.commands()[0].state, CommandState::TimedOut);
  EXPECT_EQ(tracker.commands()[1].state, CommandState::Pending);
  // A late answer does not revive a timed-out command.
  EXPECT_FALSE(
      tracker.onAck({"st#1", "st", 1, core::AckResult::Accepted, "", 0}, t0 + milliseconds(1100)));
}

TEST(CommandTracker, KeepsABoundedHistory) {
  CommandTracker tracker(milliseconds(1000), 3);
  for (std::uint32_t i = 1; i <= 5; ++i) tracker.onSent(cmd(i), {});
  ASSERT_EQ(tracker.commands().size(), 3u);
  EXPECT_EQ(tracker.commands().front().command.seq, 3u);
}

TEST(PlantScene, RobotShapeFollowsThePose) {
  const core::PlantLayout layout = core::defaultPlantLayout();
  const RobotShape at_origin = robotShape(layout, {});
  EXPECT_NEAR(at_origin.footprint[1].x(), 0.5 * layout.robot_length_m, 1e-12);
  EXPECT_NEAR(at_origin.footprint[1].y(), -0.5 * layout.robot_width_m, 1e-12);
  const RobotShape turned = robotShape(layout, {10.0, -1.0, std::numbers::pi / 2.0});
  // Heading +y: the arrow's tip lies straight ahead in y.
  EXPECT_NEAR(turned.heading_tip.x(), 10.0, 1e-12);
  EXPECT_NEAR(turned.heading_tip.y(), -1.0 + 0.5 * layout.robot_length_m + 0.4, 1e-12);
  const PlantScene scene = buildPlantScene(layout);
  ASSERT_EQ(scene.strip.size(), 4u);
  EXPECT_DOUBLE_EQ(scene.strip[2].x(), layout.strip.max_x_m);
  EXPECT_DOUBLE_EQ(scene.fence[0].y(), layout.fence_y_m);
}

}  // namespace
}  // namespace apscr::widgets::model

namespace apscr::widgets::model {
namespace {

TEST(StreamAges, EveryStreamsAgeAndTheStaleOnesAreSaid) {
  using std::chrono::milliseconds;
  const core::SteadyTime now = core::fromNanoseconds(10'000'000'000);
  bool stale = true;
  const std::string fresh = streamAgesText(now,
                                           {{"pose", now - milliseconds(20), milliseconds(300)},
                                            {"fix", std::nullopt, milliseconds(500)}},
                                           &stale);
  EXPECT_EQ(fresh, "pose 0.02 s \u00b7 fix none yet");
  EXPECT_FALSE(stale);  // a stream that never came is not stale, it is missing
  const std::string old = streamAgesText(now,
                                         {{"pose", now - milliseconds(20), milliseconds(300)},
                                          {"state", now - milliseconds(1400), milliseconds(1000)}},
                                         &stale);
  EXPECT_EQ(old, "pose 0.02 s \u00b7 state STALE 1.40 s");
  EXPECT_TRUE(stale);
}

}  // namespace
}  // namespace apscr::widgets::model
