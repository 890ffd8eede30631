// apscr-onboard --sim as a real process; this test is the station, in another process,
// over loopback DDS.
#include "apscr/core/plant_layout.hpp"
#include "apscr/link/station_link.hpp"
#include "apscr/localization/camera_model.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

namespace apscr {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

class OnboardProcess : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& extra) {
    config_ = test::isolatedLinkConfig("test-station");
    auto args = test::linkArgs(config_);
    args.insert(args.begin(), "--sim");
    args.insert(args.end(), extra.begin(), extra.end());
    onboard_ = std::make_unique<test::ChildProcess>(APSCR_ONBOARD_EXE, args);
    station_ = std::make_unique<link::StationLink>(config_);
    // Discovery: bounded wait for the first pose.
    const auto deadline = Clock::now() + milliseconds(15000);
    while (!station_->latestPose() && Clock::now() < deadline) {
      (void)station_->waitForUpdate(station_->updateCount(), milliseconds(100));
    }
    ASSERT_TRUE(station_->latestPose().has_value()) << "no pose from apscr-onboard within 15 s";
  }

  // Sends a command and waits for its acknowledgement; returns it with the round-trip time.
  std::optional<std::pair<core::CommandAck, Clock::duration>> roundTrip(core::CommandKind kind,
                                                                        milliseconds timeout) {
    (void)station_->takeAcks();
    const auto sent_at = Clock::now();
    const core::OperatorCommand sent = station_->sendCommand(kind);
    const auto deadline = sent_at + timeout;
    while (Clock::now() < deadline) {
      for (const auto& ack : station_->takeAcks()) {
        if (ack.command_id == sent.command_id) return std::make_pair(ack, Clock::now() - sent_at);
      }
      (void)station_->waitForUpdate(station_->updateCount(), milliseconds(5));
    }
    return std::nullopt;
  }

  // Sends `kind` again until it is accepted or 5 s pass (the robot refuses commands until it
  // has heard the station's heartbeat); the last answer, nullopt when none came.
  std::optional<core::CommandAck> sendUntilAccepted(core::CommandKind kind) {
    std::optional<std::pair<core::CommandAck, Clock::duration>> answer;
    const auto deadline = Clock::now() + milliseconds(5000);
    do {
      answer = roundTrip(kind, milliseconds(2000));
    } while (Clock::now() < deadline &&
             (!answer || answer->first.result != core::AckResult::Accepted));
    if (!answer) return std::nullopt;
    return answer->first;
  }

  // Bounded wait until the robot's published state satisfies `pred`.
  std::optional<core::RobotStatus> waitForState(
      const std::function<bool(const core::RobotStatus&)>& pred, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (auto st = station_->latestState(); st && pred(st->value)) return st->value;
      (void)station_->waitForUpdate(station_->updateCount(), milliseconds(20));
    }
    return std::nullopt;
  }

  // Starts the procedure; the robot drives on to the first cutting position by itself (the
  // source's MovingNextCuttingPosition needs no one's word).
  void startAndDriveToTheFirstCut() {
    const auto start = sendUntilAccepted(core::CommandKind::AutonomousMode);
    ASSERT_TRUE(start.has_value());
    ASSERT_EQ(start->result, core::AckResult::Accepted) << start->reason;
    ASSERT_TRUE(waitForState(
        [](const core::RobotStatus& st) {
          return st.behavior == core::BehaviorId::MovingNextCuttingPosition && st.step_index == 1 &&
                 st.awaiting == core::Awaiting::Nothing;
        },
        milliseconds(15000)))
        << "the robot never drove to its first cut; it says: "
        << (station_->latestState()
                ? std::string(core::procedureStatusName(station_->latestState()->value.status)) +
                      " " +
                      std::string(station_->latestState()->value.behavior
                                      ? core::behaviorName(*station_->latestState()->value.behavior)
                                      : "") +
                      " " + station_->latestState()->value.step + " " +
                      station_->latestState()->value.note +
                      (station_->latestState()->value.faults.empty()
                           ? std::string()
                           : " fault: " + station_->latestState()->value.faults[0].detail)
                : std::string("no state"));
  }

  link::LinkConfig config_;
  std::unique_ptr<test::ChildProcess> onboard_;
  std::unique_ptr<link::StationLink> station_;
};

TEST_F(OnboardProcess, PublishesPosesAtFiftyHertzAlongTheFence) {
  // No camera: the rate of the pose stream alone (sanitizer builds render slowly).
  start({"--speed-mps", "0.5", "--time-scale", "4", "--camera-every", "0"});
  startAndDriveToTheFirstCut();
  (void)station_->takePoses();
  (void)station_->takePoses();
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(milliseconds(2000));
  const auto poses = station_->takePoses();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double rate_hz = static_cast<double>(poses.size()) / elapsed_s;
  EXPECT_GT(rate_hz, 40.0);
  EXPECT_LT(rate_hz, 60.0);
  ASSERT_GE(poses.size(), 2u);
  // The robot drives along the fence: x grows, y stays on the lane, robot stamps increase.
  EXPECT_GT(poses.back().pose.pose.x_m, poses.front().pose.pose.x_m + 0.3);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    EXPECT_GT(poses[i].robot_ns, poses[i - 1].robot_ns);
    EXPECT_NEAR(poses[i].pose.pose.y_m, poses.front().pose.pose.y_m, 0.01);  // on the fence
  }
  EXPECT_TRUE(onboard_->running());
}

