#include "apscr/widgets/model/localization_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apscr::widgets::model {
namespace {}  // namespace

bool localizationWarning(const core::Pose2WithCovariance& pose,
                         const core::LocalizationHealth& health, const LocalizationLimits& limits) {
  return !health.localized || health.since_fix_s > limits.warn_since_fix_s ||
         pose.positionSigma() > limits.warn_sigma_m;
}

std::string localizationText(const core::Pose2WithCovariance& pose,
                             const core::LocalizationHealth& health,
                             const LocalizationLimits& limits) {
  char buf[256];
  std::string out;
  const double sigma_m = pose.positionSigma();
  if (!health.localized) {
    out = "Not localized yet: no landmark fix, the start position only. ";
  } else if (health.since_fix_s > limits.warn_since_fix_s) {
    std::snprintf(buf, sizeof buf, "No landmark fix for %.0f s: dead reckoning. ",
                  health.since_fix_s);
    out = buf;
  } else if (sigma_m > limits.warn_sigma_m) {
    out = "Position uncertain. ";
  }
  std::snprintf(buf, sizeof buf, "+-%.1f mm, +-%.2f deg", sigma_m * 1e3,
                core::radToDeg(std::sqrt(std::max(0.0, pose.covariance(2, 2)))));
  out += buf;
  if (health.localized) {
    std::snprintf(buf, sizeof buf, "   fix %.1f s ago", health.since_fix_s);
    out += buf;
  }
  if (health.fixes_rejected > 0) {
    std::snprintf(buf, sizeof buf, "   %u rejected", health.fixes_rejected);
    out += buf;
  }
  if (health.vo_frames > 0) {
    std::snprintf(buf, sizeof buf, "   forward camera %s (%d inliers)",
                  health.visual_odometry ? "tracking" : "lost", health.vo_inliers);
    out += buf;
  } else {
    out += "   no forward camera";
  }
  return out;
}

}  // namespace apscr::widgets::model
