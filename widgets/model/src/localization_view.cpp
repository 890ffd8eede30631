#include "apscr/widgets/model/localization_view.hpp"

#include "apscr/core/text.hpp"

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
    out = text::translate("Localization",
                          "Not localized yet: no landmark fix, the start position only.") +
          " ";
  } else if (health.since_fix_s > limits.warn_since_fix_s) {
    std::snprintf(buf, sizeof buf, "%.0f", health.since_fix_s);
    out = text::arg(text::translate("Localization", "No landmark fix for %1 s: dead reckoning."),
                    {buf}) +
          " ";
  } else if (sigma_m > limits.warn_sigma_m) {
    out = text::translate("Localization", "Position uncertain.") + " ";
  }
  std::snprintf(buf, sizeof buf, "+-%.1f mm, +-%.2f deg", sigma_m * 1e3,
                core::radToDeg(std::sqrt(std::max(0.0, pose.covariance(2, 2)))));
  out += buf;
  if (health.localized) {
    std::snprintf(buf, sizeof buf, "%.1f", health.since_fix_s);
    out += "   " + text::arg(text::translate("Localization", "fix %1 s ago"), {buf});
  }
  if (health.fixes_rejected > 0) {
    out += "   " + text::arg(text::translate("Localization", "%1 rejected"),
                             {std::to_string(health.fixes_rejected)});
  }
  if (health.vo_frames > 0) {
    const std::string inliers = std::to_string(health.vo_inliers);
    out += "   " +
           (health.visual_odometry
                ? text::arg(text::translate("Localization", "forward camera tracking (%1 inliers)"),
                            {inliers})
                : text::arg(text::translate("Localization", "forward camera lost (%1 inliers)"),
                            {inliers}));
  } else {
    out += "   " + text::translate("Localization", "no forward camera");
  }
  return out;
}

}  // namespace apscr::widgets::model
