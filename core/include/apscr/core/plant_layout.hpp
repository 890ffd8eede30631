#pragma once

#include <Eigen/Core>

namespace apscr::core {

/// An axis-aligned rectangle on the floor of the world frame, metres.
struct FloorRect {
  double min_x_m = 0.0;
  double min_y_m = 0.0;
  double max_x_m = 0.0;
  double max_y_m = 0.0;
  [[nodiscard]] double width_m() const { return max_x_m - min_x_m; }
  [[nodiscard]] double depth_m() const { return max_y_m - min_y_m; }
};

/// The static geometry of the cutting bay: the conveyor runs along the world x axis, the
/// guide fence along its near edge (y = fence_y_m), the robot drives on the fence side.
struct PlantLayout {
  FloorRect conveyor{-2.0, 0.0, 64.0, 2.2};
  double fence_y_m = -0.10;                ///< guide fence line, along x
  FloorRect strip{0.0, 0.35, 60.0, 1.85};  ///< the poor strip on the conveyor (1.5 m x 60 m)
  double robot_lane_y_m = -0.55;           ///< y of the robot origin when aligned on the fence
  double robot_length_m = 1.6;
  double robot_width_m = 0.8;
  double boom_reach_m = 3.8;
  double boom_base_m = 0.5;  ///< the boom's pivot from the robot origin, toward the strip
};

/// The layout the simulator and the station use unless given another.
[[nodiscard]] inline PlantLayout defaultPlantLayout() { return PlantLayout{}; }

}  // namespace apscr::core
