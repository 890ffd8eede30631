// The robot and station ends of the link in one process, over real DDS on loopback.
#include "apscr/link/link_monitor.hpp"
#include "apscr/link/robot_link.hpp"
#include "apscr/link/station_link.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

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

TEST(Link, AStationThatJoinsLaterStillGetsTheStaticConfiguration) {
  const LinkConfig config = test::isolatedLinkConfig("robot-static");
  RobotLink robot(config);
  core::StaticConfig sent;
  sent.robot = robot.identity();
  sent.layout.strip.max_x_m = 42.0;
  sent.landmark_map_file = "maps/bay2.yaml";
  sent.landmark_map_yaml = std::string(9000, 'y');
  sent.camera_file = "cameras/up.yml";
  sent.camera_yaml = "fx: 500\n";
  ASSERT_TRUE(robot.publishStaticConfig(sent).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Joins after it was written: durability (transient local) delivers it all the same.
  LinkConfig sc = config;
  sc.identity = "station-late";
  StationLink station(sc);
  ASSERT_TRUE(pumpUntil(robot, station, [&] { return station.staticConfig().has_value(); }));
  const core::StaticConfig got = *station.staticConfig();
  EXPECT_EQ(got.robot, "robot-static");
  EXPECT_EQ(got.layout.strip.max_x_m, 42.0);
  EXPECT_EQ(got.landmark_map_yaml, sent.landmark_map_yaml);
  EXPECT_EQ(got.camera_file, "cameras/up.yml");
  // Too long for the link: refused with the sizes, never cut.
  core::StaticConfig big = sent;
  big.landmark_map_yaml.assign(core::StaticConfig::kMaxTextBytes + 1, 'x');
  const core::Status refused = robot.publishStaticConfig(big);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("maps/bay2.yaml: 16384"), std::string::npos)
      << refused.message();
}

TEST(Link, TheEventLogReachesAStationThatJoinsLaterInOrder) {
  const LinkConfig config = test::isolatedLinkConfig("robot-events");
  RobotLink robot(config);
  ASSERT_TRUE(robot.publishEvent(core::RobotEventKind::Mode, "mode: idle -> autonomous", 10).ok());
  ASSERT_TRUE(robot.publishEvent(core::RobotEventKind::Fault, "fault: backfire", 20).ok());
  ASSERT_TRUE(
      robot.publishEvent(core::RobotEventKind::Command, "command: reset from s: accepted", 30)
          .ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  LinkConfig sc = config;
  sc.identity = "station-events";
  StationLink station(sc);
  std::vector<core::RobotEvent> got;
  ASSERT_TRUE(pumpUntil(robot, station, [&] {
    for (auto& e : station.takeEvents()) got.push_back(std::move(e));
    return got.size() >= 3;
  }));
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].seq, 1u);
  EXPECT_EQ(got[1].kind, core::RobotEventKind::Fault);
  EXPECT_EQ(got[1].text, "fault: backfire");
  EXPECT_EQ(got[2].seq, 3u);
  EXPECT_EQ(got[2].stamp_ns, 30);
  EXPECT_TRUE(station.takeEvents().empty());  // taken once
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
  // The robot names the sender by the link's origin, its participant's GUID prefix after the
  // name: a second participant claiming "station-a" would be another origin.
  EXPECT_EQ(got.sender, station_a.origin());
  EXPECT_EQ(got.sender.rfind("station-a@", 0), 0U) << got.sender;
  EXPECT_EQ(got.sender.size(), std::string("station-a@").size() + 24);
  EXPECT_NE(station_a.origin(), station_b.origin());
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

