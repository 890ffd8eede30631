// Every safety rule with its fault injected at every phase of the procedure, on the simulated
// plant in plant time: the robot is made safe at once, stays stopped until the operator resets
// and resumes, and then finishes the strip.
#include "sim_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>

namespace apscr {
namespace {

using behaviors::BehaviorId;
using behaviors::FaultCause;
using behaviors::ProcedureStatus;
using sim::PlantFault;
using std::chrono::hours;
using std::chrono::minutes;
using std::chrono::seconds;

// A short strip: 20 m x 1.5 m x 50 mm is 11.8 t; a 5 t crane makes three pieces, two cuts.
sim::SimulatedRobotOptions shortStrip(std::vector<sim::FaultSpec> faults = {}) {
  sim::SimulatedRobotOptions o = test::robotOptions(20.0, 0.05, 5.0);
  o.faults = std::move(faults);
  return o;
}

/// Whether this fault kind is a hazard whatever the robot is doing (so it must latch at once).
bool alwaysHazard(PlantFault kind) {
  return kind == PlantFault::EmergencyStop || kind == PlantFault::Backfire ||
         kind == PlantFault::Tilt || kind == PlantFault::UltrasonicFailure ||
         kind == PlantFault::LinkLoss;
}

FaultCause expectedCause(PlantFault kind) {
  switch (kind) {
    case PlantFault::EmergencyStop: return FaultCause::EmergencyStop;
    case PlantFault::Backfire: return FaultCause::Backfire;
    case PlantFault::Tilt: return FaultCause::Tilt;
    case PlantFault::UltrasonicFailure: return FaultCause::SensorInvalid;
    case PlantFault::LinkLoss: return FaultCause::LinkLost;
    case PlantFault::FlameLoss: return FaultCause::FlameLost;
    case PlantFault::FlameSensorClogged: return FaultCause::FlameLost;
    case PlantFault::Obstacle: return FaultCause::Obstacle;
    case PlantFault::PressureDrop: return FaultCause::PressureDrop;
    case PlantFault::StuckValve: return FaultCause::StuckValve;
  }
  return FaultCause::BehaviorFailed;
}

struct Injection {
  PlantFault kind;
  BehaviorId phase;
};

std::string nameOf(const ::testing::TestParamInfo<Injection>& info) {
  std::string kind(sim::plantFaultName(info.param.kind));
  for (char& c : kind) {
    if (c == '-') c = '_';
  }
  return kind + "_at_" + std::string(behaviors::behaviorName(info.param.phase));
}

std::vector<Injection> everyFaultAtEveryPhase() {
  std::vector<Injection> all;
  for (int k = 0; k < sim::kPlantFaultCount; ++k) {
    for (int b = 0; b < behaviors::kBehaviorCount; ++b) {
      all.push_back({static_cast<PlantFault>(k), static_cast<BehaviorId>(b)});
    }
  }
  return all;
}

class FaultAtPhase : public ::testing::TestWithParam<Injection> {};

TEST_P(FaultAtPhase, MakesTheRobotSafeLatchesAndRecoversOnlyThroughTheOperator) {
  const Injection inj = GetParam();
  test::SimRun run(shortStrip({{inj.kind, 1, inj.phase, seconds(10)}}));
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(2)));
  const auto& injections = run.robot().injections();
  ASSERT_EQ(injections.size(), 1u) << "the phase was never entered in cut 1";
  const auto& violations = run.robot().monitor().violations();
  ASSERT_TRUE(violations.empty()) << violations.front().what;

  const auto& faults = run.robot().faults();
  if (alwaysHazard(inj.kind) || (inj.kind == PlantFault::FlameLoss &&
                                 (inj.phase == BehaviorId::Preheating4Cutting ||
                                  inj.phase == BehaviorId::SettingCuttingParameter ||
                                  inj.phase == BehaviorId::SetFinishingPosition4Cutting))) {
    ASSERT_FALSE(faults.empty()) << "nothing latched";
    // The supervisor's rule latches (a behavior's guard may have latched in the same tick).
    const auto it = std::find_if(faults.begin(), faults.end(), [&](const sim::FaultRecord& r) {
      return r.cause == expectedCause(inj.kind);
    });
    ASSERT_NE(it, faults.end()) << "first latched: " << faults.front().detail;
    const sim::FaultRecord& f = *it;
    EXPECT_EQ(f.latched, faults.front().latched) << f.detail;
    // Latched in the tick the hazard appeared (the plant reacts to the injection at once).
    EXPECT_LE(core::toSeconds(f.latched - f.onset) * 1000.0, 10.0) << f.detail;
    ASSERT_TRUE(f.valves_closed_after_ms.has_value());
    EXPECT_LE(*f.valves_closed_after_ms, 20.0);
  }
  if (faults.empty()) {
    // The fault had nothing to act on here (a flame loss with the torch out, an obstacle while
    // standing): the strip is finished as if nothing happened.
    EXPECT_EQ(run.controller().status(), ProcedureStatus::Finished);
    return;
  }
  for (const sim::FaultRecord& f : faults) {
    ASSERT_TRUE(f.valves_closed_after_ms.has_value()) << f.detail;
    EXPECT_LE(*f.valves_closed_after_ms - core::toSeconds(f.latched - f.onset) * 1000.0, 10.0)
        << "valves closed later than one tick after the latch: " << f.detail;
  }
  ASSERT_NE(run.controller().status(), ProcedureStatus::Finished);

  // Nothing restarts by itself: ten minutes later it still stands, torch out.
  run.setOperator(false);
  run.runFor(seconds(3));  // valves travel, the drive brakes
  ASSERT_FALSE(run.runUntil(
      [&] { return run.plant().truth().gas_flowing || run.plant().truth().base_moving; },
      minutes(10)));
  EXPECT_TRUE(run.controller().supervisor().faulted());
  EXPECT_FALSE(run.controller().supervisor().faults().empty());

  if (run.controller().status() == ProcedureStatus::Refused) return;
  // The hazard has long gone: reset, resume, and the strip is finished.
  const core::CommandAck reset = run.send(core::CommandKind::Reset);
  ASSERT_EQ(reset.result, core::AckResult::Accepted) << reset.reason;
  run.tick();
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Halted);  // reset alone restarts nothing
  const core::CommandAck resume = run.send(core::CommandKind::Resume);
  ASSERT_EQ(resume.result, core::AckResult::Accepted) << resume.reason;
  run.setOperator(true);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(2)));
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Finished)
      << run.controller().supervisor().history().back().detail;
  const auto& kerfs = run.plant().kerfs();
  ASSERT_EQ(kerfs.size(), 2u);
  for (const sim::Kerf& k : kerfs) {
    EXPECT_TRUE(k.through(run.plant().strip())) << k.from_y_m << " .. " << k.to_y_m;
  }
  EXPECT_TRUE(run.robot().monitor().violations().empty())
      << run.robot().monitor().violations().front().what;
}

