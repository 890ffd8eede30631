// The robot and station ends of the link in one process, over real DDS on loopback.
#include "apscr/link/robot_link.hpp"
#include "apscr/link/station_link.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace apscr::link {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// Publishes from the robot side until the station has seen `done()` or the deadline passes.
template <typename F>
bool pumpUntil(RobotLink& robot, StationLink& station, F&& done,
               milliseconds timeout = milliseconds(10000)) {
  const auto deadline = Clock::now() + timeout;
  std::int64_t t = 0;
  while (Clock::now() < deadline) {
    core::Pose2WithCovariance pose;
    pose.pose = {1.0 + 0.01 * static_cast<double>(t), -0.55, 0.0};
    EXPECT_TRUE(robot.publishPose(pose, ++t).ok());
    EXPECT_TRUE(robot.publishHeartbeat(t).ok());
    if (done()) return true;
    (void)station.waitForUpdate(station.updateCount(), milliseconds(20));
  }
  return done();
}

TEST(Link, PosesAndHeartbeatsReachTheStation) {
  const LinkConfig config = test::isolatedLinkConfig("robot-under-test");
  RobotLink robot(config);
  LinkConfig sc = config;
  sc.identity = "station-under-test";
  StationLink station(sc);
  ASSERT_TRUE(pumpUntil(robot, station,
                        [&] { return station.latestPose() && station.lastRobotHeartbeat(); }));
  const auto pose = station.latestPose();
  EXPECT_NEAR(pose->pose.pose.y_m, -0.55, 1e-12);
  EXPECT_GT(pose->robot_ns, 0);
  EXPECT_EQ(station.lastRobotHeartbeat()->sender, "robot-under-test");
  EXPECT_GT(station.counters().poses, 0u);
}

TEST(Link, CommandIsAnsweredOnlyToItsSender) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig a = config;
  a.identity = "station-a";
  LinkConfig b = config;
  b.identity = "station-b";
  StationLink station_a(a);
  StationLink station_b(b);
  ASSERT_TRUE(pumpUntil(robot, station_a, [&] { return station_a.latestPose().has_value(); }));
  ASSERT_TRUE(pumpUntil(robot, station_b, [&] { return station_b.latestPose().has_value(); }));

  // Reliable volatile: resend until the robot's reader has matched the writer.
  std::vector<core::OperatorCommand> received;
  core::OperatorCommand sent;
  const auto deadline = Clock::now() + milliseconds(10000);
  while (received.empty() && Clock::now() < deadline) {
    sent = station_a.sendCommand(core::CommandKind::Pause);
    std::this_thread::sleep_for(milliseconds(20));
    received = robot.takeCommands();
  }
  ASSERT_FALSE(received.empty());
  const core::OperatorCommand& got = received.back();
  EXPECT_EQ(got.sender, "station-a");
  EXPECT_EQ(got.kind, core::CommandKind::Pause);
  EXPECT_EQ(got.command_id, "station-a#" + std::to_string(got.seq));
  EXPECT_GE(sent.seq, got.seq);

  ASSERT_TRUE(
      robot.sendAck({got.command_id, got.sender, got.seq, core::AckResult::Rejected, "because", 5})
          .ok());
  std::vector<core::CommandAck> acks;
  ASSERT_TRUE(pumpUntil(robot, station_a, [&] {
    auto more = station_a.takeAcks();
    acks.insert(acks.end(), more.begin(), more.end());
    return !acks.empty();
  }));
  EXPECT_EQ(acks[0].command_id, got.command_id);
  EXPECT_EQ(acks[0].result, core::AckResult::Rejected);
  EXPECT_EQ(acks[0].reason, "because");
  // Station B saw the same ack on the wire but it names A's command: B keeps nothing.
  (void)pumpUntil(
      robot, station_b, [] { return false; }, milliseconds(200));
  EXPECT_TRUE(station_b.takeAcks().empty());
}

TEST(Link, StationHeartbeatsReachTheRobot) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig sc = config;
  sc.identity = "station-hb";
  StationLink station(sc);
  std::vector<HeartbeatSample> seen;
  const auto deadline = Clock::now() + milliseconds(10000);
  while (seen.empty() && Clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(20));
    seen = robot.takeStationHeartbeats();
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen[0].sender, "station-hb");
}

TEST(Link, OtherPartitionIsNotSeen) {
  LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig other = config;
  other.partition += "-elsewhere";
  StationLink station(other);
  (void)pumpUntil(
      robot, station, [] { return false; }, milliseconds(600));
  EXPECT_FALSE(station.latestPose().has_value());
  EXPECT_FALSE(station.lastRobotHeartbeat().has_value());
}

TEST(LinkConfig, MissingDdsConfigFileIsNamed) {
  LinkConfig config = test::isolatedLinkConfig("robot");
  config.dds_config = "/nonexistent/cyclone.xml";
  try {
    RobotLink robot(config);
    FAIL() << "accepted";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cyclone.xml"), std::string::npos)
        << e.what();
  }
}

TEST(LinkConfig, DefaultIsTheProjectLoopbackFile) {
  LinkConfig config;
  if (std::getenv("CYCLONEDDS_URI") != nullptr) GTEST_SKIP() << "CYCLONEDDS_URI is set";
  const ResolvedDdsConfig r = resolveDdsConfig(config);
  EXPECT_EQ(r.source, "default");
  EXPECT_NE(r.value.find("resources/dds/loopback.xml"), std::string::npos) << r.value;
  config.domain_id = 231;
  EXPECT_THROW(RobotLink{config}, LinkError);
}

}  // namespace
}  // namespace apscr::link