TEST_F(OnboardProcess, CommandIsAcknowledgedWithin100ms) {
  start({"--speed-mps", "0.5"});
  // Warm up the reliable command path (matching can lag the first pose).
  ASSERT_TRUE(roundTrip(core::CommandKind::Resume, milliseconds(5000)).has_value());
  std::vector<double> ms;
  for (int i = 0; i < 20; ++i) {
    const auto r = roundTrip(core::CommandKind::MovingForward, milliseconds(1000));
    ASSERT_TRUE(r.has_value()) << "command " << i << " not acknowledged";
    // Before the procedure starts, Moving Forward does not apply: rejected with the reason.
    EXPECT_EQ(r->first.result, core::AckResult::Rejected);
    EXPECT_NE(r->first.reason.find("only after preheat"), std::string::npos) << r->first.reason;
    ms.push_back(std::chrono::duration<double, std::milli>(r->second).count());
  }
  std::sort(ms.begin(), ms.end());
  EXPECT_LT(ms.back(), 100.0) << "slowest acknowledgement " << ms.back() << " ms";
}

TEST_F(OnboardProcess, RunsTheProcedureOnCommandAndPublishesItsState) {
  start({"--speed-mps", "0.5", "--time-scale", "4"});
  // Once the robot hears the station, it offers the start.
  const auto idle = waitForState(
      [](const core::RobotStatus& st) {
        return st.command_blockers[static_cast<int>(core::CommandKind::AutonomousMode)].empty();
      },
      milliseconds(5000));
  ASSERT_TRUE(idle.has_value()) << "no robot state";
  EXPECT_EQ(idle->mode, core::Mode::Idle);
  EXPECT_EQ(idle->status, core::ProcedureStatus::NotStarted);
  EXPECT_TRUE(idle->command_blockers[static_cast<int>(core::CommandKind::AutonomousMode)].empty());
  EXPECT_FALSE(idle->command_blockers[static_cast<int>(core::CommandKind::MovingForward)].empty());
  const double x0 = station_->latestPose()->pose.pose.x_m;
  startAndDriveToTheFirstCut();
  const auto driving = waitForState(
      [](const core::RobotStatus& st) {
        return st.behavior == core::BehaviorId::MovingNextCuttingPosition && st.step_index == 1;
      },
      milliseconds(3000));
  ASSERT_TRUE(driving.has_value());
  EXPECT_GT(driving->thickness_m, 0.09);  // measured before the first move
  EXPECT_EQ(driving->cuts, 3);            // 70.7 t of steel, a 20 t crane: four pieces
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_GT(station_->latestPose()->pose.pose.x_m, x0 + 0.1);
  // A late-joining station gets the current state at once (transient-local).
  link::LinkConfig late_config = config_;
  late_config.identity = "late-station";
  link::StationLink late(late_config);
  const auto deadline = Clock::now() + milliseconds(5000);
  while (!late.latestState() && Clock::now() < deadline) {
    (void)late.waitForUpdate(late.updateCount(), milliseconds(50));
  }
  ASSERT_TRUE(late.latestState().has_value());
  EXPECT_EQ(late.latestState()->value.mode, core::Mode::Autonomous);
}

// The emergency stop is answered as it arrives (not at the next loop iteration) and latches.
TEST_F(OnboardProcess, EmergencyStopLatchesAtOnceAndOnlyAResetClearsIt) {
  start({"--speed-mps", "0.5", "--camera-every", "0", "--forward-camera-every", "0"});
  startAndDriveToTheFirstCut();
  ASSERT_TRUE(
      waitForState([](const auto& st) { return st.drive_command_mps > 0.05; }, milliseconds(5000)));
  const auto stop = roundTrip(core::CommandKind::EmergencyStop, milliseconds(2000));
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->first.result, core::AckResult::Accepted) << stop->first.reason;
  EXPECT_NE(stop->first.reason.find("latched"), std::string::npos) << stop->first.reason;
  const auto stopped = waitForState(
      [](const auto& st) {
        return !st.faults.empty() && st.faults[0].cause == core::FaultCause::EmergencyStop &&
               st.drive_command_mps == 0.0;
      },
      milliseconds(2000));
  ASSERT_TRUE(stopped.has_value());
  EXPECT_EQ(stopped->status, core::ProcedureStatus::Halted);
  std::this_thread::sleep_for(milliseconds(500));  // nothing restarts by itself
  EXPECT_EQ(station_->latestState()->value.drive_command_mps, 0.0);
  EXPECT_FALSE(station_->latestState()->value.faults.empty());
  const auto reset = roundTrip(core::CommandKind::Reset, milliseconds(2000));
  ASSERT_TRUE(reset.has_value());
  EXPECT_EQ(reset->first.result, core::AckResult::Accepted) << reset->first.reason;
  EXPECT_TRUE(waitForState([](const auto& st) { return st.faults.empty(); }, milliseconds(2000)));
}