INSTANTIATE_TEST_SUITE_P(EveryFaultEveryPhase, FaultAtPhase,
                         ::testing::ValuesIn(everyFaultAtEveryPhase()), nameOf);

TEST(Safety, ACommandThatDoesNotApplyIsRejectedWithTheReasonAndChangesNothing) {
  test::SimRun run(shortStrip());
  run.setOperator(false);
  for (const core::CommandKind kind :
       {core::CommandKind::ReleaseMove, core::CommandKind::MovingForward, core::CommandKind::Pause,
        core::CommandKind::Resume, core::CommandKind::Abort, core::CommandKind::Reset}) {
    const core::CommandAck ack = run.send(kind);
    EXPECT_EQ(ack.result, core::AckResult::Rejected) << core::commandKindName(kind);
    EXPECT_FALSE(ack.reason.empty());
  }
  EXPECT_EQ(run.controller().mode(), behaviors::Mode::Idle);
  EXPECT_EQ(run.controller().status(), ProcedureStatus::NotStarted);
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  // The move to the first cut is the robot's own (confirm each move is off): release-move is
  // refused, naming the policy, and the robot reaches preheat without anyone's word.
  const core::CommandAck release = run.send(core::CommandKind::ReleaseMove);
  EXPECT_EQ(release.result, core::AckResult::Rejected);
  EXPECT_NE(release.reason.find("confirm each move is off"), std::string::npos) << release.reason;
  ASSERT_TRUE(run.runUntil(
      [&] { return run.controller().behavior() == BehaviorId::Preheating4Cutting; }, minutes(10)));
  // Preheating: Moving Forward before the table's preheat time is refused, naming the time.
  const core::CommandAck early = run.send(core::CommandKind::MovingForward);
  EXPECT_EQ(early.result, core::AckResult::Rejected);
  EXPECT_NE(early.reason.find("preheating"), std::string::npos) << early.reason;
  EXPECT_FALSE(run.controller().data().moving_forward_given);
  // A lit torch cannot pause, and manual mode is refused while the procedure runs.
  const core::CommandAck pause = run.send(core::CommandKind::Pause);
  EXPECT_EQ(pause.result, core::AckResult::Rejected);
  EXPECT_NE(pause.reason.find("torch"), std::string::npos) << pause.reason;
  EXPECT_EQ(run.send(core::CommandKind::ManualMode).result, core::AckResult::Rejected);
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Running);
  // Abort puts the torch out.
  ASSERT_EQ(run.send(core::CommandKind::Abort).result, core::AckResult::Accepted);
  run.runFor(seconds(1));
  EXPECT_FALSE(run.plant().truth().gas_flowing);
  EXPECT_FALSE(run.plant().truth().flame_lit);
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

// Starts the procedure with nobody answering, and runs until the robot asks for Moving Forward
// after the first cut's preheat.
::testing::AssertionResult startWithNoOperatorUntilAskedForMovingForward(test::SimRun& run) {
  run.setOperator(false);
  if (run.send(core::CommandKind::AutonomousMode).result != core::AckResult::Accepted) {
    return ::testing::AssertionFailure() << "autonomous mode refused";
  }
  if (!run.runUntil(
          [&] { return run.controller().data().awaiting == behaviors::Awaiting::MovingForward; },
          minutes(20))) {
    return ::testing::AssertionFailure() << "the robot never asked for Moving Forward";
  }
  return ::testing::AssertionSuccess();
}

