// The station's real window under a real X server (Xvfb in CI), against a real apscr-onboard
// process over loopback DDS.
#include "apscr/link/link_config.hpp"
#include "apscr/widgets/map_view.hpp"
#include "main_window.hpp"
#include "test_support.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <gtest/gtest.h>
#include <QApplication>
#include <QElapsedTimer>
#include <QLabel>
#include <QPushButton>
#include <QSurfaceFormat>
#include <QTest>

namespace apscr {
namespace {

using widgets::model::CommandState;
using widgets::model::LinkState;

// Processes events until `done()` or `timeout_ms`; true when done.
template <typename F>
bool waitFor(F&& done, int timeout_ms) {
  QElapsedTimer timer;
  timer.start();
  while (!done() && timer.elapsed() < timeout_ms) QTest::qWait(20);
  return done();
}

TEST(StationGui, ShowsTheLinkDownWithoutARobotAndStaysResponsive) {
  const link::LinkConfig config = test::isolatedLinkConfig("station-alone");
  app::MainWindow window(config);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  EXPECT_EQ(window.linkHealth().state, LinkState::Waiting);
  EXPECT_TRUE(waitFor([&] { return window.linkHealth().state == LinkState::Down; }, 3000));
  EXPECT_TRUE(window.linkLabel()->text().startsWith("Link down"))
      << window.linkLabel()->text().toStdString();
  EXPECT_FALSE(window.movingForwardButton()->isEnabled());
  // The refresh timer keeps running: the window is not blocked waiting for the robot.
  const auto before = window.refreshCount();
  QTest::qWait(500);
  EXPECT_GE(window.refreshCount() - before, 10u);
}

class StationWithRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = test::isolatedLinkConfig("station-gui");
    auto args = test::linkArgs(config_);
    args.insert(args.begin(),
                {"--sim", "--speed-mps", "0.5", "--cut-pitch-m", "2.5", "--time-scale", "2"});
    onboard_ = std::make_unique<test::ChildProcess>(APSCR_ONBOARD_EXE, args);
    window_ = std::make_unique<app::MainWindow>(config_);
    window_->resize(1280, 720);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    ASSERT_TRUE(waitFor([&] { return window_->linkHealth().state == LinkState::Up; }, 15000))
        << window_->linkLabel()->text().toStdString();
  }
  link::LinkConfig config_;
  std::unique_ptr<test::ChildProcess> onboard_;
  std::unique_ptr<app::MainWindow> window_;
};

TEST_F(StationWithRobot, MapFollowsTheRobotAndMovingForwardIsAcknowledged) {
  widgets::MapView* map = window_->mapView();
  ASSERT_TRUE(waitFor([&] { return map->drawnRobotPose().x_m > 0.05; }, 5000));
  const double x0 = map->drawnRobotPose().x_m;
  const int renders0 = map->renderCount();
  QTest::qWait(600);
  const double x1 = map->drawnRobotPose().x_m;
  EXPECT_GT(x1, x0 + 0.2) << "the robot on the map did not move";
  EXPECT_NEAR(map->drawnRobotPose().y_m, core::defaultPlantLayout().robot_lane_y_m, 1e-9);
  EXPECT_TRUE(window_->poseLabel()->text().contains("x "))
      << window_->poseLabel()->text().toStdString();
  // The onboard camera's landmark fixes are shown.
  EXPECT_TRUE(
      waitFor([&] { return window_->fixLabel()->text().startsWith("Landmark fix: ids"); }, 3000))
      << window_->fixLabel()->text().toStdString();
  // Coalesced: at most one render per refresh tick (~30 Hz), not one per 50 Hz pose.
  const int renders = map->renderCount() - renders0;
  EXPECT_GT(renders, 5);
  EXPECT_LE(renders, 25);

  // While driving, the button's command is answered: rejected, with the reason shown.
  QPushButton* button = window_->movingForwardButton();
  ASSERT_TRUE(button->isEnabled());
  QTest::mouseClick(button, Qt::LeftButton);
  ASSERT_NE(window_->commands().latest(), nullptr);
  ASSERT_TRUE(
      waitFor([&] { return window_->commands().latest()->state != CommandState::Pending; }, 3000));
  EXPECT_EQ(window_->commands().latest()->state, CommandState::Rejected);
  EXPECT_NE(window_->commands().latest()->reason.find("waits at a cutting position"),
            std::string::npos);

  // At the cutting position (2.5 m), it is accepted and the robot drives on.
  ASSERT_TRUE(waitFor([&] { return map->drawnRobotPose().x_m > 2.49; }, 15000));
  QTest::qWait(300);
  QTest::mouseClick(button, Qt::LeftButton);
  ASSERT_TRUE(
      waitFor([&] { return window_->commands().latest()->state != CommandState::Pending; }, 3000));
  EXPECT_EQ(window_->commands().latest()->state, CommandState::Accepted)
      << window_->commands().latest()->reason;
  EXPECT_TRUE(waitFor([&] { return map->drawnRobotPose().x_m > 2.7; }, 5000));
}

}  // namespace
}  // namespace apscr

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