// A second participant that claims the control holder's identity (the sample's sender field)
// is another origin to the robot: its teleoperation is ignored, it cannot release the holder's
// control, and the holder's own commands still count.
TEST_F(OnboardProcess, AForgerClaimingTheHoldersIdentityCommandsNothingAsIt) {
  start({"--camera-every", "0", "--forward-camera-every", "0"});
  const auto manual = sendUntilAccepted(core::CommandKind::ManualMode);
  ASSERT_TRUE(manual.has_value());
  ASSERT_EQ(manual->result, core::AckResult::Accepted) << manual->reason;
  const std::string holder = station_->origin();
  ASSERT_TRUE(waitForState([&](const auto& st) { return st.control_holder == holder; },
                           milliseconds(3000)));

  link::LinkConfig forger_config = config_;  // the very same identity string
  link::StationLink forger(forger_config);
  ASSERT_EQ(forger.identity(), station_->identity());
  ASSERT_NE(forger.origin(), holder);
  const std::uint32_t ignored_before = station_->latestState()->value.teleop_ignored;
  test::HeldTeleop forger_held(forger, {true, 0.3, 0.0, 0.0});
  ASSERT_TRUE(waitForState([&](const auto& st) { return st.teleop_ignored > ignored_before + 5; },
                           milliseconds(5000)))
      << "the forger's teleoperation never reached the robot";
  const core::RobotStatus during = station_->latestState()->value;
  EXPECT_FALSE(during.deadman_held);
  EXPECT_EQ(during.drive_command_mps, 0.0);
  EXPECT_EQ(during.control_holder, holder);
  forger_held.release();

  // The forger's release-control is its own, refused, and answered to the forger only.
  (void)station_->takeAcks();
  std::optional<core::CommandAck> refused;
  const auto until = Clock::now() + milliseconds(5000);
  while (!refused && Clock::now() < until) {
    if (!forger.commandsMatched()) {
      std::this_thread::sleep_for(milliseconds(20));
      continue;
    }
    const core::OperatorCommand sent = forger.sendCommand(core::CommandKind::ReleaseControl);
    const auto wait = Clock::now() + milliseconds(1000);
    while (!refused && Clock::now() < wait) {
      for (const auto& ack : forger.takeAcks()) {
        if (ack.command_id == sent.command_id) refused = ack;
      }
      (void)forger.waitForUpdate(forger.updateCount(), milliseconds(10));
    }
  }
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->result, core::AckResult::Rejected);
  EXPECT_EQ(refused->sender, forger.origin());
  EXPECT_NE(refused->reason.find("which holds control, may release it"), std::string::npos)
      << refused->reason;
  for (const auto& ack : station_->takeAcks()) {
    EXPECT_NE(ack.command_id, refused->command_id) << "the holder was answered the forger's";
  }
  EXPECT_EQ(station_->latestState()->value.control_holder, holder);
  const auto release = roundTrip(core::CommandKind::ReleaseControl, milliseconds(2000));
  ASSERT_TRUE(release.has_value());
  EXPECT_EQ(release->first.result, core::AckResult::Accepted) << release->first.reason;
  EXPECT_TRUE(
      waitForState([](const auto& st) { return st.control_holder.empty(); }, milliseconds(2000)));
}

// A station restarted with the same identity (a container, a boot-time service: the same host
// name and process id) numbers its commands from 1 again. It is another origin on the link,
// so its commands are answered and executed, never taken for replays of the old one's.
TEST_F(OnboardProcess, AStationRestartedWithTheSameIdentityIsAnsweredNotTakenForAReplay) {
  start({"--camera-every", "0", "--forward-camera-every", "0"});
  ASSERT_EQ(sendUntilAccepted(core::CommandKind::ManualMode)->result, core::AckResult::Accepted);
  for (int i = 0; i < 3; ++i) {
    const auto take = roundTrip(core::CommandKind::ReleaseControl, milliseconds(2000));
    ASSERT_TRUE(take.has_value());
    ASSERT_EQ(take->first.result, core::AckResult::Accepted) << take->first.reason;
    const auto again = roundTrip(core::CommandKind::TakeControl, milliseconds(2000));
    ASSERT_TRUE(again.has_value());
    ASSERT_EQ(again->first.result, core::AckResult::Accepted) << again->first.reason;
  }
  const std::string old_origin = station_->origin();
  const std::string identity = station_->identity();
  station_.reset();  // the station's process ends
  station_ = std::make_unique<link::StationLink>(config_);
  ASSERT_EQ(station_->identity(), identity);
  ASSERT_NE(station_->origin(), old_origin);
  // Its first command, numbered 1 like the old one's first: taken and answered as new.
  const auto taken = sendUntilAccepted(core::CommandKind::TakeControl);
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(taken->result, core::AckResult::Accepted) << taken->reason;
  EXPECT_FALSE(taken->duplicate) << taken->reason;
  EXPECT_EQ(taken->sender, station_->origin());
  EXPECT_TRUE(waitForState([&](const auto& st) { return st.control_holder == station_->origin(); },
                           milliseconds(3000)));
}