TEST(Safety, MovingForwardAfterPreheatIsTheOnlyWordTheRobotNeedsForACut) {
  // The source: the move to each cutting position is autonomous (MovingNextCuttingPosition),
  // and the one human act of a cut is "Moving Forward" once the preheat is judged right.
  test::SimRun run(shortStrip());
  ASSERT_TRUE(startWithNoOperatorUntilAskedForMovingForward(run));
  EXPECT_EQ(run.controller().behavior(), BehaviorId::Preheating4Cutting);
  EXPECT_FALSE(run.plant().truth().cutting_oxygen);
  const core::CommandAck go = run.send(core::CommandKind::MovingForward);
  ASSERT_EQ(go.result, core::AckResult::Accepted) << go.reason;
  ASSERT_TRUE(run.runUntil([&] { return run.plant().truth().cutting_oxygen; }, minutes(1)));
  EXPECT_EQ(run.controller().behavior(), BehaviorId::SettingCuttingParameter);
  // The cut done, the robot drives on to the next cut by itself.
  ASSERT_TRUE(run.runUntil(
      [&] {
        return run.controller().data().cut_index == 1 &&
               run.controller().behavior() == BehaviorId::MovingNextCuttingPosition &&
               run.plant().truth().drive_speed_mps > 0.2;
      },
      minutes(30)));
  EXPECT_FALSE(run.controller().state(run.now()).confirm_each_move);
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

// The order and the roles the source fixes (000, sections 3.1 and 5; behaviors/README.md,
// "The procedure against the source"): the torch tip is chosen from the thickness first, the
// ignition goes by Table 1's pressures, the start is found by the roller before the torch is
// lit, SettingCuttingParameter is the cut under control of boom speed and tip gap after the
// preheat, and SetFinishingPosition4Cutting finds the finishing edge.
TEST(Safety, TheCutFollowsTheSourcesOrderAndRoles) {
  const auto cut = behaviors::cutSequence();
  const auto at = [&](BehaviorId id) {
    return std::find(cut.begin(), cut.end(), id) - cut.begin();
  };
  EXPECT_LT(at(BehaviorId::MeasureDepthOfPoorStrip), at(BehaviorId::SetStartingPosition4Cutting));
  EXPECT_LT(at(BehaviorId::SetStartingPosition4Cutting), at(BehaviorId::StartFiring));
  EXPECT_LT(at(BehaviorId::StartFiring), at(BehaviorId::Preheating4Cutting));
  EXPECT_LT(at(BehaviorId::Preheating4Cutting), at(BehaviorId::SettingCuttingParameter));
  EXPECT_LT(at(BehaviorId::SettingCuttingParameter), at(BehaviorId::SetFinishingPosition4Cutting));

  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  std::set<BehaviorId> tip_turned, master_opened, lit, boom_cut, edge_felt;
  bool master_before = false;
  bool lit_before = false;
  bool roller_before = false;
  bool tip_before = false;
  ASSERT_TRUE(run.runUntil(
      [&] {
        const std::optional<BehaviorId> b = run.controller().behavior();
        if (!b) return false;
        const sim::PlantTruth truth = run.plant().truth();
        const behaviors::ActuatorCommand& out = run.robot().lastOutput();
        const bool roller = run.robot().lastSensors().roller_switch.value;
        if (truth.tip_moving && !tip_before) tip_turned.insert(*b);  // where it starts to turn
        if (out.master_shutoff && !master_before) master_opened.insert(*b);
        if (truth.flame_lit && !lit_before) lit.insert(*b);
        if (truth.cutting_oxygen && truth.boom_speed_mps > 0.0) boom_cut.insert(*b);
        if (truth.cutting_oxygen && roller_before && !roller) edge_felt.insert(*b);
        master_before = out.master_shutoff;
        lit_before = truth.flame_lit;
        roller_before = roller;
        tip_before = truth.tip_moving;
        return run.controller().data().cut_index >= 1;
      },
      hours(1)));
  EXPECT_EQ(tip_turned, std::set<BehaviorId>{BehaviorId::MeasureDepthOfPoorStrip});
  EXPECT_EQ(master_opened, std::set<BehaviorId>{BehaviorId::StartFiring});
  EXPECT_EQ(lit, std::set<BehaviorId>{BehaviorId::StartFiring});
  EXPECT_EQ(boom_cut, (std::set<BehaviorId>{BehaviorId::SettingCuttingParameter,
                                            BehaviorId::SetFinishingPosition4Cutting}));
  EXPECT_EQ(edge_felt, std::set<BehaviorId>{BehaviorId::SetFinishingPosition4Cutting});
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

// The monitor's rule that the cutting oxygen opens only on the operator's Moving Forward can
// fail: an opening without a go, a second opening on one go, and a repeat's acknowledgement
// (which executed nothing) taken for a go are each seen.
TEST(Safety, TheMonitorSeesTheCuttingOxygenOpenWithoutAMovingForward) {
  const sim::SimulatedRobotOptions o = shortStrip();
  const behaviors::Controller controller(o.controller, behaviors::CuttingTables::standard());
  const sim::CuttingPlant plant(o.plant, core::SteadyTime{});
  behaviors::ActuatorCommand open;
  open.cutting_oxygen_valve = true;
  const behaviors::ActuatorCommand shut;
  const core::SteadyTime t{};
  const auto opened_without = [](const sim::InvariantMonitor& m) {
    return std::count_if(m.violations().begin(), m.violations().end(), [](const auto& v) {
      return v.what == "the cutting oxygen opened without the operator's Moving Forward";
    });
  };
  const core::OperatorCommand go{"st#1", "st", 1, core::CommandKind::MovingForward, 0};
  core::CommandAck accepted{"st#1", "st", 1, core::AckResult::Accepted, {}, 0};

  sim::InvariantMonitor without;
  without.observe(controller, plant, open, true, t);
  EXPECT_EQ(opened_without(without), 1);

  sim::InvariantMonitor with;
  with.onCommand(go, accepted);
  with.observe(controller, plant, open, true, t);
  EXPECT_EQ(opened_without(with), 0);
  with.observe(controller, plant, shut, true, t);
  with.observe(controller, plant, open, true, t);  // the same go, used again
  EXPECT_EQ(opened_without(with), 1);

  sim::InvariantMonitor repeat;
  accepted.duplicate = true;
  repeat.onCommand(go, accepted);
  repeat.observe(controller, plant, open, true, t);
  EXPECT_EQ(opened_without(repeat), 1);
}

// A Moving Forward so late that the wait's timeout latches before a step could use it is refused
// (it would be answered "cutting oxygen opens" and then put the torch out); one a little
// earlier is taken.
TEST(Safety, AMovingForwardInTheWaitsLastMomentIsRefusedNotAnsweredThenTimedOut) {
  for (const bool too_late : {true, false}) {
    test::SimRun run(shortStrip());
    ASSERT_TRUE(startWithNoOperatorUntilAskedForMovingForward(run));
    const double timeout_s = run.controller().state(run.now()).step_timeout_s;
    const double left_s = too_late ? 0.15 : 0.5;
    run.runUntil(
        [&] { return run.controller().state(run.now()).step_elapsed_s >= timeout_s - left_s; },
        minutes(10));
    const core::CommandAck go = run.send(core::CommandKind::MovingForward);
    if (too_late) {
      EXPECT_EQ(go.result, core::AckResult::Rejected);
      EXPECT_NE(go.reason.find("too late"), std::string::npos) << go.reason;
      run.runFor(seconds(1));
      EXPECT_TRUE(run.controller().supervisor().faulted()) << "the wait timed out";
      EXPECT_FALSE(run.plant().truth().cutting_oxygen);
    } else {
      ASSERT_EQ(go.result, core::AckResult::Accepted) << go.reason;
      EXPECT_TRUE(run.runUntil([&] { return run.plant().truth().cutting_oxygen; }, seconds(5)));
      EXPECT_FALSE(run.controller().supervisor().faulted());
    }
  }
}

TEST(Safety, ConfirmEachMoveHoldsTheRobotUntilTheOperatorReleasesTheMove) {
  sim::SimulatedRobotOptions options = shortStrip();
  options.controller.procedure.confirm_each_move = true;
  test::SimRun run(options);
  run.setOperator(false);
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil(
      [&] { return run.controller().data().awaiting == behaviors::Awaiting::ReleaseMove; },
      minutes(10)));
  EXPECT_EQ(run.controller().behavior(), BehaviorId::MovingNextCuttingPosition);
  EXPECT_TRUE(run.controller().state(run.now()).confirm_each_move);
  run.runFor(seconds(2));  // any motion of the alignment brakes to a stop
  const double x = run.plant().truePose().x_m;
  run.runFor(minutes(30));  // no timeout: the robot waits for a person as long as it takes
  EXPECT_NEAR(run.plant().truePose().x_m, x, 1e-6);
  EXPECT_EQ(run.controller().data().awaiting, behaviors::Awaiting::ReleaseMove);
  EXPECT_FALSE(run.controller().supervisor().faulted());
  // Moving Forward answers the preheat, not the move: refused, and nothing changes.
  EXPECT_EQ(run.send(core::CommandKind::MovingForward).result, core::AckResult::Rejected);
  EXPECT_EQ(run.controller().data().awaiting, behaviors::Awaiting::ReleaseMove);
  const core::CommandAck release = run.send(core::CommandKind::ReleaseMove);
  ASSERT_EQ(release.result, core::AckResult::Accepted) << release.reason;
  ASSERT_TRUE(run.runUntil([&] { return run.plant().truth().drive_speed_mps > 0.2; }, minutes(1)));
  // A fault on the way, its reset and the resume: the release was for the move the fault
  // stopped; the resumed move waits for a new one.
  run.plant().inject(sim::PlantFault::EmergencyStop, seconds(1), run.now());
  ASSERT_TRUE(run.runUntil([&] { return run.controller().supervisor().faulted(); }, seconds(1)));
  run.runFor(seconds(5));
  ASSERT_EQ(run.send(core::CommandKind::Reset).result, core::AckResult::Accepted);
  ASSERT_EQ(run.send(core::CommandKind::Resume).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil(
      [&] { return run.controller().data().awaiting == behaviors::Awaiting::ReleaseMove; },
      minutes(2)));
  const double stopped_at = run.plant().truePose().x_m;
  run.runFor(minutes(5));
  EXPECT_NEAR(run.plant().truePose().x_m, stopped_at, 1e-6) << "drove on an old release";
  ASSERT_EQ(run.send(core::CommandKind::ReleaseMove).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.plant().truth().drive_speed_mps > 0.2; }, minutes(1)));
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

