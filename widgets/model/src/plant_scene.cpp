#include "apscr/widgets/model/plant_scene.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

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

BoomShape boomShape(const core::PlantLayout& layout, const core::Pose2& pose, double extension_m) {
  return {pose.transformPoint({0.0, layout.boom_base_m}),
          pose.transformPoint({0.0, layout.boom_base_m + std::max(0.0, extension_m)})};
}

std::vector<CutLine> cutLines(const core::RobotStatus& state) {
  std::vector<CutLine> out;
  const auto done = static_cast<std::size_t>(std::max(0, state.cuts_done));
  for (std::size_t i = 0; i < state.cut_x_m.size(); ++i) {
    const CutState s = i < done    ? CutState::Done
                       : i == done ? CutState::Current
                                   : CutState::Planned;
    out.push_back({state.cut_x_m[i], s, static_cast<int>(i) + 1});
  }
  return out;
}

std::vector<PieceLabel> pieceLabels(const core::FloorRect& strip, std::vector<double> cut_x_m) {
  std::erase_if(cut_x_m, [&](double x) { return !(x > strip.min_x_m && x < strip.max_x_m); });
  std::sort(cut_x_m.begin(), cut_x_m.end());
  std::vector<PieceLabel> out;
  double from = strip.min_x_m;
  const double y = 0.5 * (strip.min_y_m + strip.max_y_m);
  cut_x_m.push_back(strip.max_x_m);
  for (const double to : cut_x_m) {
    out.push_back({{0.5 * (from + to), y}, static_cast<int>(out.size()) + 1});
    from = to;
  }
  return out;
}

Outline covarianceEllipse(const core::Pose2& pose, const Eigen::Matrix3d& covariance, double k,
                          int segments) {
  const Eigen::Matrix2d c = covariance.topLeftCorner<2, 2>();
  if (!c.allFinite() || segments < 3) return {};
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (c + c.transpose()));
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() < 0.0) return {};
  const Eigen::Vector2d axes = eig.eigenvalues().cwiseSqrt() * k;
  Outline out;
  out.reserve(static_cast<std::size_t>(segments));
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const Eigen::Vector2d local(axes.x() * std::cos(a), axes.y() * std::sin(a));
    out.push_back(Eigen::Vector2d(pose.x_m, pose.y_m) + eig.eigenvectors() * local);
  }
  return out;
}

std::optional<PathSegment> PathThinning::take(const Eigen::Vector2d& p) {
  if (last_ && (p - *last_).norm() < tolerance_m_) return std::nullopt;
  const std::optional<Eigen::Vector2d> from = last_;
  last_ = p;
  if (!from) return std::nullopt;
  // The two cells (tolerance-sized), in either order: the same ground gone over again.
  const auto cell = [&](const Eigen::Vector2d& q) {
    const auto ix = static_cast<std::int64_t>(std::floor(q.x() / tolerance_m_));
    const auto iy = static_cast<std::int64_t>(std::floor(q.y() / tolerance_m_));
    return (static_cast<std::uint64_t>(ix) & 0xFFFFFFFFu) << 32 |
           (static_cast<std::uint64_t>(iy) & 0xFFFFFFFFu);
  };
  std::uint64_t a = cell(*from);
  std::uint64_t b = cell(p);
  if (a > b) std::swap(a, b);
  const std::uint64_t key = a * 0x9E3779B97F4A7C15ULL ^ b;
  if (a == b || !drawn_.insert(key).second) return std::nullopt;
  segments_.emplace_back(*from, p);
  return segments_.back();
}

std::optional<PathSegment> PathThinning::add(const Eigen::Vector2d& point) {
  all_.push_back(point);
  return take(point);
}

void PathThinning::setTolerance(double tolerance_m) {
  tolerance_m_ = tolerance_m;
  last_.reset();
  segments_.clear();
  drawn_.clear();
  for (const Eigen::Vector2d& p : all_) (void)take(p);
}

void PathThinning::clear() {
  all_.clear();
  last_.reset();
  segments_.clear();
  drawn_.clear();
}

}  // namespace apscr::widgets::model