// Teleoperation between processes: the station that switched to manual mode drives while it
// holds the deadman; letting go, going silent, or the link going away each stop the drive.
TEST_F(OnboardProcess, TeleopDrivesOnlyWhileTheDeadmanIsHeldAndEveryWayOfLettingGoStopsIt) {
  start({"--camera-every", "0", "--forward-camera-every", "0"});
  link::LinkConfig observer_config = config_;
  observer_config.identity = "observer-station";
  auto observer = std::make_unique<link::StationLink>(observer_config);
  const auto manual = sendUntilAccepted(core::CommandKind::ManualMode);
  ASSERT_TRUE(manual.has_value());
  ASSERT_EQ(manual->result, core::AckResult::Accepted) << manual->reason;
  const std::string me = station_->origin();
  ASSERT_TRUE(
      waitForState([&](const auto& st) { return st.control_holder == me; }, milliseconds(3000)));
  std::optional<test::HeldTeleop<link::StationLink>> held;  // the window saying it, 30 Hz
  const auto drive = [&](double mps) {
    held.reset();
    held.emplace(*station_, link::TeleopInput{true, mps, 0.0, 0.0});
    return waitForState(
        [](const auto& st) { return st.deadman_held && st.drive_command_mps > 0.05; },
        milliseconds(5000));
  };
  const auto stoppedWithin = [&](link::StationLink& watcher, milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      if (auto st = watcher.latestState();
          st && st->value.drive_command_mps == 0.0 && !st->value.deadman_held) {
        return true;
      }
      (void)watcher.waitForUpdate(watcher.updateCount(), milliseconds(5));
    }
    return false;
  };
  // Held: the robot moves along the fence, within its own speed limit.
  const double x0 = station_->latestPose()->pose.pose.x_m;
  const auto moving = drive(2.0);
  ASSERT_TRUE(moving.has_value()) << "the drive never moved under teleoperation";
  std::this_thread::sleep_for(milliseconds(800));
  EXPECT_GT(station_->latestPose()->pose.pose.x_m, x0 + 0.05);
  EXPECT_LE(station_->latestState()->value.drive_command_mps, 0.3 + 1e-9);  // clamped
  // Let go: an explicit stop.
  held.reset();
  EXPECT_TRUE(stoppedWithin(*station_, milliseconds(2000)));
  // Silence: the driving station goes away. The observer's heartbeats do not stand in for the
  // holder's: the link to the station holding control is lost, and that latches.
  ASSERT_TRUE(drive(0.2).has_value());
  held->abandon();
  station_.reset();
  EXPECT_TRUE(stoppedWithin(*observer, milliseconds(2000)));
  const auto lost_deadline = Clock::now() + milliseconds(3000);
  while (Clock::now() < lost_deadline &&
         (!observer->latestState() || observer->latestState()->value.faults.empty())) {
    (void)observer->waitForUpdate(observer->updateCount(), milliseconds(10));
  }
  ASSERT_TRUE(observer->latestState().has_value());
  ASSERT_FALSE(observer->latestState()->value.faults.empty())
      << "another station's heartbeats kept the holder's link up";
  EXPECT_EQ(observer->latestState()->value.faults[0].cause, core::FaultCause::LinkLost);
  EXPECT_EQ(observer->latestState()->value.control_holder, me);
  const auto answer = [&](core::CommandKind kind) {
    const core::OperatorCommand sent = observer->sendCommand(kind);
    std::optional<core::CommandAck> got;
    const auto deadline = Clock::now() + milliseconds(3000);
    while (!got && Clock::now() < deadline) {
      for (const auto& ack : observer->takeAcks()) {
        if (ack.command_id == sent.command_id) got = ack;
      }
      (void)observer->waitForUpdate(observer->updateCount(), milliseconds(5));
    }
    return got;
  };
  // A reset is refused while the holder stays silent; the observer takes control explicitly
  // (nobody is driving), its own heartbeats now count, and its reset clears the fault.
  const auto refused = answer(core::CommandKind::Reset);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->result, core::AckResult::Rejected);
  const auto taken = answer(core::CommandKind::TakeControl);
  ASSERT_TRUE(taken.has_value());
  ASSERT_EQ(taken->result, core::AckResult::Accepted) << taken->reason;
  std::optional<core::CommandAck> reset;
  for (int attempt = 0; attempt < 20 && !(reset && reset->result == core::AckResult::Accepted);
       ++attempt) {
    reset = answer(core::CommandKind::Reset);  // once the next tick has seen its heartbeat
    if (!reset || reset->result != core::AckResult::Accepted)
      std::this_thread::sleep_for(milliseconds(50));
  }
  ASSERT_TRUE(reset.has_value());
  ASSERT_EQ(reset->result, core::AckResult::Accepted) << reset->reason;
  // The observer was not pressing the deadman through the reset: its first press drives.
  test::HeldTeleop observer_held(*observer, {true, -0.2, 0.0, 0.0});
  const auto observed_moving = [&] {
    const auto until = Clock::now() + milliseconds(5000);
    while (Clock::now() < until) {
      if (auto st = observer->latestState(); st && st->value.drive_command_mps < -0.05) return true;
      (void)observer->waitForUpdate(observer->updateCount(), milliseconds(5));
    }
    return false;
  }();
  ASSERT_TRUE(observed_moving);
  // Link loss: no station at all. A station that joins later finds the drive stopped, the
  // link-lost fault latched, and the torch out.
  observer_held.abandon();
  observer.reset();
  std::this_thread::sleep_for(milliseconds(1000));
  link::LinkConfig late_config = config_;
  late_config.identity = "late-station";
  link::StationLink late(late_config);
  const auto late_deadline = Clock::now() + milliseconds(5000);
  while (!late.latestState() && Clock::now() < late_deadline) {
    (void)late.waitForUpdate(late.updateCount(), milliseconds(50));
  }
  ASSERT_TRUE(late.latestState().has_value());
  const core::RobotStatus after = late.latestState()->value;
  EXPECT_EQ(after.drive_command_mps, 0.0);
  EXPECT_FALSE(after.torch_lit);
  ASSERT_FALSE(after.faults.empty());
  EXPECT_EQ(after.faults[0].cause, core::FaultCause::LinkLost);
  EXPECT_TRUE(onboard_->running());
}