TEST(Safety, NothingStartsWithoutTheStationsHeartbeat) {
  test::SimRun run(shortStrip());
  run.tick(/*link_ok=*/false);
  const core::CommandAck ack = run.send(core::CommandKind::AutonomousMode);
  EXPECT_EQ(ack.result, core::AckResult::Rejected);
  EXPECT_NE(ack.reason.find("heartbeat"), std::string::npos) << ack.reason;
  EXPECT_EQ(run.send(core::CommandKind::ManualMode).result, core::AckResult::Rejected);
  EXPECT_EQ(run.controller().mode(), behaviors::Mode::Idle);
  run.tick(true);
  EXPECT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
}

// Starts the procedure and runs it until the robot drives towards its first cut.
::testing::AssertionResult startAndDriveToTheFirstCut(test::SimRun& run) {
  if (run.send(core::CommandKind::AutonomousMode).result != core::AckResult::Accepted) {
    return ::testing::AssertionFailure() << "autonomous mode refused";
  }
  if (!run.runUntil(
          [&] {
            return run.controller().behavior() == BehaviorId::MovingNextCuttingPosition &&
                   run.plant().truth().drive_speed_mps > 0.2;
          },
          minutes(5))) {
    return ::testing::AssertionFailure() << "the robot never drove to its first cut";
  }
  return ::testing::AssertionSuccess();
}

TEST(Safety, PauseStopsTravelAndFreezesTheTimersUntilResume) {
  test::SimRun run(shortStrip(), seconds(1));
  ASSERT_TRUE(startAndDriveToTheFirstCut(run));
  ASSERT_EQ(run.send(core::CommandKind::Pause).result, core::AckResult::Accepted);
  const double x = run.plant().truePose().x_m;
  run.runFor(minutes(20));  // far beyond the drive's timeout: paused time does not count
  EXPECT_LT(run.plant().truePose().x_m - x, 0.2);  // braked from 0.25 m/s at 0.5 m/s^2
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Paused);
  EXPECT_FALSE(run.controller().supervisor().faulted());
  ASSERT_EQ(run.send(core::CommandKind::Resume).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(2)));
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Finished);
}

// A flame sensor that never sees the flame: every ignition fails. Each reset and resume may
// try again (after the purge) until the third failure; the fourth attempt is locked out in the
// tick the LPG would open, a reset does not clear it, and only an abort lets a reset through.
TEST(Safety, RepeatedIgnitionFailuresLockOutAfterThreeAttemptsUntilAnAbort) {
  test::SimRun run(
      shortStrip({{PlantFault::FlameSensorClogged, 1, BehaviorId::StartFiring, hours(2)}}),
      seconds(1));
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  const auto faulted = [&] { return run.controller().supervisor().faulted(); };
  for (int attempt = 1; attempt <= 3; ++attempt) {
    ASSERT_TRUE(run.runUntil(faulted, minutes(30))) << "attempt " << attempt;
    const behaviors::Fault f = run.controller().supervisor().faults().front();
    EXPECT_EQ(f.cause, FaultCause::IgnitionFailed) << "attempt " << attempt << ": " << f.detail;
    EXPECT_EQ(run.controller().supervisor().ignitionAttempts(), attempt);
    run.runFor(seconds(2));
    const core::CommandAck reset = run.send(core::CommandKind::Reset);
    ASSERT_EQ(reset.result, core::AckResult::Accepted) << reset.reason;
    ASSERT_EQ(run.send(core::CommandKind::Resume).result, core::AckResult::Accepted);
  }
  ASSERT_TRUE(run.runUntil(faulted, minutes(30)));
  const behaviors::Fault lockout = run.controller().supervisor().faults().front();
  EXPECT_EQ(lockout.cause, FaultCause::IgnitionLockout) << lockout.detail;
  EXPECT_FALSE(run.robot().lastOutput().lpg_valve) << "the fourth attempt opened the gas";
  run.runFor(seconds(1));
  EXPECT_FALSE(run.plant().truth().gas_flowing);
  // A reset does not clear it, not even much later.
  run.runFor(minutes(5));
  const core::CommandAck refused = run.send(core::CommandKind::Reset);
  EXPECT_EQ(refused.result, core::AckResult::Rejected);
  EXPECT_NE(refused.reason.find("locked out"), std::string::npos) << refused.reason;
  EXPECT_TRUE(faulted());
  // Abort, then a reset clears it.
  ASSERT_EQ(run.send(core::CommandKind::Abort).result, core::AckResult::Accepted);
  const core::CommandAck reset = run.send(core::CommandKind::Reset);
  EXPECT_EQ(reset.result, core::AckResult::Accepted) << reset.reason;
  EXPECT_FALSE(faulted());
  const auto& monitor_violations = run.robot().monitor().violations();
  EXPECT_TRUE(monitor_violations.empty()) << monitor_violations.front().what;
}

