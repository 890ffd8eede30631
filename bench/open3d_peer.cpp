#include "open3d_peer.hpp"

#include <omp.h>
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/odometry/Odometry.h>
#include <open3d/utility/Logging.h>

#include <chrono>
#include <cstring>
#include <memory>

namespace apscr::bench {

namespace {

std::shared_ptr<open3d::geometry::RGBDImage> rgbdOf(const PeerFrame& f) {
  open3d::geometry::Image gray;
  gray.Prepare(f.width, f.height, 1, 1);
  std::memcpy(gray.data_.data(), f.gray, static_cast<std::size_t>(f.width * f.height));
  open3d::geometry::Image depth;
  depth.Prepare(f.width, f.height, 1, 2);
  std::memcpy(depth.data_.data(), f.depth,
              static_cast<std::size_t>(f.width * f.height) * sizeof(std::uint16_t));
  // Open3D's own defaults but the sensor's scale; 4 m, as its TUM reader truncates.
  return open3d::geometry::RGBDImage::CreateFromColorAndDepth(gray, depth, 1.0 / f.metres_per_unit,
                                                              4.0, true);
}

}  // namespace

PeerRun runOpen3dOdometry(const std::vector<PeerFrame>& frames, double fx, double fy, double cx,
                          double cy, Open3dTerm term) {
  using Clock = std::chrono::steady_clock;
  omp_set_num_threads(1);  // every method on one thread
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  PeerRun run;
  if (frames.empty()) return run;
  const open3d::camera::PinholeCameraIntrinsic intrinsic(frames.front().width,
                                                         frames.front().height, fx, fy, cx, cy);
  const open3d::pipelines::odometry::RGBDOdometryJacobianFromColorTerm color;
  const open3d::pipelines::odometry::RGBDOdometryJacobianFromHybridTerm hybrid;
  const open3d::pipelines::odometry::RGBDOdometryJacobian& jacobian =
      term == Open3dTerm::Color
          ? static_cast<const open3d::pipelines::odometry::RGBDOdometryJacobian&>(color)
          : hybrid;
  std::shared_ptr<open3d::geometry::RGBDImage> previous = rgbdOf(frames.front());
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const auto start = Clock::now();
    std::shared_ptr<open3d::geometry::RGBDImage> current = rgbdOf(frames[i]);
    // Source: the current frame, target: the previous; the motion takes the source's points
    // into the target's frame.
    const auto [ok, motion, information] = open3d::pipelines::odometry::ComputeRGBDOdometry(
        *current, *previous, intrinsic, Eigen::Matrix4d::Identity(), jacobian);
    run.pair_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    static_cast<void>(information);  // discarded: the bench scores the trajectory only
    run.previous_from_current.push_back(ok ? std::optional<Eigen::Matrix4d>(motion) : std::nullopt);
    previous = std::move(current);
  }
  return run;
}

}  // namespace apscr::bench
