#pragma once

#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"

#include <QWidget>

#include <memory>
#include <vector>

namespace apscr::widgets {

/// The plant map: conveyor, guide fence and strip seen from above, with the robot. A thin
/// VTK shell over widgets/model/plant_scene; VTK stays inside the .cpp.
class MapView : public QWidget {
  Q_OBJECT

 public:
  explicit MapView(const core::PlantLayout& layout, QWidget* parent = nullptr);
  ~MapView() override;

  /// Draws the ceiling landmarks' plates (centre, yaw, side), seen from above.
  void setLandmarks(const std::vector<core::Pose2>& centres, double side_m);

  /// Moves the robot; `live` false draws it greyed (stale data). Does not render: call
  /// render() once per coalesced update.
  void setRobotPose(const core::Pose2& pose, bool live);
  /// Draws the robot's path (world metres, in time order) as a line; empty clears it.
  void setPath(const std::vector<Eigen::Vector2d>& points);
  /// How many points the drawn path has (for tests).
  [[nodiscard]] std::size_t pathPointCount() const;
  /// Renders the scene if anything changed since the last render.
  void render();

  /// The pose the robot is drawn at (for tests through the widget, not the link).
  [[nodiscard]] core::Pose2 drawnRobotPose() const;
  /// How many frames were rendered (for tests: updates are coalesced).
  [[nodiscard]] int renderCount() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::widgets