TEST(Safety, ADuplicatedOrReplayedCommandIsNotExecutedTwice) {
  test::SimRun run(shortStrip(), seconds(1));
  ASSERT_TRUE(startAndDriveToTheFirstCut(run));
  const core::OperatorCommand pause{"st#100", "st", 100, core::CommandKind::Pause, 0};
  const core::CommandAck first = run.robot().handle(pause, run.now());
  ASSERT_EQ(first.result, core::AckResult::Accepted);
  EXPECT_FALSE(first.duplicate);
  // The same command again (a duplicate on the network): recognised, not executed, and
  // answered with the original acknowledgement.
  const core::CommandAck again = run.robot().handle(pause, run.now());
  EXPECT_TRUE(again.duplicate);
  EXPECT_EQ(again.result, first.result);
  EXPECT_EQ(again.reason, first.reason);
  EXPECT_EQ(again.robot_ns, first.robot_ns);
  const core::OperatorCommand resume{"st#101", "st", 101, core::CommandKind::Resume, 0};
  ASSERT_EQ(run.robot().handle(resume, run.now()).result, core::AckResult::Accepted);
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Running);
  // The old Pause replayed later: still recognised (seq 100 <= 101), the robot keeps going.
  const core::CommandAck replay = run.robot().handle(pause, run.now());
  EXPECT_TRUE(replay.duplicate);
  EXPECT_EQ(replay.result, core::AckResult::Rejected);
  EXPECT_NE(replay.reason.find("seq 100, last accepted 101"), std::string::npos) << replay.reason;
  run.runFor(seconds(2));
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Running);
  // Another origin's numbering is its own.
  const core::OperatorCommand other{"other#1", "other", 1, core::CommandKind::Pause, 0};
  EXPECT_FALSE(run.robot().handle(other, run.now()).duplicate);
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Paused);
}

// The robot remembers the last accepted command of at most 256 origins. A crowd of new origins
// makes it forget the one silent longest, never a station that keeps commanding: that
// station's old command replayed after the crowd is still recognised.
TEST(Safety, ACrowdOfNewOriginsDoesNotMakeTheRobotForgetAStationThatKeepsCommanding) {
  test::SimRun run(shortStrip(), seconds(1));
  ASSERT_TRUE(startAndDriveToTheFirstCut(run));
  std::uint32_t st_seq = 100;
  const auto st = [&](core::CommandKind kind) {
    ++st_seq;
    return run.robot().handle({"st#" + std::to_string(st_seq), "st", st_seq, kind, 0}, run.now());
  };
  ASSERT_EQ(st(core::CommandKind::Pause).result, core::AckResult::Accepted);
  const core::OperatorCommand old_resume{"st#102", "st", 102, core::CommandKind::Resume, 0};
  ASSERT_EQ(run.robot().handle(old_resume, run.now()).result, core::AckResult::Accepted);
  st_seq = 102;
  for (int i = 0; i < 600; ++i) {
    const std::string origin = "crowd-" + std::to_string(i);
    const core::CommandKind kind =
        i % 2 == 0 ? core::CommandKind::Pause : core::CommandKind::Resume;
    ASSERT_EQ(run.robot().handle({origin + "#1", origin, 1, kind, 0}, run.now()).result,
              core::AckResult::Accepted);
    if (i % 100 == 99 && i < 400) {  // the station commands now and then, last 200 ago
      ASSERT_EQ(st(core::CommandKind::Pause).result, core::AckResult::Accepted);
      ASSERT_EQ(st(core::CommandKind::Resume).result, core::AckResult::Accepted);
    }
  }
  ASSERT_EQ(run.controller().status(), ProcedureStatus::Running);
  // Its Resume of long ago, replayed: still an old command of an origin the robot remembers.
  const core::CommandAck replay = run.robot().handle(old_resume, run.now());
  EXPECT_TRUE(replay.duplicate) << replay.reason;
  EXPECT_NE(replay.reason.find("seq 102, last accepted 110"), std::string::npos) << replay.reason;
  // The first of the crowd, silent longest, is forgotten: its number counts afresh.
  EXPECT_FALSE(run.robot()
                   .handle({"crowd-0#1", "crowd-0", 1, core::CommandKind::Resume, 0}, run.now())
                   .duplicate);
}

TEST(Safety, ARefusedCommandConsumesNoSequenceNumber) {
  // A command numbered 4294967295 that is refused (here: moving-forward while nothing
  // preheats) must not make every later command of its origin look like a replay.
  test::SimRun run(shortStrip(), seconds(1));
  ASSERT_TRUE(startAndDriveToTheFirstCut(run));
  const core::OperatorCommand huge{"st#4294967295", "st", 4294967295U,
                                   core::CommandKind::MovingForward, 0};
  const core::CommandAck refused = run.robot().handle(huge, run.now());
  ASSERT_EQ(refused.result, core::AckResult::Rejected) << refused.reason;
  EXPECT_FALSE(refused.duplicate);
  const core::OperatorCommand pause{"st#2", "st", 2, core::CommandKind::Pause, 0};
  const core::CommandAck paused = run.robot().handle(pause, run.now());
  EXPECT_FALSE(paused.duplicate) << paused.reason;
  EXPECT_EQ(paused.result, core::AckResult::Accepted) << paused.reason;
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Paused);
}

TEST(Teleoperation, DrivesWithinLimitsOnlyWhileTheDeadmanIsHeldAndStopsOnSilence) {
  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::ManualMode).result, core::AckResult::Accepted);
  core::TeleopCommand t{"op", 1, true, 2.0, 0.0, 0.0, 0};  // asks for 2 m/s
  double top = 0.0;
  for (int i = 0; i < 300; ++i) {  // 3 s at 100 Hz, a fresh sample every 50 ms
    if (i % 5 == 0) {
      ++t.seq;
      ASSERT_TRUE(run.robot().teleop(t, run.now()));
    }
    run.tick();
    top = std::max(top, run.plant().truth().drive_speed_mps);
  }
  EXPECT_NEAR(top, run.controller().options().teleop_max_drive_mps, 0.01);  // clamped
  // Silence: no sample for 200 ms of robot time -> the drive is commanded to stop.
  run.runFor(std::chrono::milliseconds(250));
  EXPECT_LT(run.robot().lastOutput().drive_speed_mps, top);
  run.runFor(seconds(2));
  EXPECT_LT(std::abs(run.plant().truth().drive_speed_mps), 0.001);
  // An explicit release of the deadman: the drive is commanded to stop at the next tick.
  t.deadman = true;
  for (int i = 0; i < 200; ++i) {
    if (i % 5 == 0) {
      ++t.seq;
      (void)run.robot().teleop(t, run.now());
    }
    run.tick();
  }
  ASSERT_GT(run.plant().truth().drive_speed_mps, 0.2);
  t.deadman = false;
  ++t.seq;
  ASSERT_TRUE(run.robot().teleop(t, run.now()));
  run.tick();
  EXPECT_EQ(run.robot().lastOutput().drive_speed_mps, 0.0);
  run.runFor(seconds(2));
  EXPECT_LT(std::abs(run.plant().truth().drive_speed_mps), 0.001);
  // The torch never ignites in manual mode, and teleop is ignored outside it.
  EXPECT_FALSE(run.plant().truth().gas_flowing);
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  EXPECT_FALSE(run.robot().teleop(t, run.now()));
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