// The simulated upward camera -> detector -> pose solver, inside the onboard process: fixes
// arrive at about 10 Hz and agree with the plant's pose of the same instant.
TEST_F(OnboardProcess, PublishesLandmarkFixesThatAgreeWithTheFusedPose) {
  start({"--speed-mps", "0.5"});
  std::map<std::int64_t, core::Pose2> poses;
  std::vector<core::LocalizationFix> fixes;
  std::int64_t last_fix_ns = -1;
  // 10 Hz, fewer while the camera worker is loaded (a sanitizer build, tests in parallel): the
  // fixes must keep coming, whatever the rate.
  const auto deadline = Clock::now() + milliseconds(15000);
  while (Clock::now() < deadline && fixes.size() < 20u) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(20));
    for (const auto& p : station_->takePoses()) poses[p.robot_ns] = p.pose.pose;
    if (const auto fix = station_->latestFix(); fix && fix->value.robot_ns != last_fix_ns) {
      last_fix_ns = fix->value.robot_ns;
      fixes.push_back(fix->value);
    }
  }
  for (const auto& p : station_->takePoses()) poses[p.robot_ns] = p.pose.pose;
  ASSERT_GE(fixes.size(), 20u) << "in 15 s";
  int compared = 0;
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    const core::LocalizationFix& fix = fixes[k];
    ASSERT_TRUE(fix.ok) << fix.error;  // landmarks every 2.5 m: one is always in view
    EXPECT_GE(fix.landmarks.size(), 1u);
    for (const auto& l : fix.landmarks) EXPECT_TRUE(l.used) << "id " << l.id;
    EXPECT_GT(fix.stage_us[1], 0.0);  // the runs stage was timed
    // The robot starts parked where it believes it is, a few centimetres off (the simulator
    // knows better): the pose at the first fixes' stamps is from before any fix came back.
    if (k < 3) continue;
    const auto it = poses.find(fix.robot_ns);
    if (it == poses.end()) continue;  // that pose sample was lost (best effort)
    ++compared;
    EXPECT_NEAR(fix.pose.pose.x_m, it->second.x_m, 0.005);
    EXPECT_NEAR(fix.pose.pose.y_m, it->second.y_m, 0.005);
    EXPECT_NEAR(fix.pose.pose.yaw_rad, it->second.yaw_rad, core::degToRad(0.1));
  }
  EXPECT_GE(compared, 10);
}

// The sensor-health sample says what the robot's CPU went to: with the simulated ceiling and
// forward cameras, the rendering, the landmark detection and the odometry each cost something,
// and the parts add up to no more than the whole.
TEST_F(OnboardProcess, TheSensorHealthSaysWhatTheCamerasCostTheRobotsCpu) {
  start({});
  std::optional<core::CpuUse> cpu;
  const auto deadline = Clock::now() + milliseconds(15000);
  while (Clock::now() < deadline) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    if (const auto h = station_->latestSensorHealth();
        h && h->value.cpu.measured() &&
        h->value.cpu.of(core::CpuSubsystem::CeilingDetection) > 0.0F &&
        h->value.cpu.of(core::CpuSubsystem::Odometry) > 0.0F) {
      cpu = h->value.cpu;
      break;
    }
  }
  ASSERT_TRUE(cpu.has_value()) << "no sensor health with the cameras' CPU in 15 s";
  for (const core::CpuSubsystem s :
       {core::CpuSubsystem::Controller, core::CpuSubsystem::LinkAndLoop,
        core::CpuSubsystem::CeilingCapture, core::CpuSubsystem::ForwardCapture}) {
    EXPECT_GT(cpu->of(s), 0.0F) << core::cpuSubsystemName(s) << ": " << cpu->summary();
  }
  float sum = 0.0F;
  for (const float p : cpu->percent) sum += p;
  // Over a window of a second, a camera's frame that began before it counts whole in it: a few
  // points of slack.
  EXPECT_LE(sum, cpu->total_percent + 5.0F) << cpu->summary();
  EXPECT_LT(cpu->total_percent, 200.0F) << cpu->summary();  // two cores at most
  EXPECT_EQ(onboard_->stop(), 0);
}

