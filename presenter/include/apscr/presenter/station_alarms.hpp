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

/// The station's alarms, from what each refresh knows (docs/operator_guide.md, "Alarms"):
/// - `fault:<cause>`: high, safety; the live robot reports the fault latched.
/// - `link`: high, safety; the link went down after the robot was heard (3 s off-delay, so a
///   link on the edge of its threshold does not chatter).
/// - `command:<id>`: medium (the emergency stop's: high, safety); a command the operator gave
///   was refused, not answered, or not sent. A one-off: it goes with its acknowledgement.
/// - `stream:<name>`: medium; the live pose, state, fix or camera is stale while the link is
///   up (1 s on, 3 s off).
/// - `ir-quality`: low while the ceiling image is degraded, medium while poor (2 s on, 5 s
///   off); one alarm whose priority follows the image.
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