TEST(Teleoperation, AResetNeverStartsMotionEvenWithTheDeadmanStillHeld) {
  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::ManualMode).result, core::AckResult::Accepted);
  core::TeleopCommand t{"op", 1, true, 0.3, 0.05, 0.0, 0};
  const auto holdFor = [&](int ticks, bool deadman) {
    double top = 0.0;
    t.deadman = deadman;
    for (int i = 0; i < ticks; ++i) {
      if (i % 5 == 0) {
        ++t.seq;
        (void)run.robot().teleop(t, run.now());
      }
      run.tick();
      top = std::max(top, std::abs(run.robot().lastOutput().drive_speed_mps) +
                              std::abs(run.robot().lastOutput().boom_speed_mps));
    }
    return top;
  };
  ASSERT_GT(holdFor(100, true), 0.2);
  // An emergency stop while driving, the deadman still held.
  run.plant().inject(sim::PlantFault::EmergencyStop, std::chrono::milliseconds(300), run.now());
  (void)holdFor(100, true);
  ASSERT_TRUE(run.controller().supervisor().faulted());
  // Reset with the deadman held the whole time: nothing moves, not in the tick after the reset
  // and not in the next second.
  ASSERT_EQ(run.send(core::CommandKind::Reset).result, core::AckResult::Accepted);
  EXPECT_FALSE(run.controller().supervisor().faulted());
  EXPECT_EQ(holdFor(100, true), 0.0) << "the reset started motion";
  EXPECT_FALSE(run.controller().state(run.now()).deadman_held);
  // Released and pressed again: the drive ramps up from zero within the acceleration limit.
  (void)holdFor(5, false);
  t.deadman = true;
  ++t.seq;
  ASSERT_TRUE(run.robot().teleop(t, run.now()));
  run.tick();
  const double first = run.robot().lastOutput().drive_speed_mps;
  EXPECT_GT(first, 0.0);
  EXPECT_LE(first, run.controller().options().teleop_max_accel_mps2 * 0.0101);
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

// An emergency stop while the tip turret turns, and one while the igniter arm travels: from the
// plant's next step nothing moves (the motors lose their power), and the invariant monitor,
// which now watches the tip and the arm too, sees no breach.
TEST(Safety, AnEmergencyStopWhileTheTipTurnsOrTheIgniterTravelsStopsThemAtOnce) {
  for (const bool igniter : {false, true}) {
    SCOPED_TRACE(igniter ? "igniter arm travelling" : "tip turret turning");
    test::SimRun run(test::robotOptions(20.0, 0.12, 5.0));
    ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
    ASSERT_TRUE(run.runUntil(
        [&] {
          const sim::PlantTruth t = run.plant().truth();
          return igniter ? t.igniter_moving : t.tip_moving;
        },
        std::chrono::minutes(3)))
        << "the procedure never moved the " << (igniter ? "igniter arm" : "tip");
    run.plant().inject(sim::PlantFault::EmergencyStop, seconds(3), run.now());
    run.tick();  // the stop latches; the safe command is written
    ASSERT_TRUE(run.controller().supervisor().faulted());
    EXPECT_FALSE(run.robot().lastOutput().drive_enable);
    run.tick();  // the plant's first step under it
    const double tip = run.robot().lastSensors().torch_tip_angle_rad.value;
    const bool arm_out = run.robot().lastSensors().igniter_arm_out.value;
    const bool arm_home = run.robot().lastSensors().igniter_arm_home.value;
    for (int i = 0; i < 100; ++i) {
      run.tick();
      const sim::PlantTruth t = run.plant().truth();
      ASSERT_FALSE(t.tip_moving || t.igniter_moving || t.any_motion) << "tick " << i;
    }
    EXPECT_DOUBLE_EQ(run.robot().lastSensors().torch_tip_angle_rad.value, tip);
    EXPECT_EQ(run.robot().lastSensors().igniter_arm_out.value, arm_out);
    EXPECT_EQ(run.robot().lastSensors().igniter_arm_home.value, arm_home);
    EXPECT_TRUE(run.robot().monitor().violations().empty())
        << run.robot().monitor().violations().front().what;
  }
}

// The monitor is a check, not a tautology: outputs that break the new rules are reported.
TEST(Safety, TheInvariantMonitorReportsPowerAfterAStopAndMotionAfterAReset) {
  test::SimRun run(shortStrip());
  run.plant().inject(sim::PlantFault::EmergencyStop, seconds(1), run.now());
  run.tick();
  ASSERT_TRUE(run.controller().supervisor().faulted());
  sim::InvariantMonitor monitor;
  behaviors::ActuatorCommand powered;
  powered.drive_enable = true;
  monitor.observe(run.controller(), run.plant(), powered, true, run.now());
  ASSERT_EQ(monitor.violations().size(), 1U);
  EXPECT_EQ(monitor.violations().front().what,
            "motor power or motion was commanded after an emergency stop");

  // A category-1 stop (the base tilted) whose power is kept past the bound.
  test::SimRun cat1(shortStrip());
  cat1.plant().inject(sim::PlantFault::Tilt, seconds(10), cat1.now());
  ASSERT_TRUE(cat1.runUntil([&] { return cat1.controller().supervisor().faulted(); }, seconds(5)));
  sim::InvariantMonitor late;
  for (int i = 0; i < 300; ++i) {
    late.observe(cat1.controller(), cat1.plant(), powered, true, cat1.now());
    cat1.tick();
  }
  ASSERT_FALSE(late.violations().empty());
  EXPECT_EQ(late.violations().front().what, "drive power was not removed after a category-1 stop");
  EXPECT_FALSE(cat1.robot().lastOutput().drive_enable) << "the supervisor itself removed it";

  // Motion in the tick after an accepted reset.
  sim::InvariantMonitor after_reset;
  after_reset.onCommand({"op#9", "op", 9, core::CommandKind::Reset, 0},
                        {"op#9", "op", 9, core::AckResult::Accepted, "", 0});
  behaviors::ActuatorCommand moving;
  moving.drive_enable = true;
  moving.drive_speed_mps = 0.1;
  test::SimRun idle(shortStrip());
  after_reset.observe(idle.controller(), idle.plant(), moving, true, idle.now());
  ASSERT_EQ(after_reset.violations().size(), 1U);
  EXPECT_EQ(after_reset.violations().front().what,
            "motion was commanded in the tick after a reset");
}