// The published pose is the fusion of wheels, forward-camera odometry and landmark fixes; its
// health says so while the robot drives.
TEST_F(OnboardProcess, PublishesTheFusedPoseWithItsLocalizationHealth) {
  start({"--speed-mps", "0.3"});
  startAndDriveToTheFirstCut();
  std::optional<link::PoseSample> pose;
  const auto deadline = Clock::now() + milliseconds(8000);
  while (Clock::now() < deadline) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    pose = station_->latestPose();
    if (pose && pose->health.fixes_applied >= 20 && pose->health.vo_frames >= 20) break;
  }
  ASSERT_TRUE(pose.has_value());
  const core::LocalizationHealth& h = pose->health;
  EXPECT_TRUE(h.localized);
  EXPECT_GE(h.fixes_applied, 20u);
  EXPECT_EQ(h.fixes_rejected, 0u);
  EXPECT_GE(h.since_fix_s, 0.0);
  EXPECT_LT(h.since_fix_s, 1.0);  // fixes at 10 Hz (fewer under a sanitizer's load)
  EXPECT_GE(h.vo_frames, 20u);
  EXPECT_LE(h.vo_failures, h.vo_frames / 10);
  // Landmark fixes keep the covariance at the millimetre level.
  EXPECT_LT(std::sqrt(pose->pose.covariance(0, 0)), 0.01);
  EXPECT_LT(std::sqrt(pose->pose.covariance(1, 1)), 0.01);
  const auto fix = station_->latestFix();
  ASSERT_TRUE(fix.has_value());
  // The fix may be older than the newest pose (fewer fixes under a sanitizer's load): at most
  // the travel at 0.3 m/s between the two stamps apart, plus the fix's own error.
  const double apart_s = std::abs(static_cast<double>(pose->robot_ns - fix->value.robot_ns)) / 1e9;
  EXPECT_LE(std::abs(pose->pose.pose.x_m - fix->value.pose.pose.x_m), 0.3 * apart_s + 0.02)
      << "pose and fix " << apart_s << " s apart";
  EXPECT_NEAR(pose->pose.pose.y_m, fix->value.pose.pose.y_m, 0.01);
}

TEST_F(OnboardProcess, CircleMarkerCeilingGivesFixesToo) {
  start({"--speed-mps", "0.5", "--ceiling", "circle"});
  const auto deadline = Clock::now() + milliseconds(5000);
  std::optional<core::LocalizationFix> fix;
  std::optional<link::PoseSample> pose;
  // Standing: the fused pose once it has taken a fix, against the fix.
  while (Clock::now() < deadline && !(fix && fix->ok && pose && pose->health.fixes_applied >= 2)) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    if (const auto f = station_->latestFix()) fix = f->value;
    pose = station_->latestPose();
  }
  ASSERT_TRUE(fix.has_value());
  ASSERT_TRUE(pose.has_value());
  ASSERT_TRUE(fix->ok) << fix->error;
  EXPECT_TRUE(fix->circle_family);
  ASSERT_FALSE(fix->landmarks.empty());
  EXPECT_TRUE(fix->landmarks[0].circle_family);
  EXPECT_NEAR(fix->pose.pose.y_m, pose->pose.pose.y_m, 0.005);
}

// The ceiling camera through Aravis (its in-process fake camera serving the simulator's frames):
// fixes that agree with the fused pose, as with the renderer called directly.
TEST_F(OnboardProcess, TheCeilingCameraThroughAravisGivesFixes) {
  start({"--ceiling-camera", "aravis-fake", "--ceiling-fps", "10"});
  const auto deadline = Clock::now() + milliseconds(15000);
  std::optional<core::LocalizationFix> fix;
  std::optional<link::PoseSample> pose;
  while (Clock::now() < deadline && !(fix && fix->ok && pose && pose->health.fixes_applied >= 3)) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    if (const auto f = station_->latestFix()) fix = f->value;
    pose = station_->latestPose();
  }
  ASSERT_TRUE(fix.has_value());
  ASSERT_TRUE(fix->ok) << fix->error;
  ASSERT_TRUE(pose.has_value());
  EXPECT_GE(pose->health.fixes_applied, 3u);
  // Standing where the simulator parks it (sim::CuttingPlantOptions: x 0.5 m, 13 cm from the
  // fence where the lane is 10 cm, turned 0.006 rad): the fix against that truth.
  EXPECT_NEAR(fix->pose.pose.x_m, 0.5, 0.005);
  EXPECT_NEAR(fix->pose.pose.y_m, core::defaultPlantLayout().robot_lane_y_m - 0.03, 0.005);
  EXPECT_NEAR(fix->pose.pose.yaw_rad, 0.006, core::degToRad(0.1));
}

// On a floor that rolls the base by up to 3 degrees, the fixes still agree with where the
// robot stands (each frame solved with the inclinometer's reading at its capture).
TEST_F(OnboardProcess, OnATiltingFloorTheFixesStillAgreeWithTheParkedTruth) {
  start({"--sim-tilt-deg", "3", "--start-x-m", "3.0"});
  const auto deadline = Clock::now() + milliseconds(15000);
  std::optional<core::LocalizationFix> fix;
  while (Clock::now() < deadline && !(fix && fix->ok)) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    if (const auto f = station_->latestFix()) fix = f->value;
  }
  ASSERT_TRUE(fix.has_value());
  ASSERT_TRUE(fix->ok) << fix->error;
  // At x = 3 m a quarter of the 12 m wave: rolled the whole 3 degrees, 0.16 m of offset on the
  // ceiling 4.8 m above the camera were it solved as level.
  EXPECT_NEAR(fix->pose.pose.x_m, 3.0, 0.005);
  EXPECT_NEAR(fix->pose.pose.y_m, core::defaultPlantLayout().robot_lane_y_m - 0.03, 0.005);
}

