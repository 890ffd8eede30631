#include "apscr/behaviors/positioning.hpp"

#include <cmath>
#include <cstdio>

namespace apscr::behaviors {

std::string_view positionSourceName(PositionSource source) {
  switch (source) {
    case PositionSource::FusedPose: return "fused pose";
    case PositionSource::TravelEncoder: return "travel encoder";
  }
  return "unknown";
}

std::optional<std::string> Positioning::compare(const Reference& from, double fused_m,
                                                double encoder_m, bool landmarks_recent,
                                                const char* over) const {
  const double encoder_travel = encoder_m - from.encoder_m;
  const double off = (fused_m - from.fused_m) - encoder_travel;
  const double bound =
      options_.disagreement_m + options_.disagreement_per_m * std::abs(encoder_travel);
  if (!(std::abs(off) <= bound)) {
    char text[320];
    if (landmarks_recent) {
      std::snprintf(text, sizeof text,
                    "distrusting the travel encoder: over %s %.2f m it differs by %.0f mm from "
                    "the fused pose, which has landmark fixes (bound %.0f mm): wheel slip or a "
                    "wrong scale",
                    over, std::abs(encoder_travel), off * 1000.0, bound * 1000.0);
    } else {
      std::snprintf(text, sizeof text,
                    "distrusting the fused pose: without a recent landmark fix it differs by "
                    "%.0f mm from the travel encoder over %s %.2f m (bound %.0f mm)",
                    off * 1000.0, over, std::abs(encoder_travel), bound * 1000.0);
    }
    return std::string(text);
  }
  return std::nullopt;
}

void Positioning::update(const core::Stamped<double>& encoder, core::SteadyTime now) {
  const bool encoder_ok = encoder.valid && std::isfinite(encoder.value);
  char why[160] = "";
  bool usable = false;
  if (!fused_) {
    std::snprintf(why, sizeof why, "no fused pose");
  } else if (!std::isfinite(fused_->x_m) || !std::isfinite(fused_->sigma_m) ||
             fused_->sigma_m < 0.0) {
    std::snprintf(why, sizeof why, "the fused pose is not a number");
  } else if (fused_->stamp > now + options_.max_future) {
    std::snprintf(why, sizeof why, "the fused pose is stamped in the future");
  } else if (now - fused_->stamp > options_.max_age) {
    std::snprintf(why, sizeof why, "the fused pose is %.1f s old",
                  core::toSeconds(now - fused_->stamp));
  } else if (fused_->sigma_m > options_.max_sigma_m) {
    std::snprintf(why, sizeof why, "the fused pose is uncertain (sigma %.0f mm)",
                  fused_->sigma_m * 1000.0);
  } else if (distrust_fused_ && !fused_->landmarks_recent) {
    // It was found wrong: it positions again only once a landmark fix backs it.
    std::snprintf(why, sizeof why, "the fused pose was distrusted: waiting for a landmark fix");
  } else {
    usable = true;
  }
  if (usable && encoder_ok) {
    distrust_fused_ = false;
    // Against the encoder over the current window and since the last reset: the window
    // catches a jump, the whole catches a drift that each window's allowance would pass. The
    // references are kept through a fallback, so a jump while the encoder positioned the robot
    // is compared when the fused pose comes back.
    if (!window_) window_ = Reference{fused_->x_m, encoder.value};
    if (!origin_) origin_ = Reference{fused_->x_m, encoder.value};
    if (!disagreement_) {
      disagreement_ =
          compare(*window_, fused_->x_m, encoder.value, fused_->landmarks_recent, "its last");
    }
    if (!disagreement_) {
      disagreement_ =
          compare(*origin_, fused_->x_m, encoder.value, fused_->landmarks_recent, "the whole");
    }
    if (disagreement_ && !fused_->landmarks_recent) distrust_fused_ = true;
    if (std::abs(encoder.value - window_->encoder_m) >= options_.window_m) {
      window_ = Reference{fused_->x_m, encoder.value};
    }
  }
  if (usable) {
    x_m_ = fused_->x_m;
    source_ = PositionSource::FusedPose;
    fallback_.clear();
    if (encoder_ok) offset_m_ = fused_->x_m - encoder.value;
    return;
  }
  // The encoder, carried on from where the fused pose last put the robot.
  source_ = PositionSource::TravelEncoder;
  fallback_ = why;
  if (encoder_ok) x_m_ = encoder.value + offset_m_;
}

}  // namespace apscr::behaviors
