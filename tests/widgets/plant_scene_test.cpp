// The map's items computed without VTK: boom and torch, cut plan lines and piece numbers, the
// covariance ellipse, and the path thinned to half a pixel as it grows.
#include "apscr/widgets/model/plant_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace apscr::widgets::model {
namespace {

TEST(PlantScene, TheBoomReachesFromItsPivotAcrossTheStripAndTurnsWithTheRobot) {
  const core::PlantLayout layout = core::defaultPlantLayout();
  const BoomShape b = boomShape(layout, {10.0, -0.55, 0.0}, 1.2);
  EXPECT_NEAR(b.base.x(), 10.0, 1e-12);
  EXPECT_NEAR(b.base.y(), -0.55 + layout.boom_base_m, 1e-12);
  EXPECT_NEAR(b.torch.y(), -0.55 + layout.boom_base_m + 1.2, 1e-12);
  const BoomShape turned = boomShape(layout, {10.0, -0.55, std::numbers::pi / 2}, 1.0);
  EXPECT_NEAR(turned.torch.x(), 10.0 - layout.boom_base_m - 1.0, 1e-9);  // +y of the robot
  EXPECT_NEAR(turned.torch.y(), -0.55, 1e-9);
}

TEST(PlantScene, CutLinesAreDoneCurrentOrPlannedAndPiecesAreNumberedAlongTheStrip) {
  core::RobotStatus st;
  st.cut_x_m = {15.0, 30.0, 45.0};
  st.cuts_done = 1;
  const auto lines = cutLines(st);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].state, CutState::Done);
  EXPECT_EQ(lines[1].state, CutState::Current);
  EXPECT_EQ(lines[2].state, CutState::Planned);
  EXPECT_EQ(lines[2].number, 3);
  st.cuts_done = 3;
  for (const CutLine& l : cutLines(st)) EXPECT_EQ(l.state, CutState::Done);

  const core::FloorRect strip{0.0, 0.35, 60.0, 1.85};
  // In any order, and a cut outside the strip is no piece boundary.
  const auto pieces = pieceLabels(strip, {45.0, 15.0, 30.0, 75.0});
  ASSERT_EQ(pieces.size(), 4u);
  EXPECT_EQ(pieces[0].number, 1);
  EXPECT_NEAR(pieces[0].centre.x(), 7.5, 1e-12);
  EXPECT_NEAR(pieces[3].centre.x(), 52.5, 1e-12);
  EXPECT_NEAR(pieces[3].centre.y(), 1.1, 1e-12);
  EXPECT_EQ(pieceLabels(strip, {}).size(), 1u);  // no plan yet: the whole strip
}

TEST(PlantScene, TheCovarianceEllipseHasItsAxesAlongTheEigenvectorsAtKSigma) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = 0.04;    // sigma x 0.2 m
  c(1, 1) = 0.0001;  // sigma y 0.01 m
  const Outline e = covarianceEllipse({5.0, 1.0, 0.3}, c, 2.0, 4);
  ASSERT_EQ(e.size(), 4u);
  // Four points: both ends of both axes, around the pose (not turned with its yaw).
  std::vector<double> half_axes;
  for (const auto& p : e) half_axes.push_back((p - Eigen::Vector2d(5.0, 1.0)).norm());
  std::sort(half_axes.begin(), half_axes.end());
  EXPECT_NEAR(half_axes[0], 2.0 * 0.01, 1e-9);
  EXPECT_NEAR(half_axes[1], 2.0 * 0.01, 1e-9);
  EXPECT_NEAR(half_axes[3], 2.0 * 0.2, 1e-9);
  for (const auto& p : e) {
    const Eigen::Vector2d d = p - Eigen::Vector2d(5.0, 1.0);
    EXPECT_NEAR(std::min(std::abs(d.x()), std::abs(d.y())), 0.0, 1e-9) << "on the world axes";
  }
  // Rotated 30 degrees: the long axis follows.
  const double a = std::numbers::pi / 6;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Eigen::Matrix3d rc = Eigen::Matrix3d::Zero();
  rc.topLeftCorner<2, 2>() = r * c.topLeftCorner<2, 2>() * r.transpose();
  double longest = 0.0;
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();
  for (const auto& p : covarianceEllipse({0.0, 0.0, 0.0}, rc, 1.0, 360)) {
    if (p.norm() > longest) {
      longest = p.norm();
      dir = p.normalized();
    }
  }
  EXPECT_NEAR(longest, 0.2, 1e-4);
  EXPECT_NEAR(std::abs(dir.dot(Eigen::Vector2d(std::cos(a), std::sin(a)))), 1.0, 1e-4);
  c(0, 0) = -1.0;
  EXPECT_TRUE(covarianceEllipse({}, c).empty());
  c(0, 0) = std::nan("");
  EXPECT_TRUE(covarianceEllipse({}, c).empty());
}

// The distance from p to the nearest drawn segment.
double distanceToDrawn(const PathThinning& path, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (const auto& [a, b] : path.segments()) {
    const double t =
        std::clamp((p - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

TEST(PlantScene, AThinnedPathGrowsWithGroundCoveredNotTimeAndStaysWithinItsTolerance) {
  PathThinning path(0.02);
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 0.0005);
  // An hour at 50 Hz standing still, then 60 m along the fence at 0.5 m/s.
  for (int i = 0; i < 180000; ++i) EXPECT_FALSE(path.add({jitter(rng), jitter(rng)}));
  EXPECT_TRUE(path.segments().empty()) << "standing still draws nothing";
  std::vector<Eigen::Vector2d> driven;
  for (int i = 0; i <= 6000; ++i) {
    const Eigen::Vector2d p(0.01 * i, 0.05 * std::sin(0.01 * i) + jitter(rng));
    driven.push_back(p);
    (void)path.add(p);
  }
  EXPECT_EQ(path.received(), 186001u);
  EXPECT_GT(path.segments().size(), 2700u);
  EXPECT_LT(path.segments().size(), 3100u);  // 60 m / 2 cm
  // Every point received lies within about the tolerance of what is drawn.
  for (std::size_t i = 0; i + 1 < driven.size(); i += 97) {
    EXPECT_LT(distanceToDrawn(path, driven[i]), 0.03) << i;
  }
  // Driving back over the same ground draws (almost) nothing new.
  const std::size_t once = path.segments().size();
  for (int lap = 0; lap < 5; ++lap) {
    for (int i = 6000; i >= 0; --i) (void)path.add(driven[static_cast<std::size_t>(i)]);
    for (int i = 0; i <= 6000; ++i) (void)path.add(driven[static_cast<std::size_t>(i)]);
  }
  EXPECT_LT(path.segments().size(), once + once / 10) << "ten laps over the same lane";
  // Somewhere new is drawn.
  for (int i = 0; i < 200; ++i) (void)path.add({60.0, 0.01 * i});
  EXPECT_LT(distanceToDrawn(path, {60.0, 1.5}), 0.03);
  // Zoomed in: the same points thinned again to the finer tolerance.
  path.setTolerance(0.005);
  EXPECT_GT(path.segments().size(), 5500u);
  for (std::size_t i = 0; i + 1 < driven.size(); i += 97) {
    EXPECT_LT(distanceToDrawn(path, driven[i]), 0.0075) << i;
  }
  path.clear();
  EXPECT_TRUE(path.segments().empty());
  EXPECT_FALSE(path.add({1.0, 1.0})) << "one point is no segment";
  EXPECT_TRUE(path.add({1.1, 1.0}).has_value());
}

}  // namespace
}  // namespace apscr::widgets::model
