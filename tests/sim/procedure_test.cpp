// The whole autonomous procedure on the simulated plant, in plant time.
#include "sim_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>

namespace apscr {
namespace {

using behaviors::BehaviorId;
using behaviors::ProcedureStatus;
using std::chrono::hours;
using std::chrono::minutes;
using std::chrono::seconds;

TEST(Procedure, CutsA60mStripIntoPiecesTheCraneCanLiftWithinTheHour) {
  test::SimRun run(test::robotOptions(60.0, 0.10, 20.0));
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(2)));
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Finished)
      << (run.controller().supervisor().history().empty()
              ? std::string("no fault")
              : run.controller().supervisor().history().front().detail);
  const auto& plan = *run.controller().data().plan;
  // 60 x 1.5 x 0.1 m of steel is 70.7 t: four pieces of 17.7 t, three cuts.
  EXPECT_NEAR(plan.strip_mass_t, 70.65, 0.05);
  EXPECT_EQ(plan.pieces, 4);
  ASSERT_EQ(plan.cut_x_m.size(), 3u);
  const auto& kerfs = run.plant().kerfs();
  ASSERT_EQ(kerfs.size(), 3u);
  for (std::size_t i = 0; i < kerfs.size(); ++i) {
    EXPECT_TRUE(kerfs[i].through(run.plant().strip()))
        << "cut " << i + 1 << " from y " << kerfs[i].from_y_m << " to " << kerfs[i].to_y_m;
    EXPECT_NEAR(kerfs[i].x_m, plan.cut_x_m[i], 0.01);
  }
  EXPECT_LT(core::toSeconds(run.now() - core::SteadyTime{}), 3600.0);
  EXPECT_TRUE(run.robot().monitor().violations().empty())
      << run.robot().monitor().violations().front().what;
}

// Positioning by the fused pose: with the travel encoder reading 1 % long, cuts placed by the
// encoder alone land centimetres off their plan; placed by a fused pose (here the plant's truth
// with millimetre noise, as the localization gives it) every cut is within 10 mm.
TEST(Procedure, WithTheEncoderOnePercentLongTheFusedPosePutsEveryCutWithinTenMillimetres) {
  sim::SimulatedRobotOptions options = test::robotOptions(60.0, 0.10, 20.0);
  options.plant.travel_encoder.scale_error = 0.01;
  const auto worst = [](test::SimRun& run) {
    double w = 0.0;
    const auto& plan = *run.controller().data().plan;
    EXPECT_EQ(run.plant().kerfs().size(), plan.cut_x_m.size());
    for (std::size_t i = 0; i < run.plant().kerfs().size() && i < plan.cut_x_m.size(); ++i) {
      w = std::max(w, std::abs(run.plant().kerfs()[i].x_m - plan.cut_x_m[i]));
    }
    return w;
  };
  {
    test::SimRun run(options);
    ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
    ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(2)));
    ASSERT_EQ(run.controller().status(), ProcedureStatus::Finished);
    EXPECT_EQ(run.controller().positioning().source(), behaviors::PositionSource::TravelEncoder);
    EXPECT_GT(worst(run), 0.05) << "the encoder's error should show without the fused pose";
  }
  test::SimRun run(options);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  const auto feed = [&] {
    run.controller().setFusedPosition(
        behaviors::FusedPosition{run.plant().truePose().x_m + noise(rng), 0.004, run.now(), true});
  };
  feed();
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  const core::SteadyTime limit = run.now() + hours(2);
  while (!run.robot().settled() && run.now() < limit) {
    feed();
    run.tick();
  }
  ASSERT_EQ(run.controller().status(), ProcedureStatus::Finished)
      << (run.controller().supervisor().history().empty()
              ? std::string("no fault")
              : run.controller().supervisor().history().front().detail);
  EXPECT_EQ(run.controller().positioning().source(), behaviors::PositionSource::FusedPose);
  EXPECT_LE(worst(run), 0.010);
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

