#include "apscr/widgets/model/plant_scene.hpp"

namespace apscr::widgets::model {
namespace {
Outline rectOutline(const core::FloorRect& r) {
  return {{r.min_x_m, r.min_y_m},
          {r.max_x_m, r.min_y_m},
          {r.max_x_m, r.max_y_m},
          {r.min_x_m, r.max_y_m}};
}
}  // namespace

PlantScene buildPlantScene(const core::PlantLayout& layout) {
  PlantScene scene;
  scene.conveyor = rectOutline(layout.conveyor);
  scene.strip = rectOutline(layout.strip);
  scene.fence = {Eigen::Vector2d{layout.conveyor.min_x_m, layout.fence_y_m},
                 Eigen::Vector2d{layout.conveyor.max_x_m, layout.fence_y_m}};
  return scene;
}

RobotShape robotShape(const core::PlantLayout& layout, const core::Pose2& pose) {
  const double hl = 0.5 * layout.robot_length_m;
  const double hw = 0.5 * layout.robot_width_m;
  RobotShape shape;
  shape.footprint = {pose.transformPoint({-hl, -hw}), pose.transformPoint({hl, -hw}),
                     pose.transformPoint({hl, hw}), pose.transformPoint({-hl, hw})};
  shape.heading_tip = pose.transformPoint({hl + 0.4, 0.0});
  return shape;
}

}  // namespace apscr::widgets::model
