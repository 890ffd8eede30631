#pragma once

#include "apscr/core/localization_fix.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace apscr::link {

/// The ceiling camera's frame and its landmark fix travel as two topics: the fix at the
/// camera's rate, as soon as it is made; the frame at most 10 Hz, after it. They are joined
/// here and only here, by the robot's stamp of the capture both came from, for the live link
/// (StationLink) and a review (SessionReview) alike: a frame is shown with the detections made
/// from it, never with a newer fix's.
class FrameFixJoin {
 public:
  /// Fixes kept for frames still to come: about two seconds at the camera's 30 Hz.
  static constexpr std::size_t kKept = 64;

  /// A fix arrived; the oldest kept goes past kKept. A fix with the stamp of one kept replaces it.
  void addFix(const core::LocalizationFix& fix);
  /// The fix made from the frame stamped `robot_ns`, when it arrived and is still kept.
  [[nodiscard]] std::optional<core::LocalizationFix> fixOf(std::int64_t robot_ns) const;

 private:
  std::deque<core::LocalizationFix> fixes_;  // in arrival order
};

}  // namespace apscr::link
