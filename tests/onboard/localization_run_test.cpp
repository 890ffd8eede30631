// The whole onboard localization over the 60 m of the strip, as the simulated robot runs it:
// the ceiling camera rendered and read by the landmark detector and pose solver (with landmarks
// missing from the ceiling), the forward RGB-D camera's odometry, the wheels, the filter; and
// wrong fixes slipped in. The fused pose against the plant's truth, all the way.
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/onboard/camera_worker.hpp"
#include "apscr/onboard/localization_pipeline.hpp"
#include "apscr/sim/simulated_cameras.hpp"
#include "wheels_helper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace apscr::onboard {
namespace {

constexpr std::int64_t kTickNs = 10'000'000;
constexpr double kSpeedMps = 1.0;

core::Pose2 truth(double t_s, double y0) {
  const double x = 1.0 + kSpeedMps * t_s;
  return {x, y0 + 0.015 * std::sin(x / 2.0), 0.0075 * std::cos(x / 2.0)};
}

TEST(LocalizationRun, SixtyMetresAlongTheFenceWithinTwentyMillimetresAndHalfADegree) {
  const double y0 = core::defaultPlantLayout().robot_lane_y_m;
  const localization::LandmarkMap map =
      localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  // Five of the 26 landmarks are gone from the ceiling, two and three in a row (the robot's map
  // still has them): 7.5 m and 10 m between the landmarks left there.
  const std::set<int> missing{9, 10, 18, 19, 20};
  std::vector<localization::MapLandmark> present;
  for (const localization::MapLandmark& l : map.landmarks()) {
    if (missing.count(l.id) == 0) present.push_back(l);
  }
  // The simulated cameras render where the robot truly is when triggered; the ceiling lacks
  // the missing landmarks.
  core::Pose2 truth_now = truth(0.0, y0);
  const sim::TruePoseSource true_pose = [&truth_now] { return truth_now; };
  sim::SimulatedCeilingCameraOptions ceiling;
  ceiling.lens = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  ceiling.ceiling = localization::LandmarkMap(present);
  sim::SimulatedCeilingCamera ceiling_camera(true_pose, ceiling);
  sim::SimulatedRgbdCamera forward_camera(true_pose, core::defaultPlantLayout());
  CameraWorkerOptions cameras;
  cameras.camera = ceiling.lens;
  cameras.landmarks = map;
  CameraWorker worker(cameras, &ceiling_camera, &forward_camera);

  LocalizationPipelineOptions options;
  options.start.pose = truth(0.0, y0);
  options.start.covariance = Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal();
  LocalizationPipeline pipeline(options, 0, forward_camera.robotFromCamera());
  test::MeasuredWheels wheels(options.start.pose, 0);

  double worst_m = 0.0;
  double worst_deg = 0.0;
  int fixes_ok = 0;
  int frames_without_fix = 0;
  int wrong_sent = 0;
  int wrong_accepted = 0;
  const auto ticks = static_cast<std::int64_t>(60.0 / kSpeedMps / 0.01);
  for (std::int64_t k = 0; k < ticks; ++k) {
    const core::Pose2 a = truth(k * 0.01, y0);
    const core::Pose2 b = truth((k + 1) * 0.01, y0);
    const std::int64_t t1 = (k + 1) * kTickNs;
    wheels.tick(pipeline, a, b, k * kTickNs, t1);
    truth_now = b;
    // Forward camera at 10 Hz, ceiling camera at 5 Hz; the results come back stamped.
    if ((k + 1) % 10 == 0) worker.requestForward(t1, false);
    if ((k + 1) % 20 == 5) worker.requestCeiling(t1);
    if ((k + 1) % 10 == 0 || (k + 1) % 20 == 5) {
      worker.drain();
      for (const ForwardResult& r : worker.takeForward()) {
        pipeline.onVisualOdometry(r.stamp_ns, r.ok, r.restarted, r.world_from_camera, r.inliers);
      }
      for (const CeilingResult& r : worker.takeCeiling()) {
        EXPECT_TRUE(r.frame);
        EXPECT_EQ(r.fix.robot_ns, t1);  // stamped at the trigger, not when it was worked on
        if (!r.fix.ok) {
          ++frames_without_fix;
          continue;
        }
        ++fixes_ok;
        EXPECT_NE(pipeline.onFix(r.fix), localization::FixOutcome::RejectedGate)
            << "at x " << b.x_m;
        if (fixes_ok % 10 == 0) {
          // A misread ID: the neighbour's position, with the solver's confidence.
          core::LocalizationFix wrong = r.fix;
          wrong.pose.pose.x_m += 2.5;
          ++wrong_sent;
          wrong_accepted += pipeline.onFix(wrong) == localization::FixOutcome::Applied ? 1 : 0;
        }
      }
    }
    const core::Pose2 est = pipeline.pose().pose;
    worst_m = std::max(worst_m, std::hypot(est.x_m - b.x_m, est.y_m - b.y_m));
    worst_deg =
        std::max(worst_deg, std::abs(core::radToDeg(core::wrapAngleRad(est.yaw_rad - b.yaw_rad))));
  }
  const core::LocalizationHealth h = pipeline.health();
  std::printf(
      "60 m: worst position %.1f mm, heading %.3f deg; %d fixes, %d frames without one; %d wrong "
      "fixes sent, "
      "%u rejected; %u forward frames, %u lost\n",
      worst_m * 1e3, worst_deg, fixes_ok, frames_without_fix, wrong_sent, h.fixes_rejected,
      h.vo_frames, h.vo_failures);
  EXPECT_LE(worst_m, 0.020);
  EXPECT_LE(worst_deg, 0.5);
  EXPECT_GT(frames_without_fix, 10);  // the missing landmarks leave stretches without a fix
  EXPECT_GT(wrong_sent, 5);
  EXPECT_EQ(wrong_accepted, 0);
  EXPECT_LE(h.vo_failures, h.vo_frames / 20);
}

}  // namespace
}  // namespace apscr::onboard
