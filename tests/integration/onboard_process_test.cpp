// apscr-onboard --sim as a real process; this test is the station, in another process,
// over loopback DDS.
#include "apscr/core/plant_layout.hpp"
#include "apscr/link/station_link.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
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

  link::LinkConfig config_;
  std::unique_ptr<test::ChildProcess> onboard_;
  std::unique_ptr<link::StationLink> station_;
};

TEST_F(OnboardProcess, PublishesPosesAtFiftyHertzAlongTheFence) {
  start({"--speed-mps", "0.5"});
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
    EXPECT_DOUBLE_EQ(poses[i].pose.pose.y_m, poses.front().pose.pose.y_m);
  }
  EXPECT_TRUE(onboard_->running());
}

TEST_F(OnboardProcess, CommandIsAcknowledgedWithin100ms) {
  start({"--speed-mps", "0.5", "--cut-pitch-m", "30"});
  // Warm up the reliable command path (matching can lag the first pose).
  ASSERT_TRUE(roundTrip(core::CommandKind::Resume, milliseconds(5000)).has_value());
  std::vector<double> ms;
  for (int i = 0; i < 20; ++i) {
    const auto r = roundTrip(core::CommandKind::MovingForward, milliseconds(1000));
    ASSERT_TRUE(r.has_value()) << "command " << i << " not acknowledged";
    // While driving, Moving Forward does not apply: rejected with the reason.
    EXPECT_EQ(r->first.result, core::AckResult::Rejected);
    EXPECT_NE(r->first.reason.find("waits at a cutting position"), std::string::npos)
        << r->first.reason;
    ms.push_back(std::chrono::duration<double, std::milli>(r->second).count());
  }
  std::sort(ms.begin(), ms.end());
  EXPECT_LT(ms.back(), 100.0) << "slowest acknowledgement " << ms.back() << " ms";
}

TEST_F(OnboardProcess, MovingForwardIsAcceptedAtACuttingPosition) {
  start({"--speed-mps", "0.5", "--cut-pitch-m", "0.5", "--time-scale", "4"});
  // Bounded wait until the robot stands at the first cutting position.
  const auto deadline = Clock::now() + milliseconds(10000);
  double last_x = -1.0;
  int still = 0;
  while (Clock::now() < deadline && still < 10) {
    std::this_thread::sleep_for(milliseconds(50));
    const double x = station_->latestPose()->pose.pose.x_m;
    still = std::abs(x - last_x) < 1e-6 ? still + 1 : 0;
    last_x = x;
  }
  ASSERT_EQ(still, 10) << "the robot did not stop at a cutting position";
  EXPECT_NEAR(last_x, 0.5, 0.02);
  const auto r = roundTrip(core::CommandKind::MovingForward, milliseconds(5000));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->first.result, core::AckResult::Accepted) << r->first.reason;
  // And it drives on.
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_GT(station_->latestPose()->pose.pose.x_m, last_x + 0.05);
}

// The simulated upward camera -> detector -> pose solver, inside the onboard process: fixes
// arrive at about 10 Hz and agree with the plant's pose of the same instant.
TEST_F(OnboardProcess, PublishesLandmarkFixesThatAgreeWithThePose) {
  start({"--speed-mps", "0.5"});
  std::map<std::int64_t, core::Pose2> poses;
  std::vector<core::LocalizationFix> fixes;
  std::int64_t last_fix_ns = -1;
  const auto deadline = Clock::now() + milliseconds(3000);
  while (Clock::now() < deadline) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(20));
    for (const auto& p : station_->takePoses()) poses[p.robot_ns] = p.pose.pose;
    if (const auto fix = station_->latestFix(); fix && fix->first.robot_ns != last_fix_ns) {
      last_fix_ns = fix->first.robot_ns;
      fixes.push_back(fix->first);
    }
  }
  ASSERT_GE(fixes.size(), 20u) << "about 10 Hz for 3 s";
  int compared = 0;
  for (const auto& fix : fixes) {
    ASSERT_TRUE(fix.ok) << fix.error;  // landmarks every 2.5 m: one is always in view
    EXPECT_GE(fix.landmarks.size(), 1u);
    for (const auto& l : fix.landmarks) EXPECT_TRUE(l.used) << "id " << l.id;
    EXPECT_GT(fix.stage_us[1], 0.0);  // the runs stage was timed
    const auto it = poses.find(fix.robot_ns);
    if (it == poses.end()) continue;  // that pose sample was lost (best effort)
    ++compared;
    EXPECT_NEAR(fix.pose.pose.x_m, it->second.x_m, 0.005);
    EXPECT_NEAR(fix.pose.pose.y_m, it->second.y_m, 0.005);
    EXPECT_NEAR(fix.pose.pose.yaw_rad, it->second.yaw_rad, core::degToRad(0.1));
  }
  EXPECT_GE(compared, 10);
}

TEST_F(OnboardProcess, CircleMarkerCeilingGivesFixesToo) {
  start({"--speed-mps", "0.5", "--ceiling", "circle"});
  const auto deadline = Clock::now() + milliseconds(5000);
  std::optional<core::LocalizationFix> fix;
  while (Clock::now() < deadline && !(fix && fix->ok)) {
    (void)station_->waitForUpdate(station_->updateCount(), milliseconds(50));
    if (const auto f = station_->latestFix()) fix = f->first;
  }
  ASSERT_TRUE(fix.has_value());
  ASSERT_TRUE(fix->ok) << fix->error;
  EXPECT_TRUE(fix->circle_family);
  ASSERT_FALSE(fix->landmarks.empty());
  EXPECT_TRUE(fix->landmarks[0].circle_family);
  EXPECT_NEAR(fix->pose.pose.y_m, core::defaultPlantLayout().robot_lane_y_m, 0.005);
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