// A fused pose that jumps half a metre with no landmark fix behind it: the robot stops, and
// says it distrusts the fused pose.
TEST(Procedure, AFusedPoseThatDisagreesWithTheEncoderStopsTheRobotNamingWhatItDistrusts) {
  test::SimRun run(test::robotOptions(60.0, 0.10, 20.0));
  double jump = 0.0;
  const auto feed = [&] {
    run.controller().setFusedPosition(
        behaviors::FusedPosition{run.plant().truePose().x_m + jump, 0.004, run.now(), false});
  };
  feed();
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  const auto until = [&](const std::function<bool()>& done, core::Duration d) {
    const core::SteadyTime end = run.now() + d;
    while (!done() && run.now() < end) {
      feed();
      run.tick();
    }
    return done();
  };
  ASSERT_TRUE(until(
      [&] {
        return run.controller().behavior() == BehaviorId::MovingNextCuttingPosition &&
               std::abs(run.plant().truth().drive_speed_mps) > 0.1;
      },
      minutes(30)));
  jump = 0.5;
  ASSERT_TRUE(until([&] { return run.controller().supervisor().faulted(); }, seconds(1)));
  const behaviors::Fault& f = run.controller().supervisor().faults().front();
  EXPECT_EQ(f.cause, behaviors::FaultCause::PositionDisagreement);
  EXPECT_NE(f.detail.find("distrusting the fused pose"), std::string::npos) << f.detail;
  EXPECT_TRUE(
      until([&] { return std::abs(run.plant().truth().drive_speed_mps) < 1e-3; }, seconds(5)));
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

TEST(Procedure, RefusesAStripThickerThan150mmBeforeIgnition) {
  test::SimRun run(test::robotOptions(60.0, 0.16, 20.0));
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  bool ever_lit = false;
  ASSERT_TRUE(run.runUntil(
      [&] {
        ever_lit = ever_lit || run.plant().truth().gas_flowing || run.plant().truth().flame_lit;
        return run.robot().settled();
      },
      minutes(10)));
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Refused);
  ASSERT_FALSE(run.controller().supervisor().faults().empty());
  const auto& fault = run.controller().supervisor().faults().front();
  EXPECT_EQ(fault.cause, behaviors::FaultCause::ThicknessRefused);
  EXPECT_NE(fault.detail.find("160."), std::string::npos) << fault.detail;
  EXPECT_NE(fault.detail.find("150 mm"), std::string::npos) << fault.detail;
  EXPECT_FALSE(ever_lit);
}

class ProcedureAtThickness : public ::testing::TestWithParam<double> {};

TEST_P(ProcedureAtThickness, EveryCutTakesAtMost15MinutesAndTheStripFitsTheHour) {
  const double thickness_m = GetParam();
  test::SimRun run(test::robotOptions(60.0, thickness_m, 20.0 * thickness_m / 0.15));
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(3)));
  ASSERT_EQ(run.controller().status(), ProcedureStatus::Finished);
  const auto& plan = *run.controller().data().plan;
  ASSERT_GE(plan.cut_x_m.size(), 4u);  // the crane scales with the steel: six pieces
  EXPECT_LE(plan.piece_mass_t, 20.0 * thickness_m / 0.15 + 1e-9);
  // Per cut: from leaving the previous position to the torch out at the far edge.
  std::map<int, std::pair<double, double>> cut_span;
  for (const sim::PhaseRecord& p : run.robot().phases()) {
    if (p.behavior == BehaviorId::SelfWalkThrough) continue;
    auto [it, fresh] = cut_span.try_emplace(p.cut, core::toSeconds(p.start - core::SteadyTime{}),
                                            core::toSeconds(p.end - core::SteadyTime{}));
    if (!fresh) it->second.second = core::toSeconds(p.end - core::SteadyTime{});
  }
  ASSERT_EQ(cut_span.size(), plan.cut_x_m.size());
  for (const auto& [cut, span] : cut_span) {
    EXPECT_LE(span.second - span.first, 15.0 * 60.0) << "cut " << cut << " at " << thickness_m;
  }
  EXPECT_TRUE(plan.fits_time_budget);
  EXPECT_LE(core::toSeconds(run.now() - core::SteadyTime{}), 3600.0);
  for (const sim::Kerf& k : run.plant().kerfs()) EXPECT_TRUE(k.through(run.plant().strip()));
  EXPECT_FALSE(run.plant().truth().torch_moved_back);
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

INSTANTIATE_TEST_SUITE_P(Thicknesses, ProcedureAtThickness,
                         ::testing::Values(0.01, 0.03, 0.06, 0.1, 0.125, 0.15));

TEST(Procedure, SaysBeforeTheFirstCutWhenTheStripCannotBeFinishedWithinTheHour) {
  // 150 mm with a 10 t crane: 106 t of steel, eleven pieces, ten cuts of about ten minutes.
  test::SimRun run(test::robotOptions(60.0, 0.15, 10.0));
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.controller().data().plan.has_value(); }, minutes(5)));
  EXPECT_FALSE(run.plant().truth().gas_flowing);  // before any ignition
  EXPECT_TRUE(run.plant().kerfs().empty());
  const auto& plan = *run.controller().data().plan;
  EXPECT_EQ(plan.pieces, 11);
  EXPECT_FALSE(plan.fits_time_budget);
  EXPECT_NE(plan.warning.find("60 min budget"), std::string::npos) << plan.warning;
  EXPECT_NE(run.controller().state(run.now()).plan->warning, "");
}

TEST(Procedure, AStripWithinTheCranesCapacityNeedsNoCut) {
  test::SimRun run(test::robotOptions(20.0, 0.02, 20.0));  // 4.7 t
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, minutes(10)));
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Finished);
  EXPECT_TRUE(run.plant().kerfs().empty());
  EXPECT_FALSE(run.plant().truth().gas_flowing);
}

}  // namespace
}  // namespace apscr
