#pragma once

#include "apscr/sim/simulated_robot.hpp"

#include <nlohmann/json.hpp>

namespace apscr::app {

/// The dry-run's report of a simulated run (keys in README.md, "apscr dry-run"): the cut
/// plan, every cut with its phases in plant seconds from `start`, the faults with what it took
/// to make the robot safe, the injected faults, and the invariant violations.
[[nodiscard]] nlohmann::json runSummary(const sim::SimulatedRobot& robot, core::SteadyTime start,
                                        core::SteadyTime now);

}  // namespace apscr::app