core::CommandAck sendAs(test::SimRun& run, const std::string& sender, std::uint32_t seq,
                        core::CommandKind kind) {
  return run.robot().handle({sender + "#" + std::to_string(seq), sender, seq, kind, 0}, run.now());
}

TEST(Teleoperation, OneStationHoldsControlAndHandsItOverOnlyExplicitly) {
  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::ManualMode).result, core::AckResult::Accepted);
  EXPECT_EQ(run.controller().controlHolder(), "op");
  core::TeleopCommand mine{"op", 1, true, 0.2, 0.0, 0.0, 0};
  core::TeleopCommand theirs{"other", 1, true, -0.2, 0.0, 0.0, 0};
  // Another station's samples are not obeyed while op holds control.
  for (int i = 0; i < 50; ++i) {
    if (i % 5 == 0) {
      ++mine.seq;
      ++theirs.seq;
      EXPECT_TRUE(run.robot().teleop(mine, run.now()));
      EXPECT_FALSE(run.robot().teleop(theirs, run.now()));
    }
    run.tick();
  }
  EXPECT_GT(run.robot().lastOutput().drive_speed_mps, 0.0);
  EXPECT_EQ(run.controller().state(run.now()).teleop_ignored, 10U);
  // An older sample of the holder's (reordered on the way) is not obeyed either.
  core::TeleopCommand stale = mine;
  stale.seq = 1;
  EXPECT_FALSE(run.robot().teleop(stale, run.now()));
  // No taking control from a station that is driving.
  const core::CommandAck refused = sendAs(run, "other", 1, core::CommandKind::TakeControl);
  EXPECT_EQ(refused.result, core::AckResult::Rejected);
  EXPECT_NE(refused.reason.find("deadman held"), std::string::npos) << refused.reason;
  EXPECT_EQ(run.controller().controlHolder(), "op");
  EXPECT_EQ(sendAs(run, "other", 2, core::CommandKind::ReleaseControl).result,
            core::AckResult::Rejected);
  // op lets go; other takes control explicitly, and from then on only other is obeyed.
  mine.deadman = false;
  ++mine.seq;
  ASSERT_TRUE(run.robot().teleop(mine, run.now()));
  run.tick();
  EXPECT_EQ(run.robot().lastOutput().drive_speed_mps, 0.0);
  const core::CommandAck taken = sendAs(run, "other", 3, core::CommandKind::TakeControl);
  ASSERT_EQ(taken.result, core::AckResult::Accepted) << taken.reason;
  EXPECT_NE(taken.reason.find("from op to other"), std::string::npos) << taken.reason;
  EXPECT_EQ(run.controller().controlHolder(), "other");
  mine.deadman = true;
  for (int i = 0; i < 50; ++i) {
    if (i % 5 == 0) {
      ++mine.seq;
      ++theirs.seq;
      EXPECT_FALSE(run.robot().teleop(mine, run.now()));
      EXPECT_TRUE(run.robot().teleop(theirs, run.now()));
    }
    run.tick();
  }
  EXPECT_LT(run.robot().lastOutput().drive_speed_mps, 0.0);  // other's direction
  // The holder releases: motion stops and nobody's samples are obeyed until one takes control.
  ASSERT_EQ(sendAs(run, "other", 4, core::CommandKind::ReleaseControl).result,
            core::AckResult::Accepted);
  EXPECT_EQ(run.controller().controlHolder(), "");
  ++theirs.seq;
  EXPECT_FALSE(run.robot().teleop(theirs, run.now()));
  run.tick();
  EXPECT_EQ(run.robot().lastOutput().drive_speed_mps, 0.0);
  EXPECT_NE(run.controller().blocker(core::CommandKind::ReleaseControl), "");
  // Leaving manual mode ends control.
  ASSERT_EQ(sendAs(run, "third", 1, core::CommandKind::TakeControl).result,
            core::AckResult::Accepted);
  const core::CommandAck ended = run.send(core::CommandKind::Abort);
  ASSERT_EQ(ended.result, core::AckResult::Accepted) << ended.reason;
  EXPECT_EQ(run.controller().mode(), behaviors::Mode::Idle);
  EXPECT_EQ(run.controller().controlHolder(), "");
  EXPECT_NE(run.controller().blocker(core::CommandKind::TakeControl), "");
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

// Fault injection: drive by hand with jittered samples, then release the deadman or go
// silent at a random moment; the drive command must be zero within 250 ms of robot time in
// every trial, and never drop while fresh samples keep coming.
TEST(Teleoperation, ReleaseOrSilenceStopsTheDriveWithin250msInEveryTrial) {
  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::ManualMode).result, core::AckResult::Accepted);
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<int> hold_ms(300, 1500);
  std::uniform_int_distribution<int> gap_ms(30, 70);  // about 20 Hz with jitter
  core::TeleopCommand t{"op", 0, true, 0.0, 0.0, 0.0, 0};
  constexpr int kTrials = 400;
  core::Duration worst_release{0};
  core::Duration worst_silence{0};
  int releases = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    t.deadman = true;
    t.drive_mps = trial % 2 == 0 ? 0.3 : -0.3;  // back and forth along the fence
    const core::SteadyTime hold_end = run.now() + std::chrono::milliseconds(hold_ms(rng));
    core::SteadyTime next_sample = run.now();
    core::SteadyTime last_sample = run.now();
    bool moving = false;
    while (run.now() < hold_end) {
      if (run.now() >= next_sample) {
        ++t.seq;
        ASSERT_TRUE(run.robot().teleop(t, run.now()));
        last_sample = run.now();
        next_sample = run.now() + std::chrono::milliseconds(gap_ms(rng));
      }
      run.tick();
      const double drive = run.robot().lastOutput().drive_speed_mps;
      if (moving) {
        ASSERT_NE(drive, 0.0) << "trial " << trial << ": stopped while the deadman was held";
      }
      moving = moving || drive != 0.0;
    }
    ASSERT_TRUE(moving) << "trial " << trial;
    const bool release = rng() % 2 == 0;
    core::SteadyTime fault_at = last_sample;
    if (release) {
      ++releases;
      t.deadman = false;
      ++t.seq;
      ASSERT_TRUE(run.robot().teleop(t, run.now()));
      fault_at = run.now();
    }
    core::Duration stopped_after{0};
    while (run.robot().lastOutput().drive_speed_mps != 0.0) {
      run.tick();
      stopped_after = run.now() - fault_at;
      ASSERT_LE(stopped_after, std::chrono::milliseconds(250))
          << "trial " << trial << (release ? " (release)" : " (silence)");
    }
    (release ? worst_release : worst_silence) =
        std::max(release ? worst_release : worst_silence, stopped_after);
    run.runFor(std::chrono::milliseconds(800));  // the plant brakes before the next trial
  }
  std::printf(
      "teleop fault injection: %d trials (%d releases, %d silences); worst release %.0f ms,"
      " worst silence %.0f ms (limit 250 ms)\n",
      kTrials, releases, kTrials - releases, core::toSeconds(worst_release) * 1000.0,
      core::toSeconds(worst_silence) * 1000.0);
  EXPECT_GT(releases, kTrials / 4);
  EXPECT_LT(releases, kTrials * 3 / 4);
  EXPECT_TRUE(run.robot().monitor().violations().empty());
  EXPECT_TRUE(run.controller().supervisor().faults().empty());
}

