// The simulator panel's model: a request is pending until its answer, injected hazards count
// down, a rejection says why, and silence times out.
#include "apscr/widgets/model/sim_control.hpp"

#include <gtest/gtest.h>

namespace apscr::widgets::model {
namespace {

core::SteadyTime at(double s) {
  return core::SteadyTime{} +
         std::chrono::duration_cast<core::Duration>(std::chrono::duration<double>(s));
}

core::SimFaultRequest request(const std::string& id, const std::string& fault, double s) {
  core::SimFaultRequest r;
  r.command_id = id;
  r.sender = "station";
  r.fault = fault;
  r.duration_s = s;
  return r;
}

core::CommandAck ack(const std::string& id, core::AckResult result, const std::string& reason,
                     double robot_s = 0.0) {
  core::CommandAck a;
  a.robot_ns = static_cast<std::int64_t>(robot_s * 1e9);
  a.command_id = id;
  a.result = result;
  a.reason = reason;
  return a;
}

std::int64_t robot(double s) { return static_cast<std::int64_t>(s * 1e9); }

TEST(SimFaultTracker, AnAcceptedFaultCountsDownOnTheRobotsClockFromItsAnswerAndEnds) {
  SimFaultTracker t;
  EXPECT_NE(t.latestText().find("Inject"), std::string::npos);
  t.onSent(request("s#1", "flame-loss", 10.0), at(100.0));
  EXPECT_EQ(t.latestText(), "flame-loss for 10 s: sent, waiting for the simulator");
  EXPECT_TRUE(t.active(robot(0.0)).empty()) << "not running before the simulator says so";
  EXPECT_FALSE(t.onAck(ack("other#1", core::AckResult::Accepted, ""), at(100.2)));
  // The simulator answered at 50 s of plant time.
  EXPECT_TRUE(
      t.onAck(ack("s#1", core::AckResult::Accepted, "flame-loss for 10 s", 50.0), at(100.5)));
  EXPECT_FALSE(t.onAck(ack("s#1", core::AckResult::Rejected, "late"), at(100.6)))
      << "the first answer stands";
  EXPECT_EQ(t.latestText(), "flame-loss for 10 s: injected");
  // Plant time, not the station's: a simulator at 8x is 4 s on after half a second.
  auto a = t.active(robot(54.0));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].fault, "flame-loss");
  EXPECT_NEAR(a[0].remaining_s, 6.0, 1e-9);
  t.onSent(request("s#2", "obstacle", 2.0), at(105.0));
  EXPECT_TRUE(t.onAck(ack("s#2", core::AckResult::Accepted, "", 55.0), at(105.0)));
  a = t.active(robot(56.0));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].fault, "obstacle") << "the soonest over first";
  EXPECT_TRUE(t.active(robot(60.1)).empty());
}

TEST(SimFaultTracker, ARejectionSaysWhyAndSilenceTimesOut) {
  SimFaultTracker t(std::chrono::milliseconds(1000));
  t.onSent(request("s#1", "meteor", 5.0), at(1.0));
  EXPECT_TRUE(t.onAck(ack("s#1", core::AckResult::Rejected, "the simulator has no fault 'meteor'"),
                      at(1.1)));
  EXPECT_EQ(t.latestText(), "meteor for 5 s: rejected - the simulator has no fault 'meteor'");
  EXPECT_TRUE(t.active(robot(2.0)).empty());
  t.onSent(request("s#2", "tilt", 5.0), at(3.0));
  EXPECT_FALSE(t.expire(at(3.9)));
  EXPECT_TRUE(t.expire(at(4.1)));
  EXPECT_FALSE(t.expire(at(5.0))) << "once";
  EXPECT_EQ(t.requests().back().state, CommandState::TimedOut);
  EXPECT_NE(t.latestText().find("no answer within 1.0 s"), std::string::npos) << t.latestText();
  EXPECT_FALSE(t.onAck(ack("s#2", core::AckResult::Accepted, ""), at(6.0)));
}

TEST(SimFaultTracker, ARequestNotWrittenSaysSoAndIsNeverWaitedFor) {
  SimFaultTracker t(std::chrono::milliseconds(1000));
  t.onNotSent(request("s#1", "tilt", 5.0), "writing the simulator request: DDS_RETCODE_ERROR",
              at(1.0));
  EXPECT_EQ(t.latestText(),
            "tilt for 5 s: NOT SENT - writing the simulator request: DDS_RETCODE_ERROR");
  EXPECT_FALSE(t.expire(at(9.0)));
  EXPECT_EQ(t.requests().back().state, CommandState::NotSent);
  EXPECT_FALSE(t.onAck(ack("s#1", core::AckResult::Accepted, ""), at(9.5)));
  EXPECT_TRUE(t.active(robot(2.0)).empty());
}

}  // namespace
}  // namespace apscr::widgets::model