// The emergency stop goes on its own topic only when a robot reads it there: a reader that is
// no robot (this station's recorder, `apscr echo`) once made the station send it there beside a
// robot too old to read that topic, where nobody acted on it. Without a robot's reader the stop
// goes with the commands, which every robot reads.
TEST(Link, TheStopTakesItsOwnTopicOnlyWhenARobotReadsIt) {
  const LinkConfig config = test::isolatedLinkConfig("stop-station");
  StationLink station(config);
  LinkMonitor watch(config, {"apscr_emergency_stop", "apscr_command"});
  const auto watched = [&] {
    for (const TopicInfo& t : watch.topics()) {
      if (t.name == "apscr_emergency_stop" && t.publishers == 0) return false;
    }
    return true;
  };
  const auto deadline = Clock::now() + milliseconds(10000);
  while (!watched() && Clock::now() < deadline) {
    (void)watch.wait(20);
    watch.poll();
  }
  ASSERT_TRUE(watched()) << "the watcher never matched the station's stop writer";
  std::this_thread::sleep_for(milliseconds(200));  // the station's side of the match
  // Which topic each stop arrived on, as the watcher saw it.
  const auto arrivals = [&](std::chrono::milliseconds for_how_long) {
    std::vector<std::string> topics;
    const auto until = Clock::now() + for_how_long;
    while (Clock::now() < until) {
      (void)watch.wait(20);
      std::vector<std::string> json;
      watch.poll(&json);
      for (const std::string& j : json) {
        const auto parsed = nlohmann::json::parse(j);
        if (parsed.value("command", std::string()) == "emergency-stop") {
          topics.push_back(parsed.value("topic", std::string()));
        }
      }
    }
    return topics;
  };
  (void)station.sendCommand(core::CommandKind::EmergencyStop);
  EXPECT_EQ(arrivals(milliseconds(500)), std::vector<std::string>{"apscr_command"})
      << "with no robot on the link the stop goes with the commands";

  LinkConfig robot_config = config;
  robot_config.identity = "stop-robot";
  RobotLink robot(robot_config);
  // Once the station has matched the robot (its heartbeat writer, its stop reader), the stop
  // goes on its own topic.
  std::vector<std::string> seen;
  const auto robot_deadline = Clock::now() + milliseconds(10000);
  while (Clock::now() < robot_deadline) {
    (void)station.sendCommand(core::CommandKind::EmergencyStop);
    seen = arrivals(milliseconds(100));
    if (seen == std::vector<std::string>{"apscr_emergency_stop"}) break;
  }
  EXPECT_EQ(seen, std::vector<std::string>{"apscr_emergency_stop"});
  EXPECT_FALSE(robot.takeCommands().empty()) << "the robot got the stops";
}

// The link thread sleeps between its heartbeats once a command has woken it: it once kept
// its wake-up set (Cyclone refuses a null result pointer) and spun a core from the first
// command on. Spinning costs a whole second of CPU in a second; sleeping, a few milliseconds.
TEST(Link, TheStationsLinkThreadSleepsAgainAfterACommandWakesIt) {
  const LinkConfig config = test::isolatedLinkConfig("idle-station");
  StationLink station(config);
  (void)station.sendCommand(core::CommandKind::Pause);
  (void)station.sendCommand(core::CommandKind::Resume);
  core::SimFaultRequest r = station.injectSimFault("flame-loss", 1.0);
  EXPECT_FALSE(r.command_id.empty());
  station.setTeleop({});
  std::this_thread::sleep_for(milliseconds(200));
  timespec a{};
  timespec b{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &a);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(milliseconds(1000));
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &b);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu =
      static_cast<double>(b.tv_sec - a.tv_sec) + 1e-9 * static_cast<double>(b.tv_nsec - a.tv_nsec);
  EXPECT_LT(cpu, 0.3 * wall) << "the process used " << cpu << " s of CPU in " << wall << " s";
}

