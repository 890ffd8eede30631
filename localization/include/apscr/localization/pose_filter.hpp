#pragma once

#include "apscr/core/pose2.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace apscr::localization {

/// The robot's motion over [begin_ns, end_ns] as an odometry source measured it: the pose at
/// the end in the robot's frame at the beginning, with the covariance of (dx, dy, dyaw).
struct OdometryIncrement {
  std::int64_t begin_ns = 0;
  std::int64_t end_ns = 0;
  core::Pose2 delta;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Wheel-odometry noise grown with the distance and turn of each increment (per-increment
/// white noise, so the variance of a long stretch grows with its length).
struct OdometryNoise {
  double along_per_m = 0.05;   ///< sigma of dx per metre of this increment's travel
  double across_per_m = 0.02;  ///< sigma of dy per metre
  double yaw_per_m = 0.01;     ///< sigma of dyaw per metre, rad
  double yaw_per_rad = 0.02;   ///< sigma of dyaw per radian turned
  double floor = 1e-5;         ///< a standing robot still drifts this much (m, rad) per increment
  /// A variance along that grows with the distance itself (sigma per square root of a metre),
  /// whatever the increments' size: with it, a wheel whose scale is off by a percent is still
  /// within the filter's belief over a stretch without landmark fixes, where the per-increment
  /// term alone shrinks with the tick and the filter would gate every fix after it out.
  double along_per_sqrt_m = 0.0;

  [[nodiscard]] Eigen::Matrix3d covarianceOf(const core::Pose2& delta) const;
};

/// Two measurements of the same motion (wheels and visual odometry over one interval) made
/// into one by their information (inverse covariance); angles combined on the circle.
[[nodiscard]] OdometryIncrement fuseIncrements(const OdometryIncrement& a,
                                               const OdometryIncrement& b);
/// `a` followed by `b` (given in the frame at a's end), the covariance carried through both
/// Jacobians; spans a's beginning to b's end.
[[nodiscard]] OdometryIncrement composeIncrements(const OdometryIncrement& a,
                                                  const OdometryIncrement& b);
/// `increment` cut at `at_ns` (strictly inside it): the motion up to it, a share of the whole by
/// time, and the rest (first^-1 * whole), the covariance shared the same way.
[[nodiscard]] std::pair<OdometryIncrement, OdometryIncrement> splitIncrement(
    const OdometryIncrement& increment, std::int64_t at_ns);

struct PoseFilterOptions {
  /// A fix is rejected when its squared Mahalanobis distance to the prediction exceeds this
  /// (chi-square, 3 degrees of freedom: 21.11 is the 99.99 % quantile; a misread landmark is
  /// metres away, far beyond it).
  double gate_chi2 = 21.11;
  /// How far back a late fix may still be applied at its own time stamp.
  std::int64_t history_ns = 2'000'000'000;
  /// Fixes stamped ahead of the odometry wait for it; at most this many.
  std::size_t max_pending = 16;
  /// Random-walk noise of the velocity states per second (m/s, rad/s), for extrapolation.
  double velocity_noise_per_s = 0.05;
};

/// What became of a landmark fix.
enum class FixOutcome {
  Applied,
  Pending,
  RejectedGate,
  RejectedTooOld,
  RejectedInvalid,
  RejectedNotStarted
};

/// Counters the station shows as localization health.
struct PoseFilterHealth {
  std::int64_t last_fix_ns = -1;  ///< stamp of the last applied fix, -1 before the first
  std::uint64_t fixes_applied = 0;
  std::uint64_t fixes_rejected_gate = 0;
  std::uint64_t fixes_rejected_old = 0;
  std::uint64_t fixes_invalid = 0;
  double last_mahalanobis_sq = 0.0;  ///< of the last fix considered
};

/// An extended Kalman filter over the planar pose and velocity, state (x, y, yaw, v, omega) in
/// the plant frame: predicted from odometry increments, corrected by landmark fixes with their
/// covariance. A fix that arrives late is applied at its own stamp (the filter rolls back to
/// it and replays the increments since); a fix beyond the Mahalanobis gate is rejected and
/// counted. The covariance is kept symmetric positive definite (Joseph form).
class PoseFilter {
 public:
  using State = Eigen::Matrix<double, 5, 1>;
  using Covariance = Eigen::Matrix<double, 5, 5>;

  explicit PoseFilter(const PoseFilterOptions& options = {});

  /// Starts (or restarts) the filter at a pose, e.g. the first landmark fix.
  void initialize(const core::Pose2WithCovariance& pose, std::int64_t stamp_ns);
  [[nodiscard]] bool initialized() const { return initialized_; }

  /// Advances the filter by an increment. It must begin where the filter's time is (a gap is
  /// bridged by the velocity; an increment that ends before the filter's time is refused).
  /// Returns false, leaving the state as it was, for a refused or non-finite increment.
  bool predict(const OdometryIncrement& increment);
  /// Corrects with a landmark fix measured at `stamp_ns`.
  FixOutcome correct(const core::Pose2WithCovariance& fix, std::int64_t stamp_ns);

  [[nodiscard]] core::Pose2WithCovariance pose() const;
  /// The pose extrapolated with the velocity to `stamp_ns` (>= time()), covariance grown.
  [[nodiscard]] core::Pose2WithCovariance poseAt(std::int64_t stamp_ns) const;
  [[nodiscard]] const State& state() const { return x_; }
  [[nodiscard]] const Covariance& covariance() const { return p_; }
  [[nodiscard]] std::int64_t time() const { return t_ns_; }
  [[nodiscard]] const PoseFilterHealth& health() const { return health_; }

 private:
  struct Entry {  // one applied increment with the state before it, for late fixes
    OdometryIncrement increment;
    State x_before;
    Covariance p_before;
    std::int64_t t_before = 0;
    bool bridge = false;  ///< a constant-velocity gap, not a measured increment
  };
  struct PendingFix {
    core::Pose2WithCovariance fix;
    std::int64_t stamp_ns;
  };
  void applyIncrement(const OdometryIncrement& increment);
  void bridgeTo(std::int64_t stamp_ns);
  FixOutcome update(const core::Pose2WithCovariance& fix);
  void applyPendingUpTo(std::int64_t stamp_ns);

  PoseFilterOptions options_;
  bool initialized_ = false;
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
  std::int64_t t_ns_ = 0;
  std::deque<Entry> history_;
  std::vector<PendingFix> pending_;
  PoseFilterHealth health_;
};

}  // namespace apscr::localization
