#pragma once

#include "apscr/core/robot_status.hpp"
#include "apscr/core/sensor_health.hpp"

#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

/// What the cutting tables ask for at the strip's thickness (the insertion table's row and
/// the speed table's preheat), as the torch panel compares against it.
struct TorchTarget {
  double oxygen_bar = 0.0;
  double lpg_min_bar = 0.0;
  double lpg_max_bar = 0.0;
  double oxygen_flow_l_per_h = 0.0;
  int tip = 1;
  double preheat_s = 0.0;
  double cut_speed_mm_per_min = 0.0;
  bool from_source = true;  ///< false: an extrapolated row (above the source's table)
};

enum class TorchLevel { Normal, Warn, Alarm };

/// One line of the torch and gas panel: what is measured or commanded, what the table (or the
/// procedure) asks for, and whether the two disagree.
struct TorchRow {
  std::string name;
  std::string value;
  std::string target;
  TorchLevel level = TorchLevel::Normal;
};

/// The torch and gas panel's rows, in a fixed order: flame, ignition, backfire, master
/// shut-off, the three valves, oxygen and LPG pressures, oxygen flow, torch tip, preheat timer,
/// cutting speed. `sensors` (the robot's sensor health) gives the igniter, backfire and tip
/// readings; `target` the tables' values at the state's thickness (nullopt: not measured yet,
/// or above the tables).
[[nodiscard]] std::vector<TorchRow> torchRows(const core::RobotStatus& state,
                                              const core::SensorHealth* sensors,
                                              const std::optional<TorchTarget>& target);

/// The rows' worst level, for the panel's summary line.
[[nodiscard]] TorchLevel worstLevel(const std::vector<TorchRow>& rows);

}  // namespace apscr::widgets::model
