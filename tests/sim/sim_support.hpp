#pragma once

// Helpers for running the controller on the simulated plant in plant time: a scripted
// operator that answers what the robot asks for, and bounded run loops.
#include "apscr/sim/simulated_robot.hpp"

#include <chrono>
#include <functional>
#include <string>

namespace apscr::test {

inline constexpr core::Duration kTick = std::chrono::milliseconds(10);

/// A strip, plant and controller that agree: the plant's strip geometry and the operator's
/// description are the same.
inline sim::SimulatedRobotOptions robotOptions(double length_m = 60.0, double thickness_m = 0.10,
                                               double crane_t = 20.0) {
  sim::SimulatedRobotOptions o;
  o.plant.layout.strip.max_x_m = o.plant.layout.strip.min_x_m + length_m;
  o.plant.strip_thickness_m = thickness_m;
  o.controller.strip.start_x_m = o.plant.layout.strip.min_x_m;
  o.controller.strip.length_m = length_m;
  o.controller.strip.width_m = o.plant.layout.strip.depth_m();
  o.controller.plan.crane_capacity_t = crane_t;
  return o;
}

/// Drives a simulated robot tick by tick with an operator that gives Moving Forward after
/// each preheat (and, with confirm each move on, releases each move) whenever asked, after
/// `delay`.
class SimRun {
 public:
  explicit SimRun(sim::SimulatedRobotOptions options,
                  core::Duration operator_delay = std::chrono::seconds(2))
      : robot_(std::move(options), behaviors::CuttingTables::standard(), core::SteadyTime{}),
        delay_(operator_delay) {
    tick();  // the controller has seen the sensors and the station once
  }

  core::CommandAck send(core::CommandKind kind) {
    core::OperatorCommand c{"op#" + std::to_string(seq_ + 1), "op", ++seq_, kind, 0};
    return robot_.handle(c, now_);
  }

  /// One tick; the scripted operator answers requests once they have waited `delay`.
  void tick(bool link_ok = true) {
    if (deadman_held_ && ticks_ % 5 == 0) {  // a fresh teleoperation sample every 50 ms
      (void)robot_.teleop({"op", ++teleop_seq_, true, 0.2, 0.0, 0.0, 0}, now_);
    }
    ++ticks_;
    robot_.tick(now_, link_ok);
    const behaviors::Awaiting awaiting = robot_.controller().data().awaiting;
    if (awaiting != behaviors::Awaiting::Nothing && operator_enabled_) {
      if (!asked_since_) asked_since_ = now_;
      if (now_ - *asked_since_ >= delay_) {
        (void)send(awaiting == behaviors::Awaiting::MovingForward ? core::CommandKind::MovingForward
                                                                  : core::CommandKind::ReleaseMove);
        asked_since_.reset();
      }
    } else {
      asked_since_.reset();
    }
    now_ += kTick;
  }

  /// Ticks until `done` or the plant-time limit; returns whether `done` became true.
  bool runUntil(const std::function<bool()>& done, core::Duration limit) {
    const core::SteadyTime end = now_ + limit;
    while (now_ < end) {
      if (done()) return true;
      tick();
    }
    return done();
  }
  bool runFor(core::Duration d) {
    return runUntil([] { return false; }, d);
  }

  sim::SimulatedRobot& robot() { return robot_; }
  behaviors::Controller& controller() { return robot_.controller(); }
  const behaviors::Controller& controller() const { return robot_.controller(); }
  sim::CuttingPlant& plant() { return robot_.plant(); }
  core::SteadyTime now() const { return now_; }
  void setOperator(bool enabled) { operator_enabled_ = enabled; }
  /// "op" holds the deadman and asks to drive at 0.2 m/s (a sample every 50 ms) from the next
  /// tick on, or lets go (silence: the robot's teleoperation timeout stops it).
  void holdDeadman(bool held) { deadman_held_ = held; }
  [[nodiscard]] bool deadmanHeld() const { return deadman_held_; }

 private:
  sim::SimulatedRobot robot_;
  core::Duration delay_;
  core::SteadyTime now_{};
  std::uint32_t seq_ = 0;
  std::optional<core::SteadyTime> asked_since_;
  bool operator_enabled_ = true;
  bool deadman_held_ = false;
  std::uint32_t teleop_seq_ = 0;
  std::uint64_t ticks_ = 0;
};

}  // namespace apscr::test
