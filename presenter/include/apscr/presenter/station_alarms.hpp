#pragma once

#include "apscr/presenter/alarms.hpp"
#include "apscr/presenter/station_presenter.hpp"
#include "apscr/widgets/model/command_tracker.hpp"

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace apscr::presenter {

/// The station's alarms, from what each refresh knows (robot_link/README.md and
/// docs/operator_guide.md list them):
///
/// | alarm | priority | safety | raised when |
/// |---|---|---|---|
/// | `fault:<cause>` | high | yes | the live robot reports the fault latched |
/// | `link` | high | yes | the link went down after the robot was heard |
/// | `command:<id>` | medium (the emergency stop: high, safety) | no | a command the operator gave
/// was refused, not answered, or not sent | | `stream:<name>` | medium | no | the live pose, state,
/// fix or camera stream is stale while the link is up (1 s on, 3 s off) | | `ir-quality:poor`,
/// `ir-quality:degraded` | medium, low | no | the ceiling camera's image degrades detection (2 s
/// on, 5 s off) |
///
/// While a recording is reviewed, the live robot's faults, link and commands still alarm; the
/// streams and the image are the review's, so they do not.
class StationAlarms {
 public:
  /// Raises and clears alarms from one refresh at `utc` (this station's wall clock).
  void refresh(const StationFrame& frame, const widgets::model::CommandTracker& commands,
               std::int64_t utc);
  [[nodiscard]] AlarmBook& book() { return book_; }
  [[nodiscard]] const AlarmBook& book() const { return book_; }
  /// The conditions that hold in `frame` (what refresh gives the book), for tests.
  [[nodiscard]] std::vector<AlarmCondition> conditions(const StationFrame& frame);

 private:
  void alarmCommands(const widgets::model::CommandTracker& commands, core::SteadyTime now,
                     std::int64_t utc);

  AlarmBook book_;
  bool link_was_up_ = false;
  std::set<std::string> commands_alarmed_;  ///< by id, of those the tracker still keeps
  std::int64_t ir_frame_ns_ = -1;           ///< the frame the image's quality is of
  std::optional<AlarmCondition> ir_condition_;
};

}  // namespace apscr::presenter