// The robot records full-resolution ceiling frames on its own disk: one a second, and the
// frames before, of and after each fix it rejects. `apscr localize` localizes the recording
// again, each frame with the inclinometer reading the robot solved it with: on a floor rolling
// by 3 degrees the poses agree with where the robot stands, and the frames of a base tilted
// beyond the limit are refused for the tilt again.
TEST_F(OnboardProcess, ItsRecordedFullResolutionFramesAreLocalizedAgainByApscrLocalize) {
  test::ScratchDir dir("onboard-frames");
  start({"--sim-tilt-deg", "3", "--start-x-m", "3.0", "--record-frames", dir.path().string(),
         "--record-ceiling-every", "0.5", "--record-forward-every", "0.1"});
  std::this_thread::sleep_for(milliseconds(1500));
  // The base tilts by 8 degrees for half a second: every frame of it is refused.
  const core::SimFaultRequest tilt = station_->injectSimFault("tilt", 0.5);
  ASSERT_FALSE(tilt.command_id.empty());
  ASSERT_TRUE(waitForState([](const core::RobotStatus& st) { return !st.faults.empty(); },
                           milliseconds(5000)));
  std::this_thread::sleep_for(milliseconds(1500));
  ASSERT_EQ(onboard_->stop(), 0);
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1U);
  EXPECT_EQ(files[0].filename().string().rfind("frames-", 0), 0U) << files[0];

  const std::string root = APSCR_SOURCE_DIR;
  const test::CommandRun run =
      test::runCommand(std::string(APSCR_CLI_EXE) + " localize --camera " + root +
                       "/resources/cameras/ir_upward.yml --map " + root +
                       "/resources/maps/plant_landmarks.yaml --camera-z 1.2 " + files[0].string());
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  std::map<std::string, int> reasons;
  std::vector<std::uint64_t> indexes;
  std::optional<std::uint64_t> first_rejected;
  int agreeing = 0;
  int refused_for_tilt = 0;
  for (const std::string& text : run.lines) {
    const auto line = nlohmann::json::parse(text);
    EXPECT_EQ(line["image"].get<std::string>().rfind(files[0].string() + "@", 0), 0U) << text;
    const std::string reason = line["reason"];
    ++reasons[reason];
    indexes.push_back(line["frame_index"].get<std::uint64_t>());
    if (reason == "rejected" && !first_rejected) first_rejected = indexes.back();
    // Solved (or refused for its tilt) with the inclinometer's reading, which it carries.
    if (line["robot_fix"]["ok"].get<bool>() || reason == "rejected") {
      EXPECT_TRUE(line["attitude"]["recorded"].get<bool>()) << text;
    }
    if (reason == "rejected") {
      // Refused by the robot, and again here: the frame's own reading is beyond the limit.
      EXPECT_FALSE(line["robot_fix"]["ok"].get<bool>()) << text;
      EXPECT_FALSE(line["ok"].get<bool>()) << text;
      if (line.contains("error") &&
          line["error"].get<std::string>().find("tilt") != std::string::npos) {
        ++refused_for_tilt;
      }
    } else if (line["ok"].get<bool>() && line["robot_fix"]["ok"].get<bool>()) {
      // Solved as the robot solved it: where it stands (3 degrees of roll would be 0.16 m).
      // A frame just after the tilt fault's step has only the one inclinometer reading after
      // the step for its attitude (noise 0.0005 rad, 3.4 mm at the ceiling's 6.7 m), not the
      // line through 300 ms of readings: 3 sigmas of that.
      const double bound = reason == "after-rejected" ? 0.011 : 0.005;
      EXPECT_NEAR(line["x"].get<double>(), 3.0, bound) << text;
      EXPECT_NEAR(line["y"].get<double>(), core::defaultPlantLayout().robot_lane_y_m - 0.03, bound)
          << text;
      ++agreeing;
    }
  }
  EXPECT_GE(reasons["periodic"], 4) << run.lines.size() << " lines";
  EXPECT_GE(reasons["rejected"], 2);
  // The frame before the first rejected one is there (recorded for it, or by the rate), and
  // the one after the last (one tilt, one run of rejected frames).
  ASSERT_TRUE(first_rejected.has_value());
  EXPECT_LE(reasons["before-rejected"], 1);
  EXPECT_NE(std::find(indexes.begin(), indexes.end(), *first_rejected - 1), indexes.end());
  EXPECT_EQ(reasons["after-rejected"], 1);
  EXPECT_TRUE(std::is_sorted(indexes.begin(), indexes.end()));
  EXPECT_EQ(refused_for_tilt, reasons["rejected"]);
  EXPECT_GE(agreeing, 4);

  // Every forward frame of the same recording, through `apscr odometry` with the lens the
  // recording names: the robot stood still, and so does the camera's trajectory.
  const std::filesystem::path trajectory = dir / "trajectory.txt";
  const test::CommandRun odometry =
      test::runCommand(std::string(APSCR_CLI_EXE) + " odometry --recording " + files[0].string() +
                       " -o " + trajectory.string());
  ASSERT_EQ(odometry.status, 0) << odometry.stderr_text;
  std::ifstream in(trajectory);
  std::string text;
  int poses = 0;
  while (std::getline(in, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream fields(text);
    double t = 0, x = 0, y = 0, z = 0;
    ASSERT_TRUE(fields >> t >> x >> y >> z) << text;
    EXPECT_LT(std::hypot(x, y, z), 0.01) << text;
    ++poses;
  }
  // 10 a second over 3 s and more; the capture runs on wall time, so a loaded machine keeps
  // fewer (13 under the sanitizers with another build running on both cores).
  EXPECT_GE(poses, 8);
}

