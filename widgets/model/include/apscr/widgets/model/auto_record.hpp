#pragma once

#include "apscr/core/robot_enums.hpp"
#include "apscr/core/time.hpp"

#include <chrono>
#include <optional>

namespace apscr::widgets::model {

/// What the station's recorder should do now.
enum class RecordAction { None, StartAutomatic, StopAutomatic };

/// Automatic recording of every autonomous cut: a recording starts when the robot enters
/// autonomous mode and stops once it has been out of it for `linger` (so the aftermath of a
/// fault or an abort is in the file). A recording the operator started by hand is never
/// stopped by this; while one runs, no automatic one starts. Qt-free; the station calls
/// update() on every refresh with its own clock.
class AutoRecord {
 public:
  explicit AutoRecord(std::chrono::milliseconds linger = std::chrono::seconds(5))
      : linger_(linger) {}

  /// `mode`: the robot's mode, nullopt without a state;
  /// `recording`: whether any recording runs now; `automatic`: whether it is ours.
  [[nodiscard]] RecordAction update(std::optional<core::Mode> mode, bool recording, bool automatic,
                                    core::SteadyTime now);

 private:
  std::chrono::milliseconds linger_;
  std::optional<core::SteadyTime> left_autonomous_;
  bool was_autonomous_ = false;
};

}  // namespace apscr::widgets::model