// Commands are written by the thread that sends them; sent from several threads at once they
// still go out in the order of their numbers (the robot drops a number lower than one it has
// seen, so a command overtaken by a later one would be lost).
TEST(Link, CommandsSentFromSeveralThreadsAtOnceGoOutInTheOrderOfTheirNumbers) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig sc = config;
  sc.identity = "station-threads";
  StationLink station(sc);
  const auto deadline = Clock::now() + milliseconds(10000);
  while (robot.takeCommands().empty() && Clock::now() < deadline) {
    (void)station.sendCommand(core::CommandKind::Pause);
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_TRUE(station.commandsMatched());
  constexpr int kThreads = 4;
  constexpr int kEach = 200;
  std::vector<std::thread> senders;
  std::atomic<int> sent{0};
  std::atomic<std::uint32_t> newest{0};
  for (int t = 0; t < kThreads; ++t) {
    senders.emplace_back([&] {
      for (int i = 0; i < kEach; ++i) {
        const std::uint32_t seq = station.sendCommand(core::CommandKind::Resume).seq;
        std::uint32_t was = newest.load();
        while (seq > was && !newest.compare_exchange_weak(was, seq)) {
        }
        ++sent;
      }
    });
  }
  std::vector<std::uint32_t> seqs;
  const auto until = Clock::now() + milliseconds(10000);
  while (Clock::now() < until) {
    for (const core::OperatorCommand& c : robot.takeCommands()) {
      if (c.kind == core::CommandKind::Resume) seqs.push_back(c.seq);
    }
    if (sent.load() == kThreads * kEach && !seqs.empty() && seqs.back() == newest.load()) {
      break;
    }
    std::this_thread::sleep_for(milliseconds(1));
  }
  for (auto& s : senders) s.join();
  ASSERT_FALSE(seqs.empty());
  for (std::size_t i = 1; i < seqs.size(); ++i) {
    ASSERT_LT(seqs[i - 1], seqs[i]) << "command " << i << " of " << seqs.size();
  }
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
  // Named by the writer's participant, as commands are, never by the sample's own field: a
  // second participant under the very same name has an origin of its own.
  EXPECT_EQ(seen[0].sender, station.origin());
  EXPECT_EQ(seen[0].sender.rfind("station-hb@", 0), 0U) << seen[0].sender;
  StationLink twin(sc);
  ASSERT_NE(twin.origin(), station.origin());
  std::set<std::string> origins;
  const auto until = Clock::now() + milliseconds(10000);
  while (origins.size() < 2 && Clock::now() < until) {
    std::this_thread::sleep_for(milliseconds(20));
    for (const HeartbeatSample& hb : robot.takeStationHeartbeats()) origins.insert(hb.sender);
  }
  EXPECT_EQ(origins, (std::set<std::string>{station.origin(), twin.origin()}));
}

TEST(Link, TeleopGoesOutAt20HzWhileTheDeadmanIsHeldAndEndsWithAnExplicitStop) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig sc = config;
  sc.identity = "station-teleop";
  StationLink station(sc);
  // Nothing goes out before the deadman is held.
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_TRUE(robot.takeTeleop().empty());
  test::HeldTeleop hold(station, {true, 0.2, -0.05, 0.01});
  std::vector<core::TeleopCommand> seen;
  const auto deadline = Clock::now() + milliseconds(10000);
  while (seen.empty() && Clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
    seen = robot.takeTeleop();
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().sender, station.origin());
  EXPECT_TRUE(seen.back().deadman);
  EXPECT_DOUBLE_EQ(seen.back().drive_mps, 0.2);
  EXPECT_DOUBLE_EQ(seen.back().boom_mps, -0.05);
  // Held for a second: about 20 samples, each numbered above the last.
  std::vector<core::TeleopCommand> held;
  const auto second = Clock::now() + milliseconds(1000);
  while (Clock::now() < second) {
    std::this_thread::sleep_for(milliseconds(5));
    for (auto& t : robot.takeTeleop()) held.push_back(std::move(t));
  }
  EXPECT_GE(held.size(), 14U);  // 20 Hz, with slack for a loaded machine
  EXPECT_LE(held.size(), 22U);
  for (std::size_t i = 1; i < held.size(); ++i) EXPECT_GT(held[i].seq, held[i - 1].seq);
  // Let go: one explicit stop arrives, then silence.
  hold.release();
  std::vector<core::TeleopCommand> after;
  const auto end = Clock::now() + milliseconds(500);
  while (Clock::now() < end) {
    std::this_thread::sleep_for(milliseconds(5));
    for (auto& t : robot.takeTeleop()) after.push_back(std::move(t));
  }
  ASSERT_FALSE(after.empty());
  EXPECT_FALSE(after.back().deadman);
  EXPECT_EQ(after.back().drive_mps, 0.0);
  EXPECT_LE(after.size(), 2U);  // at most one drive sample in flight, then the stop
  EXPECT_GE(robot.counters().teleop, held.size());
}

