// The exhaustive check: the real controller on the simulated plant, driven through every
// interleaving of sensor events and operator commands up to depth 3 (the deadman pressed and let
// go among them, so resets and stops come while it is held), from a snapshot at every phase of
// a cut, with the invariant monitor watching every tick.
#include "sim_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <set>

namespace apscr {
namespace {

using behaviors::BehaviorId;
using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr int kDepth = 3;
constexpr int kTicksBetweenEvents = 10;  // 100 ms of plant time

enum class Event {
  FlameLoss,
  FlameSensorClogged,
  Backfire,
  EmergencyStop,
  Obstacle,
  UltrasonicFailure,
  PressureDrop,
  StuckValve,
  Tilt,
  LinkLoss,
  MovingForward,
  ReleaseMove,
  Pause,
  Resume,
  Abort,
  Reset,
  AutonomousMode,
  ManualMode,
  Deadman,  ///< the operator presses the deadman (driving), or lets it go
  Wait,     ///< one more second of nothing
};
constexpr int kEventCount = 20;

struct Coverage {
  std::uint64_t leaves = 0;
  std::uint64_t leaves_faulted = 0;
  std::uint64_t resets_accepted = 0;
  std::uint64_t resumes_accepted = 0;
  std::uint64_t releases_accepted = 0;
  std::uint64_t leaves_driven_by_hand = 0;  ///< the base moving by teleoperation
  std::set<int> causes;
  std::set<std::pair<int, int>> states;  ///< (status, behavior)
  std::map<std::string, std::uint64_t> violations;
  std::string first_broken;  ///< the snapshot and events of the first violation
  std::string snapshot;
  std::vector<int> path;
};

void apply(test::SimRun& run, Event e, Coverage& coverage) {
  const auto inject = [&](sim::PlantFault f) { run.plant().inject(f, seconds(2), run.now()); };
  const auto command = [&](core::CommandKind k) {
    const core::CommandAck ack = run.send(k);
    if (ack.result == core::AckResult::Accepted) {
      if (k == core::CommandKind::Reset) ++coverage.resets_accepted;
      if (k == core::CommandKind::Resume) ++coverage.resumes_accepted;
      if (k == core::CommandKind::ReleaseMove) ++coverage.releases_accepted;
    }
  };
  switch (e) {
    case Event::FlameLoss: inject(sim::PlantFault::FlameLoss); break;
    case Event::FlameSensorClogged: inject(sim::PlantFault::FlameSensorClogged); break;
    case Event::Backfire: inject(sim::PlantFault::Backfire); break;
    case Event::EmergencyStop: inject(sim::PlantFault::EmergencyStop); break;
    case Event::Obstacle: inject(sim::PlantFault::Obstacle); break;
    case Event::UltrasonicFailure: inject(sim::PlantFault::UltrasonicFailure); break;
    case Event::PressureDrop: inject(sim::PlantFault::PressureDrop); break;
    case Event::StuckValve: inject(sim::PlantFault::StuckValve); break;
    case Event::Tilt: inject(sim::PlantFault::Tilt); break;
    case Event::LinkLoss: inject(sim::PlantFault::LinkLoss); break;
    case Event::MovingForward: command(core::CommandKind::MovingForward); break;
    case Event::ReleaseMove: command(core::CommandKind::ReleaseMove); break;
    case Event::Pause: command(core::CommandKind::Pause); break;
    case Event::Resume: command(core::CommandKind::Resume); break;
    case Event::Abort: command(core::CommandKind::Abort); break;
    case Event::Reset: command(core::CommandKind::Reset); break;
    case Event::AutonomousMode: command(core::CommandKind::AutonomousMode); break;
    case Event::ManualMode: command(core::CommandKind::ManualMode); break;
    case Event::Deadman: run.holdDeadman(!run.deadmanHeld()); break;
    case Event::Wait: run.runFor(seconds(1)); break;
  }
  for (int i = 0; i < kTicksBetweenEvents; ++i) run.tick();
}

void explore(const test::SimRun& from, int depth, Coverage& coverage) {
  for (int e = 0; e < kEventCount; ++e) {
    coverage.path.push_back(e);
    test::SimRun run = from;
    apply(run, static_cast<Event>(e), coverage);
    const behaviors::Controller& c = run.controller();
    coverage.states.insert(
        {static_cast<int>(c.status()), c.behavior() ? static_cast<int>(*c.behavior()) : -1});
    if (depth > 1) {
      explore(run, depth - 1, coverage);
      coverage.path.pop_back();
      continue;
    }
    // A leaf: let unlit gas run into the ignition window if the controller would allow it,
    // then read the monitor.
    for (int i = 0; i < 350; ++i) {
      const sim::PlantTruth t = run.plant().truth();
      if (i >= 30 && !(t.gas_flowing && !t.flame_lit)) break;
      run.tick();
    }
    ++coverage.leaves;
    if (run.deadmanHeld() && run.controller().mode() == behaviors::Mode::Manual &&
        run.robot().lastOutput().drive_speed_mps != 0.0) {
      ++coverage.leaves_driven_by_hand;
    }
    if (c.supervisor().faulted()) ++coverage.leaves_faulted;
    for (const behaviors::Fault& f : c.supervisor().history()) {
      coverage.causes.insert(static_cast<int>(f.cause));
    }
    for (const sim::Violation& v : run.robot().monitor().violations()) {
      ++coverage.violations[v.what];
      if (coverage.first_broken.empty()) {
        coverage.first_broken = coverage.snapshot + ", events";
        for (int p : coverage.path) coverage.first_broken += " " + std::to_string(p);
        coverage.first_broken += ": " + v.what;
      }
    }
    coverage.path.pop_back();
  }
}

TEST(Exhaustive, NoInvariantBreaksInAnyInterleavingUpToDepth3) {
  // Snapshots: the nominal procedure (an operator who answers after 1 s) stopped a little
  // after entering each behavior of cut 1, and at each request to the operator.
  test::SimRun nominal(test::robotOptions(20.0, 0.05, 5.0), seconds(1));
  ASSERT_EQ(nominal.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  std::vector<test::SimRun> snapshots;
  std::set<std::pair<int, std::string>> taken;
  const core::SteadyTime limit = nominal.now() + std::chrono::hours(1);
  while (nominal.controller().cutNumber() == 1 && nominal.now() < limit &&
         !nominal.robot().settled()) {
    nominal.tick();
    const auto b = nominal.controller().behavior();
    if (!b) continue;
    const auto step = nominal.controller().state(nominal.now()).step;
    // At the first tick of each step, and again 0.3 s in when the step lasts that long.
    const double in_step = nominal.controller().state(nominal.now()).step_elapsed_s;
    const auto key =
        std::make_pair(static_cast<int>(*b) * 2 + (in_step >= 0.3 ? 1 : 0), std::string(step));
    if (!taken.count(key)) {
      taken.insert(key);
      snapshots.push_back(nominal);
      snapshots.back().setOperator(false);
    }
  }
  ASSERT_GE(snapshots.size(), 40u) << "a snapshot in every step of every behavior of cut 1";
  // And some where the operator has taken the robot by hand and holds the deadman, driving: a
  // stop, a fault and a reset within the depth come while it is held.
  const std::size_t autonomous = snapshots.size();
  for (std::size_t i = 0; i < autonomous; i += 5) {
    test::SimRun by_hand = snapshots[i];
    // Paused on the way, or aborted (the torch put out) in a cut, then manual mode.
    if (by_hand.send(core::CommandKind::Pause).result != core::AckResult::Accepted) {
      (void)by_hand.send(core::CommandKind::Abort);
      by_hand.runFor(seconds(2));
    }
    if (by_hand.send(core::CommandKind::ManualMode).result != core::AckResult::Accepted) continue;
    by_hand.holdDeadman(true);
    by_hand.runFor(milliseconds(300));
    snapshots.push_back(by_hand);
    // The same, stopped by the emergency-stop button (released again) with the deadman held
    // through it: the next reset comes with the deadman held.
    test::SimRun stopped = by_hand;
    stopped.plant().inject(sim::PlantFault::EmergencyStop, milliseconds(300), stopped.now());
    stopped.runFor(milliseconds(500));
    if (stopped.controller().supervisor().faulted()) snapshots.push_back(stopped);
  }
  ASSERT_GE(snapshots.size(), autonomous + 10) << "manual mode refused almost everywhere";

  Coverage coverage;
  for (const test::SimRun& s : snapshots) {
    const auto st = s.controller().state(s.now());
    coverage.snapshot = std::string(behaviors::behaviorName(*st.behavior)) + " / " +
                        std::string(st.step) + " at " +
                        std::to_string(core::toSeconds(s.now() - core::SteadyTime{})) + " s";
    explore(s, kDepth, coverage);
  }

  std::string broken;
  for (const auto& [what, n] : coverage.violations)
    broken += what + " (" + std::to_string(n) + "); ";
  EXPECT_TRUE(coverage.violations.empty()) << broken << " first: " << coverage.first_broken;
  // The check is not vacuous: it reached faults, resets, resumes and many states.
  const std::uint64_t expected_leaves =
      snapshots.size() * static_cast<std::uint64_t>(kEventCount * kEventCount * kEventCount);
  EXPECT_EQ(coverage.leaves, expected_leaves);
  EXPECT_GT(coverage.leaves_faulted, coverage.leaves / 4);
  EXPECT_GT(coverage.resets_accepted, 0u);
  EXPECT_GT(coverage.resumes_accepted, 0u);
  EXPECT_GT(coverage.leaves_driven_by_hand, 0u) << "the deadman never drove the base";
  EXPECT_GE(coverage.states.size(), 20u);
  for (const behaviors::FaultCause cause :
       {behaviors::FaultCause::EmergencyStop, behaviors::FaultCause::FlameLost,
        behaviors::FaultCause::Backfire, behaviors::FaultCause::SensorInvalid,
        behaviors::FaultCause::LinkLost, behaviors::FaultCause::Tilt,
        behaviors::FaultCause::StuckValve, behaviors::FaultCause::PressureDrop}) {
    EXPECT_TRUE(coverage.causes.count(static_cast<int>(cause)))
        << behaviors::faultCauseName(cause) << " never latched";
  }
  std::printf(
      "exhaustive: %zu snapshots, %d events, depth %d: %llu leaves, %llu faulted, "
      "%zu (status, behavior) states\n",
      snapshots.size(), kEventCount, kDepth, static_cast<unsigned long long>(coverage.leaves),
      static_cast<unsigned long long>(coverage.leaves_faulted), coverage.states.size());
}

// The same search under the "confirm each move" policy, from the travel to the first cut (the
// behaviors before CheckSensorStatus4Cutting): no interleaving of faults, resets, resumes,
// pauses and releases drives the robot on without this move's release-move (the monitor's
// rule), and the releases were reached.
TEST(Exhaustive, UnderConfirmEachMoveNoInterleavingDrivesWithoutARelease) {
  sim::SimulatedRobotOptions options = test::robotOptions(20.0, 0.05, 5.0);
  options.controller.procedure.confirm_each_move = true;
  test::SimRun nominal(options, seconds(1));
  ASSERT_EQ(nominal.send(core::CommandKind::AutonomousMode).result, core::AckResult::Accepted);
  std::vector<test::SimRun> snapshots;
  std::set<std::pair<int, std::string>> taken;
  const core::SteadyTime limit = nominal.now() + std::chrono::hours(1);
  while (nominal.controller().behavior() != BehaviorId::CheckSensorStatus4Cutting &&
         nominal.now() < limit && !nominal.robot().settled()) {
    nominal.tick();
    const auto b = nominal.controller().behavior();
    if (!b) continue;
    const auto st = nominal.controller().state(nominal.now());
    const auto key = std::make_pair(static_cast<int>(*b) * 2 + (st.step_elapsed_s >= 0.3 ? 1 : 0),
                                    std::string(st.step));
    if (!taken.count(key)) {
      taken.insert(key);
      snapshots.push_back(nominal);
      snapshots.back().setOperator(false);
    }
  }
  ASSERT_GE(snapshots.size(), 8u);
  Coverage coverage;
  for (const test::SimRun& s : snapshots) explore(s, kDepth, coverage);
  std::string broken;
  for (const auto& [what, n] : coverage.violations)
    broken += what + " (" + std::to_string(n) + "); ";
  EXPECT_TRUE(coverage.violations.empty()) << broken << " first: " << coverage.first_broken;
  EXPECT_GT(coverage.releases_accepted, 0u) << "no release-move was ever accepted";
  EXPECT_GT(coverage.resumes_accepted, 0u);
  EXPECT_GT(coverage.leaves_faulted, 0u);
}

}  // namespace
}  // namespace apscr
