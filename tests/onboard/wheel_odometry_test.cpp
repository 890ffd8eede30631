// The robot's seams for its localization: the wheels' odometry from the travel encoder and the
// steering, the simulated travel encoder's own error model, the simulated cameras as camera
// sources, and the cameras' worker when a camera delivers nothing.
#include "apscr/onboard/wheel_odometry.hpp"
#include "apscr/core/plant_layout.hpp"
#include "apscr/core/resources.hpp"
#include "apscr/onboard/attitude_history.hpp"
#include "apscr/onboard/camera_worker.hpp"
#include "apscr/sim/cutting_plant.hpp"
#include "apscr/sim/simulated_cameras.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace apscr::onboard {
namespace {

core::Stamped<double> reading(double x_m, std::int64_t ns, bool valid = true) {
  return {x_m, core::fromNanoseconds(ns), valid};
}

TEST(WheelOdometry, TheEncodersTravelAlongTheFenceIsTheIncrementInTheRobotsFrame) {
  WheelOdometry wheels;
  behaviors::ActuatorCommand still;
  const auto straight = wheels.increment(reading(1.0, 0), reading(1.3, 1'000'000'000), still, 0.0);
  ASSERT_TRUE(straight);
  EXPECT_NEAR(straight->delta.x_m, 0.3, 1e-12);
  EXPECT_NEAR(straight->delta.y_m, 0.0, 1e-12);
  EXPECT_EQ(straight->begin_ns, 0);
  EXPECT_EQ(straight->end_ns, 1'000'000'000);
  EXPECT_TRUE(
      straight->covariance.isApprox(WheelOdometryOptions{}.noise.covarianceOf(straight->delta)));
  // Facing across the strip (+y), travel along +x is to the robot's right.
  const auto across =
      wheels.increment(reading(1.0, 0), reading(1.3, 1'000'000'000), still, std::numbers::pi / 2);
  ASSERT_TRUE(across);
  EXPECT_NEAR(across->delta.x_m, 0.0, 1e-12);
  EXPECT_NEAR(across->delta.y_m, -0.3, 1e-12);
}

TEST(WheelOdometry, SteeringCountsOnlyWithDrivePowerOn) {
  WheelOdometry wheels;
  behaviors::ActuatorCommand steering;
  steering.lateral_speed_mps = 0.02;
  steering.yaw_rate_radps = 0.01;
  const auto off = wheels.increment(reading(0.0, 0), reading(0.1, 500'000'000), steering, 0.0);
  ASSERT_TRUE(off);
  EXPECT_EQ(off->delta.y_m, 0.0);
  EXPECT_EQ(off->delta.yaw_rad, 0.0);
  steering.drive_enable = true;
  const auto on = wheels.increment(reading(0.0, 0), reading(0.1, 500'000'000), steering, 0.0);
  ASSERT_TRUE(on);
  EXPECT_NEAR(on->delta.y_m, 0.01, 1e-12);
  EXPECT_NEAR(on->delta.yaw_rad, 0.005, 1e-12);
  // A steering value that is not finite moved nothing the robot knows of.
  steering.yaw_rate_radps = std::numeric_limits<double>::quiet_NaN();
  const auto nan = wheels.increment(reading(0.0, 0), reading(0.1, 500'000'000), steering, 0.0);
  ASSERT_TRUE(nan);
  EXPECT_EQ(nan->delta.yaw_rad, 0.0);
  EXPECT_TRUE(nan->covariance.allFinite());
}

TEST(WheelOdometry, ReadingsThatCannotBeMotionGiveNoIncrement) {
  WheelOdometry wheels;
  const behaviors::ActuatorCommand still;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wheels.increment(reading(0.0, 0, false), reading(0.1, 10'000'000), still, 0.0));
  EXPECT_FALSE(wheels.increment(reading(0.0, 0), reading(0.1, 10'000'000, false), still, 0.0));
  EXPECT_FALSE(wheels.increment(reading(0.0, 0), reading(nan, 10'000'000), still, 0.0));
  EXPECT_FALSE(wheels.increment(reading(0.0, 0), reading(0.001, 10'000'000), still, nan));
  EXPECT_FALSE(wheels.increment(reading(0.0, 10'000'000), reading(0.001, 10'000'000), still, 0.0));
  EXPECT_EQ(wheels.rejected(), 0u);
  // 0.5 m in 10 ms is 50 m/s: a counter that jumped, not a robot that drove.
  EXPECT_FALSE(wheels.increment(reading(0.0, 0), reading(0.5, 10'000'000), still, 0.0));
  EXPECT_EQ(wheels.rejected(), 1u);
  EXPECT_TRUE(wheels.increment(reading(0.0, 0), reading(0.01, 10'000'000), still, 0.0));
}

TEST(WheelOdometry, ABadReadingBetweenTwoGoodOnesLosesNoTravel) {
  WheelOdometry wheels;
  const behaviors::ActuatorCommand still;
  EXPECT_FALSE(wheels.update(reading(1.00, 0), still, 0.0));  // the first: nothing to measure yet
  const auto a = wheels.update(reading(1.01, 10'000'000), still, 0.0);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->delta.x_m, 0.01, 1e-12);
  // An invalid reading, then one that jumped: neither moves the odometry's reference.
  EXPECT_FALSE(wheels.update(reading(1.02, 20'000'000, false), still, 0.0));
  EXPECT_FALSE(wheels.update(reading(9.00, 30'000'000), still, 0.0));
  const auto b = wheels.update(reading(1.04, 40'000'000), still, 0.0);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->delta.x_m, 0.03, 1e-12);  // from the last good reading, 30 ms before
  EXPECT_EQ(b->begin_ns, 10'000'000);
  EXPECT_EQ(b->end_ns, 40'000'000);
  EXPECT_EQ(wheels.invalid(), 1u);
  EXPECT_EQ(wheels.rejected(), 1u);
  // Invalid for longer than max_gap_s: no increment across the gap, the odometry starts over.
  EXPECT_FALSE(wheels.update(reading(1.50, 2'000'000'000), still, 0.0));
  EXPECT_EQ(wheels.gaps(), 1u);
  const auto c = wheels.update(reading(1.51, 2'010'000'000), still, 0.0);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->delta.x_m, 0.01, 1e-12);
}

TEST(TravelEncoder, ReadsTheTravelThroughItsOwnScaleSlipAndResolution) {
  sim::TravelEncoderOptions scaled;
  scaled.scale_error = 0.01;
  scaled.slip_per_sqrt_m = 0.0;
  sim::TravelEncoder encoder(scaled, 2.0);
  EXPECT_EQ(encoder.reading(), 2.0);
  for (int k = 0; k < 1000; ++k) encoder.move(0.01);
  EXPECT_NEAR(encoder.reading(), 2.0 + 10.0 * 1.01, scaled.resolution_m);
  // One count: a movement below it does not show.
  sim::TravelEncoder counter(scaled, 0.0);
  counter.move(0.3 * scaled.resolution_m);
  EXPECT_EQ(counter.reading(), 0.0);

  // The slip: over 1 m, its spread is the configured sigma; a seed repeats its draw.
  sim::TravelEncoderOptions slipping;
  slipping.resolution_m = 0.0;
  double sum2 = 0.0;
  constexpr int kRuns = 400;
  for (int run = 0; run < kRuns; ++run) {
    slipping.seed = static_cast<std::uint64_t>(run) + 1;
    sim::TravelEncoder e(slipping, 0.0);
    for (int k = 0; k < 100; ++k) e.move(0.01);
    sum2 += (e.reading() - 1.0) * (e.reading() - 1.0);
  }
  EXPECT_NEAR(std::sqrt(sum2 / kRuns), slipping.slip_per_sqrt_m, 0.15 * slipping.slip_per_sqrt_m);
  sim::TravelEncoder a(slipping, 0.0);
  sim::TravelEncoder b(slipping, 0.0);
  a.move(1.0);
  b.move(1.0);
  EXPECT_EQ(a.reading(), b.reading());
}

TEST(TravelEncoder, ThePlantsEncoderIsNotItsTruePosition) {
  sim::CuttingPlantOptions options;
  options.travel_encoder.scale_error = 0.02;
  const core::SteadyTime t0{};
  sim::CuttingPlant plant(options, t0);
  behaviors::ActuatorCommand drive;
  drive.drive_enable = true;
  drive.drive_speed_mps = 0.3;
  (void)plant.write(drive, t0);
  plant.step(t0 + std::chrono::seconds(10));
  const double travelled = plant.truePose().x_m - options.start_x_m;
  ASSERT_GT(travelled, 2.0);
  const behaviors::SensorFrame f = plant.read(t0 + std::chrono::seconds(10));
  EXPECT_NEAR(f.drive_position_m.value - options.start_x_m, travelled * 1.02, 0.002);
}

TEST(SimulatedCameras, AFrameIsRenderedWhereTheRobotWasWhenTriggeredAndStampedThen) {
  core::Pose2 truth{10.0, core::defaultPlantLayout().robot_lane_y_m, 0.0};
  sim::SimulatedCeilingCameraOptions o;
  o.lens = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  o.ceiling = localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  sim::SimulatedCeilingCamera camera([&truth] { return truth; }, o);

  // Nothing triggered: no frame, and the reason.
  EXPECT_FALSE(camera.grab(std::chrono::milliseconds(5)));
  EXPECT_NE(camera.lastError().find("no frame within 5 ms"), std::string::npos)
      << camera.lastError();

  camera.trigger(1'000);
  truth.x_m = 30.0;       // moves on before the frame is worked on: the frame is of x = 10
  camera.trigger(2'000);  // replaces the first, which was never taken
  const auto frame = camera.grab(std::chrono::milliseconds(0));
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->stamp_ns, 2'000);
  EXPECT_EQ(frame->width, o.lens.width_px);
  EXPECT_EQ(frame->height, o.lens.height_px);
  EXPECT_EQ(frame->pixels.size(), static_cast<std::size_t>(frame->width) * frame->height);
  EXPECT_TRUE(camera.lastError().empty());
  const localization::CameraSourceStats s = camera.stats();
  EXPECT_EQ(s.triggers, 2u);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.dropped, 1u);
}

TEST(SimulatedCameras, TheCameraWorkerReadsTheSimulatedCeilingAtTheTruePose) {
  core::Pose2 truth{12.0, core::defaultPlantLayout().robot_lane_y_m + 0.01, 0.004};
  sim::SimulatedCeilingCameraOptions o;
  o.lens = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  o.ceiling = localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  sim::SimulatedCeilingCamera camera([&truth] { return truth; }, o);
  CameraWorkerOptions w;
  w.camera = o.lens;
  w.landmarks = o.ceiling;
  CameraWorker worker(w, &camera, nullptr);
  worker.requestForward(5, false);  // no forward camera: nothing asked, nothing answered
  worker.requestCeiling(7'000);
  const core::Pose2 there = truth;
  truth.x_m += 0.4;  // the robot moves on before the frame is rendered: it is still of `there`
  worker.drain();
  const std::vector<CeilingResult> results = worker.takeCeiling();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(worker.takeForward().empty());
  ASSERT_TRUE(results[0].frame);
  ASSERT_TRUE(results[0].fix.ok) << results[0].fix.error;
  EXPECT_EQ(results[0].fix.robot_ns, 7'000);
  EXPECT_NEAR(results[0].fix.pose.pose.x_m, there.x_m, 0.005);
  EXPECT_NEAR(results[0].fix.pose.pose.y_m, there.y_m, 0.005);
  EXPECT_GT(results[0].width, 0);
  EXPECT_LE(results[0].width, 320);
}

// A camera that was asked for a frame and never delivered one (a unit test of the worker
// above the seam).
class SilentCamera final : public localization::CeilingCameraSource {
 public:
  void trigger(std::int64_t) override { ++triggers_; }
  std::optional<localization::CameraFrame> grab(std::chrono::milliseconds) override {
    return std::nullopt;
  }
  std::string describe() const override { return "camera 7 on the test bench"; }
  localization::CameraSourceStats stats() const override { return {triggers_, 0, triggers_}; }
  std::string lastError() const override { return "the cable is out"; }

 private:
  std::uint64_t triggers_ = 0;
};

TEST(CameraWorker, ACameraThatDeliversNothingGivesAResultWithoutAFrameNamingIt) {
  SilentCamera camera;
  CameraWorkerOptions w;
  w.camera = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  w.grab_timeout = std::chrono::milliseconds(1);
  CameraWorker worker(w, &camera, nullptr);
  worker.requestCeiling(42);
  worker.drain();
  const std::vector<CeilingResult> results = worker.takeCeiling();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].frame);
  EXPECT_FALSE(results[0].fix.ok);
  EXPECT_EQ(results[0].fix.robot_ns, 42);
  EXPECT_NE(results[0].fix.error.find("camera 7 on the test bench"), std::string::npos);
  EXPECT_NE(results[0].fix.error.find("the cable is out"), std::string::npos);
  EXPECT_EQ(camera.stats().triggers, 1u);
}

TEST(AttitudeHistory, TheReadingNearestAFrameWithinItsGapOnlyValidOnesKept) {
  AttitudeHistory history(4);
  const auto at = [](double v, std::int64_t ns, bool valid = true) {
    return core::Stamped<double>{v, core::fromNanoseconds(ns), valid};
  };
  EXPECT_FALSE(history.at(0, 1'000'000'000));  // nothing yet
  history.add(at(0.01, 100), at(0.02, 100));
  history.add(at(0.03, 200), at(0.04, 200));
  history.add(at(std::numeric_limits<double>::quiet_NaN(), 300), at(0.0, 300));  // not kept
  history.add(at(0.05, 400), at(0.06, 400, false));                              // not kept
  history.add(at(0.07, 150), at(0.08, 150));  // older than the newest: not kept
  EXPECT_EQ(history.size(), 2u);
  EXPECT_EQ(history.at(140, 100)->roll_rad, 0.01);  // nearer 100 than 200
  EXPECT_EQ(history.at(160, 100)->pitch_rad, 0.04);
  EXPECT_FALSE(history.at(450, 100));  // 250 ns from the nearest: beyond the gap
  for (int k = 1; k <= 10; ++k) history.add(at(k, 1000 * k), at(k, 1000 * k));
  EXPECT_EQ(history.size(), 4u);  // bounded
  EXPECT_FALSE(history.at(200, 100));
  EXPECT_EQ(history.at(9'990, 100)->roll_rad, 10.0);
  // Three readings within 1000 of 9000 (8000, 9000, 10000) on one line: read at 9000.
  const auto mid = history.estimate(9'000, 1'000, 0.01);
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->readings, 3);
  EXPECT_NEAR(mid->attitude.roll_rad, 9.0, 1e-9);
  EXPECT_NEAR(mid->sigma_factor, 1.0 / std::sqrt(3.0), 1e-9);
  EXPECT_FALSE(history.estimate(20'000, 1'000, 0.01));
}

// A frame solved before the readings after it exist: the window holds only earlier ones. Their
// mean lags the tilting base by half the window; the fitted line, read at the frame, does not.
TEST(AttitudeHistory, AFrameBeyondItsLastReadingsGetsTheTiltOfItsMomentNotTheirMean) {
  AttitudeHistory history;
  const auto roll_at = [](std::int64_t ns) { return 0.02 + 0.03 * static_cast<double>(ns) * 1e-9; };
  for (std::int64_t ns = 0; ns <= 1'000'000'000; ns += 10'000'000) {
    history.add({roll_at(ns), core::fromNanoseconds(ns), true},
                {-roll_at(ns), core::fromNanoseconds(ns), true});
  }
  const std::int64_t frame = 1'000'000'000;
  const auto e = history.estimate(frame, 50'000'000, 0.0005);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->readings, 6);  // 950 to 1000 ms
  EXPECT_NEAR(e->attitude.roll_rad, roll_at(frame), 1e-9);
  EXPECT_NEAR(e->attitude.pitch_rad, -roll_at(frame), 1e-9);
  // The mean of those six would be 25 ms late: 0.00075 rad, 5 mm at 6.7 m of ceiling.
  EXPECT_GT(std::abs(roll_at(frame - 25'000'000) - roll_at(frame)), 7e-4);
  // Read at the window's end, a line's value is less sure than a mean: more than 1/sqrt(6).
  EXPECT_GT(e->sigma_factor, 1.0 / std::sqrt(6.0));
  EXPECT_LT(e->sigma_factor, 1.0);
}

// A jolt: the base's tilt steps by 10 degrees 30 ms before the frame. No line explains the
// window's readings, so it shrinks to the readings after the step: their value, not a line
// through the step (which would be off by more than the step).
TEST(AttitudeHistory, AStepInTheTiltWithinTheWindowGivesTheTiltAfterItNotALineThroughIt) {
  AttitudeHistory history;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.0005);
  const std::int64_t frame = 1'000'000'000;
  for (std::int64_t ns = 0; ns <= frame; ns += 10'000'000) {
    const double roll = ns < frame - 30'000'000 ? 0.2 : 0.025;
    history.add({roll + noise(rng), core::fromNanoseconds(ns), true},
                {0.01 + noise(rng), core::fromNanoseconds(ns), true});
  }
  const auto e = history.estimate(frame, 300'000'000, 0.0005);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->attitude.roll_rad, 0.025, 0.0015);
  EXPECT_NEAR(e->attitude.pitch_rad, 0.01, 0.0015);
  EXPECT_LE(e->readings, 4);
  // Without the step the whole window's 31 readings are used.
  AttitudeHistory steady;
  for (std::int64_t ns = 0; ns <= frame; ns += 10'000'000) {
    steady.add({0.025 + noise(rng), core::fromNanoseconds(ns), true},
               {0.01 + noise(rng), core::fromNanoseconds(ns), true});
  }
  const auto s = steady.estimate(frame, 300'000'000, 0.0005);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->readings, 31);
  EXPECT_NEAR(s->attitude.roll_rad, 0.025, 0.0005);
}

// The ceiling camera tilted with the robot (2 degrees of roll, 1 of pitch): solved with the
// inclinometer's reading at the frame, the fix is where the robot is; taken as level, it would
// be off by about the camera's height times the tilt; with no reading near the frame, no fix.
TEST(CameraWorker, EachCeilingFrameIsSolvedWithTheInclinometerAtItsCapture) {
  const core::Pose2 truth{16.0, core::defaultPlantLayout().robot_lane_y_m, 0.0};
  const localization::Attitude tilted{0.035, 0.0175};
  sim::SimulatedCeilingCameraOptions o;
  o.lens = localization::readCameraFile(core::findResource("cameras/ir_upward.yml"));
  o.ceiling = localization::readLandmarkMap(core::findResource("maps/plant_landmarks.yaml"));
  o.attitude = [tilted] { return tilted; };
  const auto solve = [&](const AttitudeHistory& history, std::int64_t stamp) {
    sim::SimulatedCeilingCamera camera([&truth] { return truth; }, o);
    CameraWorkerOptions w;
    w.camera = o.lens;
    w.landmarks = o.ceiling;
    w.attitude = &history;
    CameraWorker worker(w, &camera, nullptr);
    worker.requestCeiling(stamp);
    worker.drain();
    const std::vector<CeilingResult> results = worker.takeCeiling();
    EXPECT_EQ(results.size(), 1u);
    return results.empty() ? CeilingResult{} : results[0];
  };
  const auto reading = [](double v, std::int64_t ns) {
    return core::Stamped<double>{v, core::fromNanoseconds(ns), true};
  };
  constexpr std::int64_t kFrame = 5'000'000'000;
  AttitudeHistory measured;
  measured.add(reading(0.0, kFrame - 2'000'000'000), reading(0.0, kFrame - 2'000'000'000));
  measured.add(reading(tilted.roll_rad, kFrame - 5'000'000),
               reading(tilted.pitch_rad, kFrame - 5'000'000));
  const CeilingResult right = solve(measured, kFrame);
  ASSERT_TRUE(right.fix.ok) << right.fix.error;
  EXPECT_NEAR(right.fix.pose.pose.x_m, truth.x_m, 0.005);
  EXPECT_NEAR(right.fix.pose.pose.y_m, truth.y_m, 0.005);

  AttitudeHistory level;
  level.add(reading(0.0, kFrame), reading(0.0, kFrame));
  const CeilingResult wrong = solve(level, kFrame);
  if (wrong.fix.ok) {
    EXPECT_GT(std::hypot(wrong.fix.pose.pose.x_m - truth.x_m, wrong.fix.pose.pose.y_m - truth.y_m),
              0.02)
        << "the tilt made no difference: the inclinometer is not what the solve used";
  }

  AttitudeHistory stale;
  stale.add(reading(tilted.roll_rad, kFrame - 1'000'000'000),
            reading(tilted.pitch_rad, kFrame - 1'000'000'000));
  const CeilingResult none = solve(stale, kFrame);
  EXPECT_TRUE(none.frame);
  EXPECT_FALSE(none.fix.ok);
  EXPECT_NE(none.fix.error.find("no inclinometer reading within 100 ms"), std::string::npos)
      << none.fix.error;
}

TEST(TravelEncoder, TheUnevenFloorTiltsThePlantAndItsInclinometerReadsIt) {
  sim::CuttingPlantOptions options;
  options.tilt_amplitude_rad = 0.05;
  options.tilt_noise_rad = 0.0;
  const core::SteadyTime t0{};
  sim::CuttingPlant plant(options, t0);
  behaviors::ActuatorCommand drive;
  drive.drive_enable = true;
  drive.drive_speed_mps = 0.5;
  (void)plant.write(drive, t0);
  double most = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const core::SteadyTime now = t0 + std::chrono::milliseconds(100 * k);
    const behaviors::SensorFrame f = plant.read(now);
    const auto [roll, pitch] = plant.trueRollPitch(now);
    EXPECT_DOUBLE_EQ(f.inclinometer_roll_rad.value, roll);
    EXPECT_DOUBLE_EQ(f.inclinometer_pitch_rad.value, pitch);
    most = std::max(most, std::abs(roll));
  }
  EXPECT_GT(most, 0.045);  // it did roll, up to its amplitude
  EXPECT_LE(most, 0.05 + 1e-12);
  sim::CuttingPlant flat(sim::CuttingPlantOptions{}, t0);
  EXPECT_EQ(flat.trueRollPitch(t0).first, 0.0);
}

}  // namespace
}  // namespace apscr::onboard
