#pragma once

#include "apscr/core/time.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace apscr::behaviors {

/// The fused pose's position along the fence as the onboard localization gives it (landmarks,
/// visual odometry and the wheels, fused in its filter).
struct FusedPosition {
  double x_m = 0.0;
  double sigma_m = 0.0;           ///< one-sigma uncertainty along the fence
  core::SteadyTime stamp{};       ///< the robot's clock of the pose
  bool landmarks_recent = false;  ///< a ceiling-landmark fix was applied lately
};

/// What positions the robot along the fence.
enum class PositionSource : std::uint8_t {
  FusedPose = 0,      ///< the localization's fused pose
  TravelEncoder = 1,  ///< the travel encoder, from where the fused pose last put it
};
[[nodiscard]] std::string_view positionSourceName(PositionSource source);

struct PositioningOptions {
  /// A fused pose older than this (robot clock), or stamped later than now by more than
  /// max_future, is not used.
  core::Duration max_age = std::chrono::milliseconds(300);
  core::Duration max_future = std::chrono::milliseconds(5);
  double max_sigma_m = 0.05;  ///< nor one less certain than this
  /// The encoder and the fused pose disagree when their travels over the last window differ
  /// by more than disagreement_m plus disagreement_per_m of the window's travel.
  double disagreement_m = 0.05;
  double disagreement_per_m = 0.03;
  double window_m = 2.0;
};

/// The position the procedure drives and plans by: the fused pose while it is fresh and
/// certain, else the travel encoder carried on from where the fused pose last put the robot.
/// It compares the two over every window of travel and over all the travel since the last
/// reset (kept through a fallback, so a jump while the encoder positioned the robot is seen
/// when the fused pose returns); a disagreement beyond the bound is kept (the controller
/// latches it) with which of the two it distrusts. Pure; no clock.
class Positioning {
 public:
  explicit Positioning(PositioningOptions options = {}) : options_(options) {}

  /// The newest fused position, or none (no localization on this robot).
  void setFused(std::optional<FusedPosition> fused) { fused_ = fused; }
  /// One tick: the position from the fused pose or the encoder reading. A reading that is not
  /// finite or not valid leaves the last position (the navigation check stops on it).
  void update(const core::Stamped<double>& encoder, core::SteadyTime now);
  /// After a reset: the comparison starts afresh from here (the offset is kept). A fused pose
  /// found wrong stays distrusted until a landmark fix backs it.
  void rebase() {
    window_.reset();
    origin_.reset();
    disagreement_.reset();
  }

  [[nodiscard]] double x() const { return x_m_; }
  [[nodiscard]] PositionSource source() const { return source_; }
  /// Why the encoder positions the robot now (empty while the fused pose does).
  [[nodiscard]] const std::string& fallbackReason() const { return fallback_; }
  /// The disagreement found, naming what is distrusted; kept until rebase().
  [[nodiscard]] const std::optional<std::string>& disagreement() const { return disagreement_; }
  /// The fused pose minus the encoder, as last measured.
  [[nodiscard]] double encoderOffset() const { return offset_m_; }

 private:
  struct Reference {
    double fused_m;
    double encoder_m;
  };
  [[nodiscard]] std::optional<std::string> compare(const Reference& from, double fused_m,
                                                   double encoder_m, bool landmarks_recent,
                                                   const char* over) const;
  PositioningOptions options_;
  std::optional<FusedPosition> fused_;
  std::optional<Reference> window_;  ///< the current window's start
  std::optional<Reference> origin_;  ///< since the last reset
  bool distrust_fused_ = false;      ///< found wrong; used again after a landmark fix
  std::optional<std::string> disagreement_;
  double x_m_ = 0.0;
  double offset_m_ = 0.0;
  PositionSource source_ = PositionSource::TravelEncoder;
  std::string fallback_ = "no fused pose yet";
};

}  // namespace apscr::behaviors
