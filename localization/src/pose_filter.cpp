#include "apscr/localization/pose_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace apscr::localization {
namespace {

bool isSpd(const Eigen::Matrix3d& m) {
  if (!m.allFinite() ||
      (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + m.cwiseAbs().maxCoeff())) {
    return false;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(m);
  return llt.info() == Eigen::Success;
}

template <typename M>
void symmetrize(M& m) {
  m = 0.5 * (m + m.transpose()).eval();
}

// Constant velocity over dt seconds, with the velocity's random walk (q per second).
void extrapolate(PoseFilter::State& x, PoseFilter::Covariance& p, double dt, double q) {
  const double th = x(2);
  const double v = x(3);
  const double w = x(4);
  PoseFilter::Covariance f = PoseFilter::Covariance::Identity();
  f(0, 2) = -std::sin(th) * v * dt;
  f(1, 2) = std::cos(th) * v * dt;
  f(0, 3) = std::cos(th) * dt;
  f(1, 3) = std::sin(th) * dt;
  f(2, 4) = dt;
  x(0) += std::cos(th) * v * dt;
  x(1) += std::sin(th) * v * dt;
  x(2) = core::wrapAngleRad(th + w * dt);
  p = f * p * f.transpose();
  p(3, 3) += q * dt;
  p(4, 4) += q * dt;
  symmetrize(p);
}

}  // namespace

OdometryIncrement composeIncrements(const OdometryIncrement& a, const OdometryIncrement& b) {
  const double c = std::cos(a.delta.yaw_rad);
  const double s = std::sin(a.delta.yaw_rad);
  Eigen::Matrix3d ja = Eigen::Matrix3d::Identity();
  ja(0, 2) = -s * b.delta.x_m - c * b.delta.y_m;
  ja(1, 2) = c * b.delta.x_m - s * b.delta.y_m;
  Eigen::Matrix3d jb = Eigen::Matrix3d::Identity();
  jb(0, 0) = c;
  jb(0, 1) = -s;
  jb(1, 0) = s;
  jb(1, 1) = c;
  OdometryIncrement out;
  out.begin_ns = a.begin_ns;
  out.end_ns = b.end_ns;
  out.delta = a.delta.compose(b.delta);
  out.covariance = ja * a.covariance * ja.transpose() + jb * b.covariance * jb.transpose();
  symmetrize(out.covariance);
  return out;
}

std::pair<OdometryIncrement, OdometryIncrement> splitIncrement(const OdometryIncrement& increment,
                                                               std::int64_t at_ns) {
  const double alpha = static_cast<double>(at_ns - increment.begin_ns) /
                       static_cast<double>(increment.end_ns - increment.begin_ns);
  OdometryIncrement first = increment;
  first.end_ns = at_ns;
  first.delta = {increment.delta.x_m * alpha, increment.delta.y_m * alpha,
                 increment.delta.yaw_rad * alpha};
  first.covariance = increment.covariance * alpha;
  OdometryIncrement second = increment;
  second.begin_ns = at_ns;
  second.delta = first.delta.between(increment.delta);
  second.covariance = increment.covariance * (1.0 - alpha);
  return {first, second};
}

Eigen::Matrix3d OdometryNoise::covarianceOf(const core::Pose2& delta) const {
  const double distance = std::hypot(delta.x_m, delta.y_m);
  const double along = std::max(floor, std::sqrt(along_per_m * distance * along_per_m * distance +
                                                 along_per_sqrt_m * along_per_sqrt_m * distance));
  const double across = std::max(floor, across_per_m * distance);
  const double yaw = std::max(floor, yaw_per_m * distance + yaw_per_rad * std::abs(delta.yaw_rad));
  return Eigen::Vector3d(along * along, across * across, yaw * yaw).asDiagonal();
}

OdometryIncrement fuseIncrements(const OdometryIncrement& a, const OdometryIncrement& b) {
  if (!isSpd(b.covariance)) return a;
  if (!isSpd(a.covariance)) return b;
  const Eigen::Matrix3d ia = a.covariance.inverse();
  const Eigen::Matrix3d ib = b.covariance.inverse();
  OdometryIncrement out = a;
  out.covariance = (ia + ib).inverse();
  symmetrize(out.covariance);
  const Eigen::Vector3d za(a.delta.x_m, a.delta.y_m, a.delta.yaw_rad);
  // b's angle taken on the same side of the circle as a's.
  const Eigen::Vector3d zb(b.delta.x_m, b.delta.y_m,
                           a.delta.yaw_rad + core::wrapAngleRad(b.delta.yaw_rad - a.delta.yaw_rad));
  const Eigen::Vector3d z = out.covariance * (ia * za + ib * zb);
  out.delta = {z.x(), z.y(), core::wrapAngleRad(z.z())};
  return out;
}

PoseFilter::PoseFilter(const PoseFilterOptions& options) : options_(options) {}

void PoseFilter::initialize(const core::Pose2WithCovariance& pose, std::int64_t stamp_ns) {
  x_ = State::Zero();
  x_ << pose.pose.x_m, pose.pose.y_m, core::wrapAngleRad(pose.pose.yaw_rad), 0.0, 0.0;
  p_ = Covariance::Zero();
  p_.topLeftCorner<3, 3>() = pose.covariance;
  p_(3, 3) = 0.25;  // up to about half a metre per second, unknown
  p_(4, 4) = 0.25;
  symmetrize(p_);
  t_ns_ = stamp_ns;
  history_.clear();
  pending_.clear();
  initialized_ = true;
  health_.last_fix_ns = stamp_ns;
}

void PoseFilter::applyIncrement(const OdometryIncrement& increment) {
  Entry entry{increment, x_, p_, t_ns_, false};
  const double th = x_(2);
  const double c = std::cos(th);
  const double s = std::sin(th);
  const double dx = increment.delta.x_m;
  const double dy = increment.delta.y_m;
  const double dt =
      std::max(1e-6, static_cast<double>(increment.end_ns - increment.begin_ns) * 1e-9);
  Eigen::Matrix<double, 5, 5> f = Eigen::Matrix<double, 5, 5>::Identity();
  f(0, 2) = -s * dx - c * dy;
  f(1, 2) = c * dx - s * dy;
  f(3, 3) = 0.0;  // the velocity is replaced by this increment's
  f(4, 4) = 0.0;
  Eigen::Matrix<double, 5, 3> g = Eigen::Matrix<double, 5, 3>::Zero();
  g(0, 0) = c;
  g(0, 1) = -s;
  g(1, 0) = s;
  g(1, 1) = c;
  g(2, 2) = 1.0;
  g(3, 0) = 1.0 / dt;
  g(4, 2) = 1.0 / dt;
  x_(0) += c * dx - s * dy;
  x_(1) += s * dx + c * dy;
  x_(2) = core::wrapAngleRad(th + increment.delta.yaw_rad);
  x_(3) = dx / dt;
  x_(4) = increment.delta.yaw_rad / dt;
  p_ = f * p_ * f.transpose() + g * increment.covariance * g.transpose();
  symmetrize(p_);
  t_ns_ = increment.end_ns;
  history_.push_back(entry);
  while (!history_.empty() && history_.front().increment.end_ns < t_ns_ - options_.history_ns)
    history_.pop_front();
}

// Constant velocity from the filter's time to stamp_ns, recorded as an increment of its own
// (covariance zero: the growth is the velocity's, carried by the Jacobian, plus random walk).
void PoseFilter::bridgeTo(std::int64_t stamp_ns) {
  if (stamp_ns <= t_ns_) return;
  Entry entry{{t_ns_, stamp_ns, {}, Eigen::Matrix3d::Zero()}, x_, p_, t_ns_, true};
  extrapolate(x_, p_, static_cast<double>(stamp_ns - t_ns_) * 1e-9,
              options_.velocity_noise_per_s * options_.velocity_noise_per_s);
  t_ns_ = stamp_ns;
  history_.push_back(entry);
}

bool PoseFilter::predict(const OdometryIncrement& increment) {
  if (!initialized_) return false;
  if (!increment.delta.isFinite() || !increment.covariance.allFinite() ||
      increment.end_ns <= increment.begin_ns || increment.begin_ns < t_ns_) {
    return false;
  }
  bridgeTo(increment.begin_ns);
  applyIncrement(increment);
  applyPendingUpTo(t_ns_);
  return true;
}

void PoseFilter::applyPendingUpTo(std::int64_t stamp_ns) {
  std::sort(pending_.begin(), pending_.end(),
            [](const PendingFix& a, const PendingFix& b) { return a.stamp_ns < b.stamp_ns; });
  while (!pending_.empty() && pending_.front().stamp_ns <= stamp_ns) {
    const PendingFix fix = pending_.front();
    pending_.erase(pending_.begin());
    (void)correct(fix.fix, fix.stamp_ns);
  }
}

FixOutcome PoseFilter::update(const core::Pose2WithCovariance& fix) {
  Eigen::Vector3d nu(fix.pose.x_m - x_(0), fix.pose.y_m - x_(1),
                     core::wrapAngleRad(fix.pose.yaw_rad - x_(2)));
  const Eigen::Matrix3d s = p_.topLeftCorner<3, 3>() + fix.covariance;
  const Eigen::LDLT<Eigen::Matrix3d> s_ldlt(s);
  const double d2 = nu.dot(s_ldlt.solve(nu));
  health_.last_mahalanobis_sq = d2;
  if (!(d2 <= options_.gate_chi2)) return FixOutcome::RejectedGate;
  const Eigen::Matrix<double, 5, 3> k = s_ldlt.solve(p_.leftCols<3>().transpose()).transpose();
  x_ += k * nu;
  x_(2) = core::wrapAngleRad(x_(2));
  Eigen::Matrix<double, 5, 5> ikh = Eigen::Matrix<double, 5, 5>::Identity();
  ikh.leftCols<3>() -= k;
  p_ = ikh * p_ * ikh.transpose() + k * fix.covariance * k.transpose();
  symmetrize(p_);
  return FixOutcome::Applied;
}

FixOutcome PoseFilter::correct(const core::Pose2WithCovariance& fix, std::int64_t stamp_ns) {
  if (!fix.pose.isFinite() || !isSpd(fix.covariance)) {
    ++health_.fixes_invalid;
    return FixOutcome::RejectedInvalid;
  }
  if (!initialized_) return FixOutcome::RejectedNotStarted;
  if (stamp_ns > t_ns_) {
    if (pending_.size() >= options_.max_pending) pending_.erase(pending_.begin());
    pending_.push_back({fix, stamp_ns});
    return FixOutcome::Pending;
  }
  FixOutcome outcome = FixOutcome::Applied;
  if (stamp_ns == t_ns_) {
    outcome = update(fix);
  } else {
    // Late: back to the increment that spans the stamp, split it there, apply, replay.
    auto spans = std::find_if(history_.begin(), history_.end(), [&](const Entry& e) {
      return e.t_before <= stamp_ns && stamp_ns < e.increment.end_ns;
    });
    if (spans == history_.end()) {
      ++health_.fixes_rejected_old;
      return FixOutcome::RejectedTooOld;
    }
    std::vector<Entry> replay(spans, history_.end());
    history_.erase(spans, history_.end());
    x_ = replay.front().x_before;
    p_ = replay.front().p_before;
    t_ns_ = replay.front().t_before;
    const OdometryIncrement whole = replay.front().increment;
    const bool whole_is_bridge = replay.front().bridge;
    if (stamp_ns > t_ns_) {
      if (whole_is_bridge) {
        bridgeTo(stamp_ns);
      } else {
        applyIncrement(splitIncrement(whole, stamp_ns).first);
      }
    }
    outcome = update(fix);
    if (whole_is_bridge) {
      bridgeTo(whole.end_ns);
    } else if (t_ns_ > whole.begin_ns) {
      applyIncrement(splitIncrement(whole, stamp_ns).second);
    } else {
      applyIncrement(whole);
    }
    for (std::size_t i = 1; i < replay.size(); ++i) {
      if (replay[i].bridge) {
        bridgeTo(replay[i].increment.end_ns);
      } else {
        bridgeTo(replay[i].increment.begin_ns);
        applyIncrement(replay[i].increment);
      }
    }
  }
  if (outcome == FixOutcome::Applied) {
    ++health_.fixes_applied;
    health_.last_fix_ns = std::max(health_.last_fix_ns, stamp_ns);
  } else {
    ++health_.fixes_rejected_gate;
  }
  return outcome;
}

core::Pose2WithCovariance PoseFilter::pose() const {
  core::Pose2WithCovariance out;
  out.pose = {x_(0), x_(1), x_(2)};
  out.covariance = p_.topLeftCorner<3, 3>();
  return out;
}

core::Pose2WithCovariance PoseFilter::poseAt(std::int64_t stamp_ns) const {
  State x = x_;
  Covariance p = p_;
  if (stamp_ns > t_ns_) {
    extrapolate(x, p, static_cast<double>(stamp_ns - t_ns_) * 1e-9,
                options_.velocity_noise_per_s * options_.velocity_noise_per_s);
  }
  core::Pose2WithCovariance out;
  out.pose = {x(0), x(1), x(2)};
  out.covariance = p.topLeftCorner<3, 3>();
  return out;
}

}  // namespace apscr::localization
