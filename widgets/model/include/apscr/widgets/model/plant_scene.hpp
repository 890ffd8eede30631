#pragma once

#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace apscr::widgets::model {

/// A closed outline on the floor, world metres.
using Outline = std::vector<Eigen::Vector2d>;

/// What the map draws, computed without Qt or VTK: the static plant and the robot's shapes.
struct PlantScene {
  Outline conveyor;
  Outline strip;
  std::array<Eigen::Vector2d, 2> fence;  ///< the guide fence line
};

[[nodiscard]] PlantScene buildPlantScene(const core::PlantLayout& layout);

/// The robot's footprint at `pose` (four corners, counter-clockwise from rear right) and the
/// tip of its heading arrow.
struct RobotShape {
  std::array<Eigen::Vector2d, 4> footprint;
  Eigen::Vector2d heading_tip;
};
[[nodiscard]] RobotShape robotShape(const core::PlantLayout& layout, const core::Pose2& pose);

}  // namespace apscr::widgets::model
