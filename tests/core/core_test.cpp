#include "apscr/core/commands.hpp"
#include "apscr/core/cpu_use.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace apscr::core {
namespace {

TEST(Pose2, WrapAngleStaysInHalfOpenInterval) {
  constexpr double pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(wrapAngleRad(pi), pi);
  EXPECT_DOUBLE_EQ(wrapAngleRad(-pi), pi);  // -180 deg is printed as +180
  EXPECT_NEAR(wrapAngleRad(3.0 * pi / 2.0), -pi / 2.0, 1e-12);
  EXPECT_NEAR(wrapAngleRad(-5.0 * pi / 2.0), -pi / 2.0, 1e-12);
  EXPECT_NEAR(wrapAngleRad(0.25), 0.25, 1e-15);
}

TEST(Pose2, ComposeAppliesRotationThenTranslation) {
  const Pose2 a{1.0, 2.0, std::numbers::pi / 2.0};
  const Pose2 b{3.0, 0.0, std::numbers::pi / 2.0};
  const Pose2 c = a.compose(b);
  EXPECT_NEAR(c.x_m, 1.0, 1e-12);
  EXPECT_NEAR(c.y_m, 5.0, 1e-12);
  EXPECT_NEAR(c.yaw_rad, std::numbers::pi, 1e-12);
  const Eigen::Vector2d p = a.transformPoint({0.0, 1.0});
  EXPECT_NEAR(p.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.y(), 2.0, 1e-12);
}

TEST(Pose2, NonFiniteIsDetected) {
  EXPECT_TRUE((Pose2{1, 2, 3}).isFinite());
  EXPECT_FALSE((Pose2{1, std::numeric_limits<double>::quiet_NaN(), 3}).isFinite());
  EXPECT_FALSE((Pose2{std::numeric_limits<double>::infinity(), 0, 0}).isFinite());
}

TEST(Status, CarriesCodeAndMessage) {
  const Status ok;
  EXPECT_TRUE(ok.ok());
  const Status bad(ErrorCode::Refused, "nope");
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.code(), ErrorCode::Refused);
  EXPECT_EQ(bad.message(), "nope");
}

TEST(Expected, HoldsValueOrError) {
  Expected<int> v = 42;
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, 42);
  EXPECT_TRUE(v.status().ok());
  Expected<int> e = Status(ErrorCode::NotFound, "missing");
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), ErrorCode::NotFound);
  EXPECT_EQ(e.status().message(), "missing");
}