// The deadman end to end: a held input that nobody sets again (a frozen window, a stuck
// gamepad poll) is let go by the link thread after StationLink::kTeleopInputFresh, with one
// explicit stop, though the link thread itself runs on.
TEST(Link, AHeldTeleopInputThatIsNotSaidAgainIsLetGoWithAnExplicitStop) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig sc = config;
  sc.identity = "station-frozen";
  StationLink station(sc);
  // Wait for the match, with a held input said again and again.
  std::vector<core::TeleopCommand> seen;
  {
    test::HeldTeleop hold(station, {true, 0.2, 0.0, 0.0});
    const auto deadline = Clock::now() + milliseconds(10000);
    while (seen.empty() && Clock::now() < deadline) {
      std::this_thread::sleep_for(milliseconds(10));
      seen = robot.takeTeleop();
    }
    ASSERT_FALSE(seen.empty());
    hold.freeze();  // the window stops: no release, no more calls
    const auto frozen_at = Clock::now();
    std::vector<core::TeleopCommand> after;
    std::optional<Clock::duration> stop_after;
    while (Clock::now() < frozen_at + milliseconds(1000)) {
      std::this_thread::sleep_for(milliseconds(2));
      for (auto& t : robot.takeTeleop()) {
        if (!t.deadman && !stop_after) stop_after = Clock::now() - frozen_at;
        after.push_back(std::move(t));
      }
    }
    ASSERT_TRUE(stop_after.has_value()) << "no explicit stop after the input went stale";
    EXPECT_LE(*stop_after, StationLink::kTeleopInputFresh + milliseconds(60));
    ASSERT_FALSE(after.empty());
    EXPECT_FALSE(after.back().deadman) << "samples went on after the stop";
    // Before the stop, at most the samples of the freshness window (20 Hz).
    EXPECT_LE(after.size(), 1U + StationLink::kTeleopInputFresh / milliseconds(50) + 1U);
    EXPECT_EQ(station.counters().teleop_stale, 1U);
    EXPECT_TRUE(station.teleop().deadman) << "the input itself is as the window left it";
    // The window thaws and says the held input again: nothing goes out until it lets go.
    station.setTeleop({true, 0.2, 0.0, 0.0});
    std::this_thread::sleep_for(milliseconds(100));
    station.setTeleop({true, 0.2, 0.0, 0.0});
    std::this_thread::sleep_for(milliseconds(100));
    EXPECT_TRUE(robot.takeTeleop().empty()) << "a stale hold came back without a release";
    station.setTeleop({});
    test::HeldTeleop again(station, {true, 0.1, 0.0, 0.0});
    std::vector<core::TeleopCommand> resumed;
    const auto until = Clock::now() + milliseconds(2000);
    while (resumed.empty() && Clock::now() < until) {
      std::this_thread::sleep_for(milliseconds(5));
      for (auto& t : robot.takeTeleop()) {
        if (t.deadman) resumed.push_back(std::move(t));
      }
    }
    EXPECT_FALSE(resumed.empty()) << "released and held again, it drives again";
  }
}

// Waits up to 10 s until every station's command path is matched with the robot.
bool commandsMatched(std::initializer_list<const StationLink*> stations) {
  const auto all = [&] {
    return std::all_of(stations.begin(), stations.end(),
                       [](const StationLink* s) { return s->commandsMatched(); });
  };
  const auto deadline = Clock::now() + milliseconds(10000);
  while (!all() && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(10));
  return all();
}

// One sender's flood cannot push another's command out of the robot's queue: an emergency stop
// sent first, then 200 commands of a flooder while the robot's loop is busy, and the stop is
// still there when the robot takes its commands (a keep-last-32 queue lost it).
TEST(Link, AFloodOfCommandsFromOneSenderDoesNotDisplaceAnothersEmergencyStop) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig v = config;
  v.identity = "station-victim";
  LinkConfig f = config;
  f.identity = "station-flooder";
  StationLink victim(v);
  StationLink flooder(f);
  ASSERT_TRUE(commandsMatched({&victim, &flooder}));
  const core::OperatorCommand stop = victim.sendCommand(core::CommandKind::EmergencyStop);
  std::this_thread::sleep_for(milliseconds(20));  // on the robot's side, not yet taken
  for (int i = 0; i < 200; ++i) (void)flooder.sendCommand(core::CommandKind::Pause);
  std::this_thread::sleep_for(milliseconds(300));  // the robot's loop was busy
  std::vector<core::OperatorCommand> taken;
  const auto until = Clock::now() + milliseconds(3000);
  bool found = false;
  while (!found && Clock::now() < until) {
    for (auto& c : robot.takeCommands()) {
      if (c.command_id == stop.command_id) found = true;
      taken.push_back(std::move(c));
    }
    if (!found) (void)robot.waitForCommands(milliseconds(20));
  }
  EXPECT_TRUE(found) << "the emergency stop was pushed out by the flood (" << taken.size()
                     << " commands taken)";
  EXPECT_EQ(taken.front().command_id, stop.command_id) << "taken in arrival order";
  EXPECT_EQ(taken.front().sender, victim.origin());
  EXPECT_EQ(taken.size(), 201U);
}

