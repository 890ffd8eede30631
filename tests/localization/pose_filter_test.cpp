// The fusion filter: a simulated 60 m run along the fence (the targets), consistency of
// the covariance after a stretch without landmarks, late fixes, the gate, and the covariance
// staying symmetric positive definite.
#include "apscr/localization/pose_filter.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

namespace apscr::localization {
namespace {

constexpr std::int64_t kStepNs = 10'000'000;  // wheel odometry at 100 Hz
constexpr double kSpeedMps = 0.3;

// The robot along the fence: x forward at constant speed, a gentle steering wiggle.
core::Pose2 truePoseAt(double t_s) {
  const double x = kSpeedMps * t_s;
  return {x, 0.02 * std::sin(x / 3.0), 0.02 / 3.0 * std::cos(x / 3.0)};
}

struct Sim {
  std::mt19937 rng;
  OdometryNoise noise;
  std::normal_distribution<double> unit{0.0, 1.0};

  explicit Sim(unsigned seed) : rng(seed) {}

  // What one odometry source reports over one step: the truth plus noise drawn from its model.
  OdometryIncrement measured(const OdometryNoise& model, const core::Pose2& a, const core::Pose2& b,
                             std::int64_t t0, std::int64_t t1) {
    OdometryIncrement inc;
    inc.begin_ns = t0;
    inc.end_ns = t1;
    const core::Pose2 truth = a.between(b);
    inc.covariance = model.covarianceOf(truth);
    const Eigen::Vector3d e =
        inc.covariance.llt().matrixL() * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    inc.delta = {truth.x_m + e.x(), truth.y_m + e.y(), truth.yaw_rad + e.z()};
    return inc;
  }
  // The wheels alone.
  OdometryIncrement increment(const core::Pose2& a, const core::Pose2& b, std::int64_t t0,
                              std::int64_t t1) {
    return measured(noise, a, b, t0, t1);
  }
  // Wheels and visual odometry fused, as the onboard pipeline predicts with them.
  OdometryIncrement fusedIncrement(const core::Pose2& a, const core::Pose2& b, std::int64_t t0,
                                   std::int64_t t1) {
    OdometryNoise visual;
    visual.along_per_m = 0.02;
    visual.across_per_m = 0.02;
    visual.yaw_per_m = 0.005;
    const OdometryIncrement wheels = measured(noise, a, b, t0, t1);
    return fuseIncrements(wheels, measured(visual, a, b, t0, t1));
  }
  core::Pose2WithCovariance fix(const core::Pose2& truth, double sigma_m = 0.002,
                                double sigma_rad = 0.0017) {
    core::Pose2WithCovariance f;
    f.pose = {truth.x_m + sigma_m * unit(rng), truth.y_m + sigma_m * unit(rng),
              truth.yaw_rad + sigma_rad * unit(rng)};
    f.covariance =
        Eigen::Vector3d(sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad).asDiagonal();
    return f;
  }
};

core::Pose2WithCovariance exactStart() {
  core::Pose2WithCovariance start;
  start.pose = truePoseAt(0.0);
  start.covariance = Eigen::Vector3d(4e-6, 4e-6, 3e-6).asDiagonal();
  return start;
}

TEST(PoseFilter, SixtyMetresAlongTheFenceStayWithinTwentyMillimetresAndHalfADegree) {
  int wrong_injected = 0;
  int right_delivered = 0;
  int right_rejected = 0;
  int wrong_accepted = 0;
  double worst_position_m = 0.0;
  double worst_heading_deg = 0.0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Sim sim(seed);
    PoseFilter filter;
    filter.initialize(exactStart(), 0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    struct Delivery {
      std::int64_t due_ns;
      std::int64_t stamp_ns;
      core::Pose2WithCovariance fix;
      bool wrong;
    };
    std::vector<Delivery> in_flight;
    double next_landmark_m = 2.5;
    const auto steps = static_cast<std::int64_t>(60.0 / kSpeedMps / (kStepNs * 1e-9));
    for (std::int64_t k = 0; k < steps; ++k) {
      const std::int64_t t0 = k * kStepNs;
      const std::int64_t t1 = t0 + kStepNs;
      const core::Pose2 a = truePoseAt(t0 * 1e-9);
      const core::Pose2 b = truePoseAt(t1 * 1e-9);
      ASSERT_TRUE(filter.predict(sim.fusedIncrement(a, b, t0, t1)));
      if (b.x_m >= next_landmark_m) {
        next_landmark_m += 2.5;
        // One landmark in five is missing (dirty, or behind the boom).
        if (u(sim.rng) >= 0.2) {
          // The fix comes from the camera 30-80 ms later, stamped with the frame's time.
          const auto latency = static_cast<std::int64_t>((30 + 50 * u(sim.rng)) * 1e6);
          in_flight.push_back({t1 + latency, t1, sim.fix(b), false});
        }
        if (u(sim.rng) < 0.15) {
          // A wrong fix: a misread landmark ID (one landmark off) or a reflection.
          core::Pose2WithCovariance bad = sim.fix(b);
          if (u(sim.rng) < 0.5) {
            bad.pose.x_m += 2.5;
          } else {
            bad.pose.y_m += 0.03 + 0.1 * u(sim.rng);
            bad.pose.yaw_rad += 0.05;
          }
          in_flight.push_back({t1 + 40'000'000, t1, bad, true});
          ++wrong_injected;
        }
      }
      for (auto it = in_flight.begin(); it != in_flight.end();) {
        if (it->due_ns <= t1) {
          const FixOutcome outcome = filter.correct(it->fix, it->stamp_ns);
          if (it->wrong) {
            wrong_accepted += outcome == FixOutcome::Applied ? 1 : 0;
          } else {
            ++right_delivered;
            right_rejected += outcome == FixOutcome::Applied ? 0 : 1;
          }
          it = in_flight.erase(it);
        } else {
          ++it;
        }
      }
      const core::Pose2 estimate = filter.pose().pose;
      worst_position_m =
          std::max(worst_position_m, std::hypot(estimate.x_m - b.x_m, estimate.y_m - b.y_m));
      worst_heading_deg =
          std::max(worst_heading_deg,
                   std::abs(core::radToDeg(core::wrapAngleRad(estimate.yaw_rad - b.yaw_rad))));
    }
  }
  EXPECT_GT(wrong_injected, 20);
  EXPECT_EQ(wrong_accepted, 0) << "of " << wrong_injected;
  // The gate's 99.99 % quantile turns away about one good fix in ten thousand.
  EXPECT_LE(right_rejected, right_delivered / 200) << "of " << right_delivered;
  EXPECT_LE(worst_position_m, 0.020);
  EXPECT_LE(worst_heading_deg, 0.5);
  std::printf("60 m runs: worst position %.1f mm, heading %.3f deg; %d wrong fixes, all rejected\n",
              worst_position_m * 1e3, worst_heading_deg, wrong_injected);
}

TEST(PoseFilter, AfterTenMetresWithoutALandmarkTheCovarianceStillCoversTheError) {
  // Normalised estimation error squared over many runs: its mean is the state dimension (3)
  // for a consistent filter.
  constexpr int kRuns = 200;
  double nees_sum = 0.0;
  int covered = 0;
  for (int seed = 0; seed < kRuns; ++seed) {
    Sim sim(1000 + seed);
    PoseFilter filter;
    // Started from a fix with its own error, drawn from the covariance it reports.
    core::Pose2WithCovariance start = exactStart();
    start.pose = sim.fix(start.pose, 0.002, std::sqrt(3e-6)).pose;
    filter.initialize(start, 0);
    const auto steps = static_cast<std::int64_t>(10.0 / kSpeedMps / (kStepNs * 1e-9));
    core::Pose2 b;
    for (std::int64_t k = 0; k < steps; ++k) {
      const std::int64_t t0 = k * kStepNs;
      b = truePoseAt((t0 + kStepNs) * 1e-9);
      ASSERT_TRUE(filter.predict(sim.increment(truePoseAt(t0 * 1e-9), b, t0, t0 + kStepNs)));
    }
    const core::Pose2WithCovariance estimate = filter.pose();
    const Eigen::Vector3d e(estimate.pose.x_m - b.x_m, estimate.pose.y_m - b.y_m,
                            core::wrapAngleRad(estimate.pose.yaw_rad - b.yaw_rad));
    const double nees = e.dot(estimate.covariance.ldlt().solve(e));
    nees_sum += nees;
    covered += nees <= 11.34 ? 1 : 0;  // chi-square 3 dof, 99 %
  }
  const double mean_nees = nees_sum / kRuns;
  EXPECT_GT(mean_nees, 2.4);  // not overconfident...
  EXPECT_LT(mean_nees, 3.6);  // ...nor needlessly pessimistic
  EXPECT_GE(covered, static_cast<int>(0.97 * kRuns));
  std::printf(
      "after 10 m without a landmark: mean NEES %.2f (3 is consistent), %d/%d within the 99 %% "
      "bound\n",
      mean_nees, covered, kRuns);
}

// Two filters fed the same increments; one gets a fix on time, the other 60 ms late.
// The per-increment term shrinks with the tick (a metre in 100 ticks has a hundredth of the
// variance of a metre in one); the term per square root of a metre does not, so a wheel whose
// scale is off stays within the belief however often the odometry is sampled.
TEST(PoseFilter, TheSquareRootTermOfTheWheelsNoiseDoesNotDependOnTheTick) {
  localization::OdometryNoise noise{0.05, 0.02, 0.01, 0.02, 1e-9, 0.0};
  const auto along_variance = [&](int ticks) {
    double sum = 0.0;
    for (int i = 0; i < ticks; ++i) sum += noise.covarianceOf({1.0 / ticks, 0.0, 0.0})(0, 0);
    return sum;
  };
  EXPECT_NEAR(along_variance(100) / along_variance(1), 0.01, 1e-9);
  noise.along_per_sqrt_m = 0.02;
  noise.along_per_m = 0.0;
  EXPECT_NEAR(along_variance(1), 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(along_variance(100), 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(along_variance(10000), 0.02 * 0.02, 1e-12);
}

TEST(PoseFilter, ALateFixIsAppliedAtItsOwnTime) {
  Sim sim(7);
  std::vector<OdometryIncrement> increments;
  for (std::int64_t k = 0; k < 50; ++k) {
    const std::int64_t t0 = k * kStepNs;
    increments.push_back(
        sim.increment(truePoseAt(t0 * 1e-9), truePoseAt((t0 + kStepNs) * 1e-9), t0, t0 + kStepNs));
  }
  core::Pose2WithCovariance fix = sim.fix(truePoseAt(0.2));
  fix.pose.x_m += 0.004;  // off enough to move the state visibly
  for (const std::int64_t stamp : {std::int64_t{200'000'000}, std::int64_t{205'000'000}}) {
    PoseFilter on_time;
    PoseFilter late;
    on_time.initialize(exactStart(), 0);
    late.initialize(exactStart(), 0);
    bool late_done = false;
    for (const OdometryIncrement& inc : increments) {
      if (inc.begin_ns < stamp && stamp < inc.end_ns) {
        // The on-time filter sees the increment in two parts at the fix (as the late one splits).
        const auto [first, second] = splitIncrement(inc, stamp);
        ASSERT_TRUE(on_time.predict(first));
        EXPECT_EQ(on_time.correct(fix, stamp), FixOutcome::Applied);
        ASSERT_TRUE(on_time.predict(second));
      } else {
        ASSERT_TRUE(on_time.predict(inc));
        if (inc.end_ns == stamp) {
          EXPECT_EQ(on_time.correct(fix, stamp), FixOutcome::Applied);
        }
      }
      ASSERT_TRUE(late.predict(inc));
      if (!late_done && inc.end_ns >= stamp + 60'000'000) {
        EXPECT_EQ(late.correct(fix, stamp), FixOutcome::Applied);
        late_done = true;
      }
    }
    EXPECT_LT((on_time.state() - late.state()).norm(), 1e-9) << stamp;
    EXPECT_LT((on_time.covariance() - late.covariance()).norm(), 1e-12) << stamp;
    // And the fix mattered: without it the state is elsewhere.
    PoseFilter none;
    none.initialize(exactStart(), 0);
    for (const OdometryIncrement& inc : increments) ASSERT_TRUE(none.predict(inc));
    EXPECT_GT((none.state() - late.state()).head<2>().norm(), 1e-4);
  }
}

TEST(PoseFilter, FixesTooOldAheadOrInvalidAreHandledAndCounted) {
  Sim sim(3);
  PoseFilterOptions options;
  options.history_ns = 100'000'000;  // 0.1 s
  PoseFilter filter(options);
  EXPECT_EQ(filter.correct(sim.fix(truePoseAt(0)), 0), FixOutcome::RejectedNotStarted);
  filter.initialize(exactStart(), 0);
  for (std::int64_t k = 0; k < 30; ++k) {
    ASSERT_TRUE(filter.predict(sim.increment(truePoseAt(k * 0.01), truePoseAt((k + 1) * 0.01),
                                             k * kStepNs, (k + 1) * kStepNs)));
  }
  EXPECT_EQ(filter.correct(sim.fix(truePoseAt(0.05)), 50'000'000), FixOutcome::RejectedTooOld);
  EXPECT_EQ(filter.health().fixes_rejected_old, 1u);
  core::Pose2WithCovariance nan_fix = sim.fix(truePoseAt(0.3));
  nan_fix.pose.x_m = std::nan("");
  core::Pose2WithCovariance negative = sim.fix(truePoseAt(0.3));
  negative.covariance(1, 1) = -1e-6;
  const auto before = filter.state();
  EXPECT_EQ(filter.correct(nan_fix, 300'000'000), FixOutcome::RejectedInvalid);
  EXPECT_EQ(filter.correct(negative, 300'000'000), FixOutcome::RejectedInvalid);
  EXPECT_EQ(filter.health().fixes_invalid, 2u);
  EXPECT_EQ(filter.state(), before);
  // Ahead of the odometry: waits, then is applied once the odometry has passed its stamp.
  EXPECT_EQ(filter.correct(sim.fix(truePoseAt(0.315)), 315'000'000), FixOutcome::Pending);
  EXPECT_EQ(filter.health().fixes_applied, 0u);
  ASSERT_TRUE(
      filter.predict(sim.increment(truePoseAt(0.30), truePoseAt(0.31), 300'000'000, 310'000'000)));
  EXPECT_EQ(filter.health().fixes_applied, 0u);
  ASSERT_TRUE(
      filter.predict(sim.increment(truePoseAt(0.31), truePoseAt(0.32), 310'000'000, 320'000'000)));
  EXPECT_EQ(filter.health().fixes_applied, 1u);
  EXPECT_EQ(filter.health().last_fix_ns, 315'000'000);
  // A refused increment (overlapping the past, or not finite) leaves the state as it was.
  const auto state = filter.state();
  OdometryIncrement overlap =
      sim.increment(truePoseAt(0.31), truePoseAt(0.33), 310'000'000, 330'000'000);
  EXPECT_FALSE(filter.predict(overlap));
  OdometryIncrement bad =
      sim.increment(truePoseAt(0.32), truePoseAt(0.33), 320'000'000, 330'000'000);
  bad.delta.yaw_rad = std::nan("");
  EXPECT_FALSE(filter.predict(bad));
  EXPECT_EQ(filter.state(), state);
  EXPECT_EQ(filter.time(), 320'000'000);
}

TEST(PoseFilter, TheCovarianceStaysSymmetricPositiveDefinite) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> mag(-9.0, -1.0);  // 1e-9 .. 1e-1
  for (int trial = 0; trial < 50; ++trial) {
    PoseFilter filter;
    core::Pose2WithCovariance start;
    start.pose = {u(rng) * 10, u(rng) * 10, u(rng) * 3};
    start.covariance = Eigen::Vector3d(std::pow(10.0, mag(rng)), std::pow(10.0, mag(rng)),
                                       std::pow(10.0, mag(rng)))
                           .asDiagonal();
    filter.initialize(start, 0);
    std::int64_t t = 0;
    for (int op = 0; op < 400; ++op) {
      const std::int64_t dt = 1'000'000 + static_cast<std::int64_t>((u(rng) + 1.0) * 20'000'000);
      if (u(rng) < 0.6) {
        OdometryIncrement inc;
        inc.begin_ns = t + (u(rng) > 0.8 ? dt / 2 : 0);  // sometimes a gap to bridge
        inc.end_ns = inc.begin_ns + dt;
        inc.delta = {u(rng) * 0.05, u(rng) * 0.01, u(rng) * 0.05};
        Eigen::Matrix3d a = Eigen::Matrix3d::Random() * std::pow(10.0, mag(rng) / 2);
        inc.covariance = a * a.transpose() + 1e-12 * Eigen::Matrix3d::Identity();  // correlated
        ASSERT_TRUE(filter.predict(inc));
        t = inc.end_ns;
      } else {
        core::Pose2WithCovariance fix = filter.pose();
        fix.pose.x_m += u(rng) * 0.01;
        fix.pose.yaw_rad += u(rng) * 0.01;
        Eigen::Matrix3d a = Eigen::Matrix3d::Random() * std::pow(10.0, mag(rng) / 2);
        fix.covariance = a * a.transpose() + 1e-10 * Eigen::Matrix3d::Identity();
        const std::int64_t back = static_cast<std::int64_t>((u(rng) + 1.0) * 50'000'000);
        (void)filter.correct(fix, std::max<std::int64_t>(0, t - back));  // late fixes too
      }
      const PoseFilter::Covariance& p = filter.covariance();
      ASSERT_TRUE(p.allFinite()) << trial << "/" << op;
      ASSERT_EQ(p, p.transpose()) << trial << "/" << op;
      const Eigen::SelfAdjointEigenSolver<PoseFilter::Covariance> eig(p);
      ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << trial << "/" << op;
    }
  }
}

TEST(PoseFilter, ASplitIncrementComposesBackToTheWhole) {
  OdometryIncrement whole;
  whole.begin_ns = 0;
  whole.end_ns = kStepNs;
  whole.delta = {0.02, 0.004, 0.3};
  whole.covariance = Eigen::Vector3d(1e-6, 4e-6, 2e-6).asDiagonal();
  const auto [first, second] = splitIncrement(whole, 3'000'000);
  EXPECT_EQ(first.end_ns, 3'000'000);
  EXPECT_EQ(second.begin_ns, 3'000'000);
  EXPECT_NEAR(first.delta.yaw_rad, 0.09, 1e-12);  // 30 % of the time, 30 % of the motion
  EXPECT_NEAR(first.covariance(1, 1), 1.2e-6, 1e-18);
  const OdometryIncrement back = composeIncrements(first, second);
  EXPECT_EQ(back.begin_ns, 0);
  EXPECT_EQ(back.end_ns, kStepNs);
  EXPECT_NEAR(back.delta.x_m, whole.delta.x_m, 1e-12);
  EXPECT_NEAR(back.delta.y_m, whole.delta.y_m, 1e-12);
  EXPECT_NEAR(back.delta.yaw_rad, whole.delta.yaw_rad, 1e-12);
  // Composition turns the second part's noise into the first part's frame and adds the lever
  // of the first part's heading noise: more than the whole's in y, never less.
  EXPECT_GT(back.covariance(1, 1), whole.covariance(1, 1) * 0.99);
}

TEST(PoseFilter, FusedIncrementsAreBetterThanEither) {
  OdometryIncrement wheels;
  wheels.begin_ns = 0;
  wheels.end_ns = kStepNs;
  wheels.delta = {0.010, 0.000, 0.002};
  wheels.covariance = Eigen::Vector3d(1e-6, 4e-6, 1e-6).asDiagonal();
  OdometryIncrement visual = wheels;
  visual.delta = {0.012, 0.001, 0.001};
  visual.covariance = Eigen::Vector3d(4e-6, 1e-6, 1e-6).asDiagonal();
  const OdometryIncrement fused = fuseIncrements(wheels, visual);
  EXPECT_NEAR(fused.delta.x_m, 0.8 * 0.010 + 0.2 * 0.012, 1e-12);  // weights 4:1 along x
  EXPECT_NEAR(fused.delta.y_m, 0.2 * 0.000 + 0.8 * 0.001, 1e-12);
  EXPECT_NEAR(fused.delta.yaw_rad, 0.0015, 1e-12);
  for (const Eigen::Matrix3d& each : {wheels.covariance, visual.covariance}) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(each - fused.covariance);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-15);
  }
  OdometryIncrement broken = visual;
  broken.covariance(0, 0) = std::nan("");
  EXPECT_EQ(fuseIncrements(wheels, broken).delta.x_m, wheels.delta.x_m);  // the good one alone
}

}  // namespace
}  // namespace apscr::localization
