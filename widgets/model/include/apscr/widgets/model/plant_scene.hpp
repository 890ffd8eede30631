#pragma once

#include "apscr/core/plant_layout.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/robot_status.hpp"

#include <Eigen/Core>

#include <cstddef>

#include <array>
#include <cstdint>
#include <optional>
#include <unordered_set>
#include <utility>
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

/// One straight piece of a drawn path.
using PathSegment = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

/// A path thinned as it grows, for drawing: a point is taken when it is at least `tolerance`
/// from the last one taken (radial distance), and the segment to it is drawn only when no
/// segment between the same two tolerance-sized cells is drawn yet (a robot driving up and
/// down its fence lane retraces its path). What is drawn differs from the full path by about
/// the tolerance (half a pixel), and its size follows the ground covered, not how long the
/// session ran or how often the robot went over the same ground. Every point is kept as
/// received, so a new tolerance (zoom) thins them again.
class PathThinning {
 public:
  explicit PathThinning(double tolerance_m = 0.01) : tolerance_m_(tolerance_m) {}
  /// Adds a point; the segment to draw when it adds one.
  std::optional<PathSegment> add(const Eigen::Vector2d& point);
  /// Thins every point again for a new tolerance.
  void setTolerance(double tolerance_m);
  void clear();
  [[nodiscard]] double tolerance() const { return tolerance_m_; }
  [[nodiscard]] const std::vector<PathSegment>& segments() const { return segments_; }
  [[nodiscard]] std::size_t received() const { return all_.size(); }

 private:
  std::optional<PathSegment> take(const Eigen::Vector2d& point);
  double tolerance_m_;
  std::vector<Eigen::Vector2d> all_;
  std::optional<Eigen::Vector2d> last_;  ///< the last point taken
  std::vector<PathSegment> segments_;
  std::unordered_set<std::uint64_t> drawn_;  ///< cell pairs with a segment
};

}  // namespace apscr::widgets::model