TEST(Safety, AnEmergencyStopCommandShutsTheGasAndStopsTheDriveTheMomentItArrives) {
  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.plant().truth().flame_lit; }, minutes(30)));
  // Between ticks: the answer and the plant's valves change at the same instant.
  const core::CommandAck ack = sendAs(run, "panel", 1, core::CommandKind::EmergencyStop);
  EXPECT_EQ(ack.result, core::AckResult::Accepted);
  const behaviors::ActuatorCommand& out = run.robot().lastOutput();  // what the plant was told
  EXPECT_FALSE(out.lpg_valve);
  EXPECT_FALSE(out.preheat_oxygen_valve);
  EXPECT_FALSE(out.cutting_oxygen_valve);
  EXPECT_FALSE(out.drive_enable);  // stop category 0: drive power off
  EXPECT_FALSE(out.anyMotion());
  // The valves close within their stroke time.
  EXPECT_TRUE(run.runUntil([&] { return !run.plant().truth().gas_flowing; },
                           std::chrono::milliseconds(500)));
  ASSERT_EQ(run.controller().supervisor().faults().size(), 1U);
  EXPECT_EQ(run.controller().supervisor().faults()[0].cause, FaultCause::EmergencyStop);
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Halted);
  // A repeat with the same number is still obeyed (and answered): an emergency stop is never
  // dropped as a replay.
  const core::CommandAck again = sendAs(run, "panel", 1, core::CommandKind::EmergencyStop);
  EXPECT_FALSE(again.duplicate);
  EXPECT_EQ(again.result, core::AckResult::Accepted);
  EXPECT_NE(again.reason.find("already latched"), std::string::npos);
  // It latches: nothing restarts, until a reset and a resume.
  run.runFor(seconds(30));
  EXPECT_FALSE(run.plant().truth().gas_flowing);
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Halted);
  ASSERT_EQ(run.send(core::CommandKind::Reset).result, core::AckResult::Accepted);
  EXPECT_TRUE(run.controller().supervisor().faults().empty());
  EXPECT_EQ(run.controller().status(), ProcedureStatus::Halted);
  ASSERT_EQ(run.send(core::CommandKind::Resume).result, core::AckResult::Accepted);
  EXPECT_TRUE(run.runUntil([&] { return run.controller().status() == ProcedureStatus::Finished; },
                           hours(2)));
  EXPECT_TRUE(run.robot().monitor().violations().empty());
}

TEST(Behaviors, APrimitiveActionThatCannotFinishFailsWithItsReasonAndLeavesTheTorchOut) {
  struct Case {
    const char* name;
    sim::SimulatedRobotOptions options;
    std::vector<sim::FaultSpec> faults;
    bool confirm;
    FaultCause cause;
    const char* says;
  };
  sim::SimulatedRobotOptions far = shortStrip();
  far.plant.layout.strip.min_y_m = 4.5;  // beyond the 3.8 m reach
  far.plant.layout.strip.max_y_m = 6.0;
  std::vector<Case> cases = {
      {"no edge in reach",
       far,
       {},
       true,
       FaultCause::BehaviorFailed,
       "SetStartingPosition4Cutting: no strip edge within the boom's reach"},
      {"regulator never settles",
       shortStrip(),
       {{PlantFault::PressureDrop, 1, BehaviorId::StartFiring, hours(1)}},
       true,
       FaultCause::Timeout,
       "'wait for both pressures in range' timed out after 20.0 s"},
      {"preheat never confirmed",
       shortStrip(),
       {},
       false,
       FaultCause::Timeout,
       "'wait for the operator's Moving Forward (preheat judged right)' timed out after 300.0 s"},
  };
  for (Case& k : cases) {
    k.options.faults = k.faults;
    test::SimRun run(k.options);
    ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
    bool confirmed_never = true;
    ASSERT_TRUE(run.runUntil(
        [&] {
          if (!k.confirm &&
              run.controller().data().awaiting == behaviors::Awaiting::MovingForward) {
            run.setOperator(false);
          }
          confirmed_never = confirmed_never && !run.controller().data().moving_forward_given;
          return run.robot().settled();
        },
        hours(1)))
        << k.name;
    ASSERT_FALSE(run.robot().faults().empty()) << k.name;
    EXPECT_EQ(run.robot().faults().front().cause, k.cause) << k.name;
    EXPECT_NE(run.robot().faults().front().detail.find(k.says), std::string::npos)
        << k.name << ": " << run.robot().faults().front().detail;
    run.runFor(seconds(1));
    EXPECT_FALSE(run.plant().truth().gas_flowing) << k.name;
    EXPECT_FALSE(run.plant().truth().flame_lit) << k.name;
    EXPECT_TRUE(run.robot().monitor().violations().empty()) << k.name;
  }
}

TEST(Behaviors, EveryBehaviorRunsInTheProcedureInTheSourcesOrder) {
  test::SimRun run(shortStrip());
  ASSERT_EQ(run.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  ASSERT_TRUE(run.runUntil([&] { return run.robot().settled(); }, hours(1)));
  std::vector<BehaviorId> cut1;
  for (const sim::PhaseRecord& p : run.robot().phases()) {
    if (p.cut == 1) cut1.push_back(p.behavior);
  }
  std::vector<BehaviorId> expected(behaviors::startSequence().begin(),
                                   behaviors::startSequence().end());
  expected.insert(expected.end(), behaviors::cutSequence().begin(), behaviors::cutSequence().end());
  EXPECT_EQ(cut1, expected);
  std::set<BehaviorId> seen(cut1.begin(), cut1.end());
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(behaviors::kBehaviorCount));
}

}  // namespace
}  // namespace apscr
