#pragma once

#include "apscr/core/time.hpp"

#include <chrono>
#include <optional>

namespace apscr::widgets::model {

/// A control that acts only after being held for a while (Moving Forward: about 2 s, with a
/// gloved hand or a key), so that a brush or a slip does not confirm. It fires once per hold;
/// letting go early, losing the offer or the focus cancels. Times come from the caller (the
/// station's clock), so tests run it without waiting.
class HoldToConfirm {
 public:
  explicit HoldToConfirm(core::Duration hold = std::chrono::milliseconds(2000)) : hold_(hold) {}

  /// Pressed at `now` (ignored while not offered or already held).
  void press(core::SteadyTime now);
  /// Let go (or cancelled): the hold starts over.
  void release();
  /// Whether the robot asks for it now; a hold in progress is cancelled when the offer goes.
  void setOffered(bool offered);
  /// Call at every refresh: true exactly once, when the hold has lasted long enough.
  [[nodiscard]] bool update(core::SteadyTime now);
  /// How far the hold is, 0..1 (0 when not held).
  [[nodiscard]] double progress(core::SteadyTime now) const;
  [[nodiscard]] bool held() const { return since_.has_value(); }
  [[nodiscard]] bool offered() const { return offered_; }
  [[nodiscard]] core::Duration holdTime() const { return hold_; }

 private:
  core::Duration hold_;
  bool offered_ = false;
  bool fired_ = false;  ///< this hold has confirmed; it must be let go before the next
  std::optional<core::SteadyTime> since_;
};

}  // namespace apscr::widgets::model