// The forward camera played from the real TUM excerpt: its frames reach the robot's visual
// odometry through the same worker as the simulator's.
TEST_F(OnboardProcess, ATumSequenceAsTheForwardCameraFeedsTheVisualOdometry) {
  start({"--forward-camera",
         std::string("tum:") + APSCR_SOURCE_DIR + "/tests/data/tum_rgbd_fr1_rpy_excerpt"});
  const auto deadline = Clock::now() + milliseconds(10000);
  std::optional<link::PoseSample> pose;
  while (Clock::now() < deadline && !(pose && pose->health.vo_frames >= 10)) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    pose = station_->latestPose();
  }
  ASSERT_TRUE(pose.has_value());
  EXPECT_GE(pose->health.vo_frames, 10U);
  // Most frame pairs are tracked (a failure at each jump back to the start of the excerpt).
  EXPECT_LT(pose->health.vo_failures, pose->health.vo_frames / 2);
}

// A new camera file is taken while the robot runs: with a wrong principal point the fixes are off;
// once the right file is written over it, they agree with the pose again, without a restart.
TEST_F(OnboardProcess, ReloadsItsCameraFileWithoutARestart) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("apscr-reload-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path right =
      std::string(APSCR_SOURCE_DIR) + "/resources/cameras/ir_upward.yml";
  localization::CameraModel wrong = localization::readCameraFile(right);
  wrong.cx += 12.0;  // a principal point 12 px off: about 10 cm on the floor at 4.8 m
  const std::filesystem::path camera = dir / "camera.yml";
  localization::writeCameraFile(camera, wrong);
  start({"--sim-lens", right.string(), "--camera", camera.string(), "--start-x-m", "3.2"});
  // The wrong camera shows as a position error of the fixes.
  const auto fixError = [&](milliseconds within) -> double {
    const auto deadline = Clock::now() + within;
    while (Clock::now() < deadline) {
      (void)station_->waitForUpdate(station_->updateCount(), milliseconds(20));
      const auto fix = station_->latestFix();
      const auto pose = station_->latestPose();
      if (fix && fix->value.ok && pose) {
        return std::hypot(fix->value.pose.pose.x_m - pose->pose.pose.x_m,
                          fix->value.pose.pose.y_m - pose->pose.pose.y_m);
      }
    }
    return -1.0;
  };
  const double before = fixError(milliseconds(5000));
  ASSERT_GE(before, 0.0) << "no landmark fix";
  EXPECT_GT(before, 0.01);
  std::filesystem::copy_file(right, dir / "new.yml");
  std::filesystem::rename(dir / "new.yml", camera);  // atomic: never half a file
  double after = before;
  const auto deadline = Clock::now() + milliseconds(5000);
  while (Clock::now() < deadline && after > 0.005) {
    std::this_thread::sleep_for(milliseconds(200));
    after = fixError(milliseconds(500));
  }
  EXPECT_LT(after, 0.005) << "still " << after << " m off after the new camera file";
  EXPECT_TRUE(onboard_->running());
  std::filesystem::remove_all(dir);
}

TEST_F(OnboardProcess, PublishesDownscaledCameraFramesForTheStation) {
  start({});
  const auto deadline = Clock::now() + milliseconds(3000);
  while (!station_->latestFrame() && Clock::now() < deadline) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
  }
  const auto frame = station_->latestFrame();
  ASSERT_TRUE(frame.has_value()) << "no camera frame within 3 s";
  EXPECT_EQ(frame->width, 320);  // the 640 x 480 camera, halved
  EXPECT_EQ(frame->height, 240);
  EXPECT_EQ(frame->downscale, 2);
  ASSERT_EQ(frame->pixels.size(), 320u * 240u);
  // The ceiling's landmarks are in it: bright discs on the dark ceiling.
  const auto brightest = *std::max_element(frame->pixels.begin(), frame->pixels.end());
  const auto darkest = *std::min_element(frame->pixels.begin(), frame->pixels.end());
  EXPECT_GT(brightest - darkest, 100);
}

TEST(OnboardCli, RefusedLandmarkMapExits2) {
  const auto bad = std::filesystem::path(testing::TempDir()) / "onboard_bad_map.yaml";
  std::ofstream(bad) << "landmarks:\n  - {id: 1, family: ir3x3}\n";
  test::ChildProcess p(APSCR_ONBOARD_EXE, {"--sim", "--landmarks", bad.string()});
  const auto deadline = Clock::now() + milliseconds(5000);
  while (p.running() && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(10));
  EXPECT_EQ(p.stop(), 2);
}

TEST(OnboardCli, RefusesToRunWithoutSim) {
  test::ChildProcess p(APSCR_ONBOARD_EXE, {});
  const auto deadline = Clock::now() + milliseconds(5000);
  while (p.running() && Clock::now() < deadline) std::this_thread::sleep_for(milliseconds(10));
  EXPECT_EQ(p.stop(), 2);
}

}  // namespace
}  // namespace apscr
