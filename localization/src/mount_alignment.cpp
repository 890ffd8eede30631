#include "apscr/localization/mount_alignment.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

namespace apscr::localization {
namespace {

struct Fit {
  Eigen::Vector2d centre;
  Eigen::Vector2d offset;  ///< in the robot frame: p_i = centre + R(yaw_i) * offset
  double spread_m = 0.0;   ///< RMS of |p_i - mean|
  int used = 0;
  double span_deg = 0.0;
};

/// Solves every frame with the offset `delta` on top of the camera's, and fits the circling.
std::optional<Fit> fitCircling(const std::vector<AlignmentFrame>& frames, const LandmarkMap& map,
                               CameraModel camera, const Eigen::Vector2d& delta,
                               const PoseSolverOptions& options) {
  camera.inclinometer_offset_roll_rad += delta.x();
  camera.inclinometer_offset_pitch_rad += delta.y();
  std::vector<core::Pose2> poses;
  for (const AlignmentFrame& f : frames) {
    const LocalizationResult r = localizeLandmarks(f.seen, map, camera, f.inclinometer, options);
    if (r.ok) poses.push_back(r.pose.pose);
  }
  if (poses.size() < 4) return std::nullopt;
  // Linear least squares for (centre, offset): x = cx + cos*ox - sin*oy, y = cy + sin*ox + cos*oy.
  Eigen::MatrixXd a(2 * poses.size(), 4);
  Eigen::VectorXd b(2 * poses.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double c = std::cos(poses[i].yaw_rad);
    const double s = std::sin(poses[i].yaw_rad);
    a.row(static_cast<Eigen::Index>(2 * i)) << 1, 0, c, -s;
    a.row(static_cast<Eigen::Index>(2 * i + 1)) << 0, 1, s, c;
    b(static_cast<Eigen::Index>(2 * i)) = poses[i].x_m;
    b(static_cast<Eigen::Index>(2 * i + 1)) = poses[i].y_m;
    mean += Eigen::Vector2d(poses[i].x_m, poses[i].y_m);
  }
  mean /= static_cast<double>(poses.size());
  const Eigen::Vector4d sol = a.colPivHouseholderQr().solve(b);
  Fit fit;
  fit.centre = sol.head<2>();
  fit.offset = sol.tail<2>();
  double ss = 0.0;
  for (const auto& p : poses) ss += (Eigen::Vector2d(p.x_m, p.y_m) - mean).squaredNorm();
  fit.spread_m = std::sqrt(ss / static_cast<double>(poses.size()));
  fit.used = static_cast<int>(poses.size());
  // Heading span: the largest angular gap tells how much of the circle is missing.
  std::vector<double> yaw;
  for (const auto& p : poses) yaw.push_back(std::remainder(p.yaw_rad, 2 * M_PI));
  std::sort(yaw.begin(), yaw.end());
  double gap = 2 * M_PI - (yaw.back() - yaw.front());
  for (std::size_t i = 1; i < yaw.size(); ++i) gap = std::max(gap, yaw[i] - yaw[i - 1]);
  fit.span_deg = (2 * M_PI - gap) * 180.0 / M_PI;
  return fit;
}

}  // namespace

core::Expected<MountAlignment> estimateMountOffset(const std::vector<AlignmentFrame>& frames,
                                                   const LandmarkMap& map,
                                                   const CameraModel& camera,
                                                   const PoseSolverOptions& options) {
  Eigen::Vector2d delta = Eigen::Vector2d::Zero();
  auto fit = fitCircling(frames, map, camera, delta, options);
  if (!fit) {
    return core::Status(core::ErrorCode::Refused,
                        "fewer than 4 frames give a landmark fix; the alignment needs frames of a "
                        "mapped landmark at several headings");
  }
  if (fit->span_deg < 90.0) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "the headings span only %.0f deg; turn the robot through at least 90 deg "
                  "(better a full turn) under the landmark",
                  fit->span_deg);
    return core::Status(core::ErrorCode::Refused, why);
  }
  MountAlignment out;
  out.spread_before_m = fit->spread_m;
  out.heading_span_deg = fit->span_deg;
  // Gauss-Newton on the offset: drive the circling vector to zero.
  constexpr double kStep = 1e-3;
  for (int iteration = 0; iteration < 6; ++iteration) {
    Eigen::Matrix2d jacobian;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d d = delta;
      d(k) += kStep;
      const auto moved = fitCircling(frames, map, camera, d, options);
      if (!moved) return core::Status(core::ErrorCode::Internal, "the solver lost the frames");
      jacobian.col(k) = (moved->offset - fit->offset) / kStep;
    }
    if (std::abs(jacobian.determinant()) < 1e-12) {
      return core::Status(core::ErrorCode::Internal,
                          "the offset is not observable from these frames");
    }
    const Eigen::Vector2d step = jacobian.inverse() * fit->offset;
    delta -= step;
    fit = fitCircling(frames, map, camera, delta, options);
    if (!fit) return core::Status(core::ErrorCode::Internal, "the solver lost the frames");
    if (step.norm() < 1e-7) break;
  }
  out.roll_rad = camera.inclinometer_offset_roll_rad + delta.x();
  out.pitch_rad = camera.inclinometer_offset_pitch_rad + delta.y();
  out.frames_used = fit->used;
  out.spread_after_m = fit->spread_m;
  return out;
}

}  // namespace apscr::localization