TEST(ManualClock, MovesOnlyWhenAdvanced) {
  ManualClock clock;
  const SteadyTime t0 = clock.now();
  EXPECT_EQ(clock.now(), t0);
  clock.advance(std::chrono::milliseconds(20));
  EXPECT_EQ(clock.now() - t0, std::chrono::milliseconds(20));
  clock.set(fromNanoseconds(5'000'000'000));
  EXPECT_EQ(toNanoseconds(clock.now()), 5'000'000'000);
  EXPECT_DOUBLE_EQ(toSeconds(std::chrono::milliseconds(1500)), 1.5);
}

TEST(Commands, EveryKindHasANameThatParsesBack) {
  for (int i = 0; i < kCommandKindCount; ++i) {
    const auto kind = static_cast<CommandKind>(i);
    const auto name = commandKindName(kind);
    EXPECT_NE(name, "unknown");
    ASSERT_TRUE(parseCommandKind(name).has_value()) << name;
    EXPECT_EQ(*parseCommandKind(name), kind);
  }
  EXPECT_FALSE(parseCommandKind("fly").has_value());
  EXPECT_EQ(commandKindName(static_cast<CommandKind>(200)), "unknown");
}

TEST(Commands, MovingForwardIsTheGoAfterPreheatOnTheOldConfirmPreheatsWireValue) {
  // The source's "Moving Forward" answers the preheat; the old name of that act was
  // confirm-preheat, wire value 1, and the old moving-forward (0) was the move's release.
  EXPECT_EQ(static_cast<int>(CommandKind::MovingForward), 1);
  EXPECT_EQ(static_cast<int>(CommandKind::ReleaseMove), 0);
  EXPECT_EQ(commandKindName(CommandKind::MovingForward), "moving-forward");
  EXPECT_EQ(commandKindName(CommandKind::ReleaseMove), "release-move");
  EXPECT_FALSE(parseCommandKind("confirm-preheat").has_value());
  EXPECT_EQ(legacyCommandKindName(CommandKind::MovingForward), "confirm-preheat");
  EXPECT_EQ(legacyCommandKindName(CommandKind::ReleaseMove), "moving-forward");
  EXPECT_EQ(legacyCommandKindName(CommandKind::Pause), "pause");
}

TEST(Commands, AnOldRecordingsTextTakesTodaysNamesInOnePass) {
  // The old moving-forward becomes release-move, and the confirm-preheat that becomes
  // moving-forward is not renamed a second time.
  EXPECT_EQ(mapLegacyCommandNames("command: confirm-preheat from st-1: accepted; then "
                                  "moving-forward from st-1"),
            "command: moving-forward from st-1: accepted; then release-move from st-1");
  EXPECT_EQ(mapLegacyCommandNames("Confirm preheat applies only while the robot asks for it"),
            "Moving Forward applies only while the robot asks for it");
  EXPECT_EQ(mapLegacyCommandNames("Moving Forward applies only while the robot waits"),
            "Release move applies only while the robot waits");
  EXPECT_EQ(mapLegacyCommandNames("paused; motion stops"), "paused; motion stops");
  EXPECT_EQ(mapLegacyCommandNames(""), "");
}

}  // namespace
TEST(Pose2WithCovariance, PositionSigmaIsTheLargerSemiAxisOfTheEllipse) {
  core::Pose2WithCovariance p;
  p.covariance(0, 0) = 4e-4;  // 2 cm along x
  p.covariance(1, 1) = 1e-4;  // 1 cm along y
  EXPECT_NEAR(p.positionSigma(), 0.02, 1e-12);
  // Fully correlated 1 cm along each axis: 1.41 cm along the diagonal.
  p.covariance(0, 0) = p.covariance(1, 1) = p.covariance(0, 1) = p.covariance(1, 0) = 1e-4;
  EXPECT_NEAR(p.positionSigma(), std::sqrt(2e-4), 1e-12);
  // Yaw alone does not count.
  core::Pose2WithCovariance yaw;
  yaw.covariance(2, 2) = 1.0;
  EXPECT_EQ(yaw.positionSigma(), 0.0);
}

}  // namespace apscr::core

TEST(Pose2, InverseAndBetweenUndoComposition) {
  const apscr::core::Pose2 a{3.0, -1.5, 2.9};
  const apscr::core::Pose2 d{0.4, 0.1, 0.7};
  const apscr::core::Pose2 back = a.compose(a.inverse());
  EXPECT_NEAR(back.x_m, 0.0, 1e-12);
  EXPECT_NEAR(back.y_m, 0.0, 1e-12);
  EXPECT_NEAR(back.yaw_rad, 0.0, 1e-12);
  const apscr::core::Pose2 seen = a.between(a.compose(d));
  EXPECT_NEAR(seen.x_m, d.x_m, 1e-12);
  EXPECT_NEAR(seen.y_m, d.y_m, 1e-12);
  EXPECT_NEAR(seen.yaw_rad, d.yaw_rad, 1e-12);  // across the +-pi wrap too (2.9 + 0.7)
}

TEST(CpuUse, TheSummaryNamesEverySubsystemAndSaysWhenNothingWasMeasured) {
  apscr::core::CpuUse u;
  EXPECT_FALSE(u.measured());
  EXPECT_EQ(u.summary(), "not measured");
  u.total_percent = 12.34F;
  u.percent[static_cast<std::size_t>(apscr::core::CpuSubsystem::CeilingDetection)] = 4.06F;
  u.percent[static_cast<std::size_t>(apscr::core::CpuSubsystem::Controller)] = 1.2F;
  u.percent[static_cast<std::size_t>(apscr::core::CpuSubsystem::Odometry)] = 0.01F;
  EXPECT_EQ(u.summary(),
            "total 12.3 %: controller 1.2 %, link and loop 0.0 %, fusion 0.0 %, ceiling capture "
            "0.0 %, ceiling detection and solve 4.1 %, forward capture 0.0 %, odometry 0.0 %, "
            "other threads 0.0 %");
  for (std::size_t i = 0; i < apscr::core::kCpuSubsystemCount; ++i) {
    EXPECT_NE(apscr::core::cpuSubsystemName(static_cast<apscr::core::CpuSubsystem>(i)), "unknown")
        << i;
  }
}