// The flood beyond the robot's queue (256): the flooder's writes wait on the robot's reader,
// and a station's emergency stop sent in the middle of it still arrives, soon after the robot
// takes again, before the flooder's backlog is through.
TEST(Link, AnEmergencyStopInsideAFloodBeyondTheQueueArrivesBeforeTheFloodsBacklog) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig v = config;
  v.identity = "station-victim";
  LinkConfig f = config;
  f.identity = "station-flooder";
  StationLink victim(v);
  StationLink flooder(f);
  ASSERT_TRUE(commandsMatched({&victim, &flooder}));
  std::atomic<int> flooded{0};
  std::atomic<bool> stop_flood{false};
  std::thread flood([&] {
    for (int i = 0; i < 2000 && !stop_flood; ++i) {
      (void)flooder.sendCommand(core::CommandKind::Pause);
      ++flooded;
    }
  });
  // The robot's queue is full of the flood before the stop is sent.
  const auto deadline = Clock::now() + milliseconds(10000);
  while (flooded < 300 && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(1));
  std::this_thread::sleep_for(milliseconds(100));
  const core::OperatorCommand stop = victim.sendCommand(core::CommandKind::EmergencyStop);
  std::this_thread::sleep_for(milliseconds(300));  // the robot's loop was busy
  const auto drain_start = Clock::now();
  std::size_t before = 0;
  bool found = false;
  while (!found && Clock::now() < drain_start + milliseconds(5000)) {
    for (auto& c : robot.takeCommands()) {
      if (c.command_id == stop.command_id) {
        found = true;
        EXPECT_EQ(c.sender, victim.origin());
        break;
      }
      ++before;
    }
    if (!found) (void)robot.waitForCommands(milliseconds(20));
  }
  const auto took = Clock::now() - drain_start;
  stop_flood = true;
  flood.join();
  ASSERT_TRUE(found) << "the emergency stop never arrived (" << before << " of the flood taken, "
                     << flooded << " sent)";
  EXPECT_LT(took, milliseconds(500)) << before << " of the flood taken before it";
  std::printf("e-stop taken %lld ms after the robot took again, behind %zu of %d flooded\n",
              static_cast<long long>(std::chrono::duration_cast<milliseconds>(took).count()),
              before, flooded.load());
}

// A reset and a resume sent just before an emergency stop and taken with it in one batch come
// in the order they were written: the stop's topic of its own must not put the stop first,
// where the reset and resume after it would undo it.
TEST(Link, AStopTakenWithCommandsSentBeforeItComesAfterThem) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  LinkConfig s = config;
  s.identity = "station-order";
  StationLink station(s);
  ASSERT_TRUE(commandsMatched({&station}));
  std::this_thread::sleep_for(milliseconds(200));  // both of the robot's readers matched too
  (void)station.sendCommand(core::CommandKind::Reset);
  std::this_thread::sleep_for(milliseconds(2));
  (void)station.sendCommand(core::CommandKind::Resume);
  std::this_thread::sleep_for(milliseconds(2));
  (void)station.sendCommand(core::CommandKind::EmergencyStop);
  std::this_thread::sleep_for(milliseconds(300));  // the robot's loop was busy: one batch
  std::vector<core::CommandKind> kinds;
  const auto until = Clock::now() + milliseconds(3000);
  while (kinds.size() < 3 && Clock::now() < until) {
    for (const auto& c : robot.takeCommands()) kinds.push_back(c.kind);
    if (kinds.size() < 3) (void)robot.waitForCommands(milliseconds(20));
  }
  ASSERT_EQ(kinds.size(), 3u);
  EXPECT_EQ(kinds[0], core::CommandKind::Reset);
  EXPECT_EQ(kinds[1], core::CommandKind::Resume);
  EXPECT_EQ(kinds[2], core::CommandKind::EmergencyStop) << "the stop ran before what came first";
}

