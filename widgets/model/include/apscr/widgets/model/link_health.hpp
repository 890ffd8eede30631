#pragma once

#include "apscr/core/time.hpp"

#include <chrono>
#include <optional>
#include <string>

namespace apscr::widgets::model {

enum class LinkState {
  Waiting,  ///< nothing heard from the robot yet, still within the start-up grace
  Up,       ///< heartbeats arrive on time
  Stale,    ///< the last heartbeat is late
  Down,     ///< no heartbeat for longer than the down threshold (or never, after the grace)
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

/// `started` is when the station began listening; `last_heartbeat` the newest arrival.
[[nodiscard]] LinkHealthView evaluateLinkHealth(core::SteadyTime now, core::SteadyTime started,
                                                std::optional<core::SteadyTime> last_heartbeat,
                                                const LinkHealthOptions& options = {});

}  // namespace apscr::widgets::model
