#pragma once

#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/robot_status.hpp"

#include <Eigen/Core>

#include <cstddef>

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

/// The boom seen from above: its pivot and the torch at its end, world metres.
struct BoomShape {
  Eigen::Vector2d base;
  Eigen::Vector2d torch;
};
[[nodiscard]] BoomShape boomShape(const core::PlantLayout& layout, const core::Pose2& pose,
                                  double extension_m);

/// One line of the cut plan across the strip.
enum class CutState { Planned, Current, Done };
struct CutLine {
  double x_m = 0.0;
  CutState state = CutState::Planned;
  int number = 0;  ///< 1 = the first cut in driving order
};
/// The plan's cuts as the map draws them: those done, the one under way or next, the rest
/// planned (the robot's state: its plan and how many cuts are done).
[[nodiscard]] std::vector<CutLine> cutLines(const core::RobotStatus& state);

/// A piece's number at its middle, world metres.
struct PieceLabel {
  Eigen::Vector2d centre;
  int number = 0;  ///< 1 at the strip's low-x end
};
/// The pieces the cuts divide the strip into (cuts outside the strip are ignored).
[[nodiscard]] std::vector<PieceLabel> pieceLabels(const core::FloorRect& strip,
                                                  std::vector<double> cut_x_m);

/// The position's uncertainty ellipse (its x-y covariance) around the pose at `k` standard
/// deviations (2.4477: 95 %), as `segments` points; empty for a covariance that is not
/// positive semi-definite or not finite.
[[nodiscard]] Outline covarianceEllipse(const core::Pose2& pose, const Eigen::Matrix3d& covariance,
                                        double k = 2.4477, int segments = 48);

/// A path thinned as it grows: a point is kept when it is at least `tolerance` from the last
/// kept one (radial distance), so what is drawn differs from the full path by less than the
/// tolerance (half a pixel) while its size follows the length driven, not the time. Every
/// point is kept as received, so a new tolerance (zoom) thins them again.
class PathThinning {
 public:
  explicit PathThinning(double tolerance_m = 0.01) : tolerance_m_(tolerance_m) {}
  /// Adds a point; true when it was kept (the drawn path grew by one point).
  bool add(const Eigen::Vector2d& point);
  /// Thins every point again for a new tolerance.
  void setTolerance(double tolerance_m);
  void clear();
  [[nodiscard]] double tolerance() const { return tolerance_m_; }
  [[nodiscard]] const std::vector<Eigen::Vector2d>& kept() const { return kept_; }
  [[nodiscard]] std::size_t received() const { return all_.size(); }

 private:
  double tolerance_m_;
  std::vector<Eigen::Vector2d> all_;
  std::vector<Eigen::Vector2d> kept_;
};

}  // namespace apscr::widgets::model