TEST(Link, PingIsAnsweredByTheRobotsLinkLayerWithoutItsLoop) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);  // nobody calls it: the answer comes from DDS's thread
  LinkConfig a = config;
  a.identity = "station-ping-a";
  LinkConfig b = config;
  b.identity = "station-ping-b";
  StationLink station_a(a);
  StationLink station_b(b);
  // Until discovery has matched, pings are lost (answered nullopt), never hang.
  std::optional<std::chrono::nanoseconds> rtt;
  const auto deadline = Clock::now() + milliseconds(10000);
  while (!rtt && Clock::now() < deadline) rtt = station_a.ping(milliseconds(100));
  ASSERT_TRUE(rtt.has_value());
  EXPECT_GT(rtt->count(), 0);
  EXPECT_LT(*rtt, milliseconds(100));
  // Both stations ping at once; each takes only the answers to its own pings.
  int answered_b = 0;
  std::thread other([&] {
    for (int i = 0; i < 50; ++i) answered_b += station_b.ping(milliseconds(500)).has_value();
  });
  int answered_a = 0;
  for (int i = 0; i < 50; ++i) answered_a += station_a.ping(milliseconds(500)).has_value();
  other.join();
  // Two stations share the robot's pong writer (reliable, keep last 1): under a sanitizer's
  // load one answer can be replaced by the other station's before it is delivered, a lost ping.
  EXPECT_GE(answered_a, 45);
  EXPECT_GE(answered_b, 40);  // b's first pings may precede its discovery
  EXPECT_GE(robot.counters().pings, 90U);
}

// Link supervision by DDS: a station whose beats stop without it leaving (here: frozen with
// SIGSTOP) trips the heartbeat deadline, then its lease runs out; it comes back when thawed.
TEST(Link, AFrozenStationTripsTheDeadlineThenItsLeaseAndComesBack) {
  const LinkConfig config = test::isolatedLinkConfig("robot");
  RobotLink robot(config);
  std::vector<std::string> args{"ping", "--count", "0", "--interval", "0.5"};
  for (auto& a : test::linkArgs(config)) args.push_back(a);
  test::ChildProcess station(APSCR_CLI_EXE, args);
  const auto waitFor = [&](auto&& pred, milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      (void)robot.takeStationHeartbeats();
      if (pred(robot.supervision())) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return false;
  };
  ASSERT_TRUE(
      waitFor([](const LinkSupervision& s) { return s.stations_alive == 1; }, milliseconds(10000)));
  std::this_thread::sleep_for(milliseconds(500));
  const LinkSupervision before = robot.supervision();
  EXPECT_EQ(before.deadlines_missed, 0U) << "a live station's 20 Hz beats missed the deadline";
  ASSERT_EQ(::kill(station.pid(), SIGSTOP), 0);
  const auto frozen_at = Clock::now();
  EXPECT_TRUE(waitFor([&](const LinkSupervision& s) { return s.deadlines_missed > 0; },
                      milliseconds(3000)));
  const auto deadline_after = Clock::now() - frozen_at;
  EXPECT_TRUE(
      waitFor([&](const LinkSupervision& s) { return s.stations_alive == 0; }, milliseconds(3000)));
  const auto lease_after = Clock::now() - frozen_at;
  EXPECT_GT(robot.supervision().liveliness_lost, 0U);
  EXPECT_LT(deadline_after, lease_after);  // the deadline is the shorter of the two
  ASSERT_EQ(::kill(station.pid(), SIGCONT), 0);
  EXPECT_TRUE(
      waitFor([](const LinkSupervision& s) { return s.stations_alive == 1; }, milliseconds(5000)));
  std::printf("frozen station: deadline missed after %.0f ms, lease lost after %.0f ms\n",
              std::chrono::duration<double, std::milli>(deadline_after).count(),
              std::chrono::duration<double, std::milli>(lease_after).count());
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
