#pragma once

#include "apscr/behaviors/controller.hpp"
#include "apscr/behaviors/run_record.hpp"
#include "apscr/sim/simulated_robot.hpp"

#include <nlohmann/json.hpp>

namespace apscr::app {

/// The dry-run's report of a run as the robot saw it (through any hardware): the cut plan,
/// every cut with its phases in plant seconds from `start`, the faults with what it took to make
/// the robot safe (valves commanded shut; nothing commanded or measured moving). What only the
/// plant knows is null or empty: the strip's true thickness, each cut's kerf, the injected
/// faults, the invariant violations (`violations` null: not checked here).
[[nodiscard]] nlohmann::json runSummary(const behaviors::Controller& controller,
                                        const behaviors::RunRecorder& record,
                                        core::SteadyTime start, core::SteadyTime now);

/// The dry-run's report of a simulated run (keys in README.md, "apscr dry-run"): the cut
/// plan, every cut with its phases in plant seconds from `start`, the faults with what it took
/// to make the robot safe, the injected faults, and the invariant violations.
[[nodiscard]] nlohmann::json runSummary(const sim::SimulatedRobot& robot, core::SteadyTime start,
                                        core::SteadyTime now);

}  // namespace apscr::app
