// The whole autonomous procedure on the simulated plant, in plant time.
#include "sim_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace apscr
