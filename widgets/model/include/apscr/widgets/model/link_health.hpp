#pragma once

#include "apscr/core/time.hpp"

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

enum class LinkState {
  Waiting,  ///< nothing heard from the robot yet, still within the start-up grace
  Up,       ///< heartbeats arrive on time
  Stale,    ///< the last heartbeat is late
  Down,     ///< no heartbeat for longer than the down threshold (or never, after the grace)
  Replay,   ///< heartbeats arrive, from a recording played back: no robot to command
};

struct LinkHealthOptions {
  std::chrono::milliseconds stale_after{300};  ///< three robot heartbeats missed
  std::chrono::milliseconds down_after{1000};
};

/// What the station says about its link to the robot, from the arrival time of the robot's
/// newest heartbeat on the station's clock. Qt-free; the link indicator shows it.
struct LinkHealthView {
  LinkState state = LinkState::Waiting;
  std::optional<core::Duration> heartbeat_age;  ///< nullopt when none has arrived
  std::string text;  ///< one line for the operator, e.g. "Link up: robot heartbeat 0.04 s ago"
};

/// `started` is when the station began listening; `last_heartbeat` the newest arrival;
/// `replay` whether that heartbeat says it comes from a recording played back (never Up then).
[[nodiscard]] LinkHealthView evaluateLinkHealth(core::SteadyTime now, core::SteadyTime started,
                                                std::optional<core::SteadyTime> last_heartbeat,
                                                bool replay = false,
                                                const LinkHealthOptions& options = {});

/// The age of one stream the station receives, and whether it is stale.
struct StreamAge {
  const char* name;                          ///< "pose", "camera", "state", "fix"
  std::optional<core::SteadyTime> received;  ///< newest arrival; nullopt: none yet
  core::Duration stale_after;                ///< older than this is shown as stale
};

/// One line with every stream's age, e.g. "pose 0.02 s · camera 0.08 s · state STALE 1.4 s ·
/// fix none yet"; `stale` is set when any stream that has arrived is stale.
[[nodiscard]] std::string streamAgesText(core::SteadyTime now,
                                         const std::vector<StreamAge>& streams,
                                         bool* stale = nullptr);

}  // namespace apscr::widgets::model
