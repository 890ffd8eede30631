#include "apscr/widgets/model/link_health.hpp"

#include <cstdio>

namespace apscr::widgets::model {
namespace {
std::string seconds(core::Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f s", core::toSeconds(d));
  return buf;
}
std::string secondsFine(core::Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f s", core::toSeconds(d));
  return buf;
}
}  // namespace

LinkHealthView evaluateLinkHealth(core::SteadyTime now, core::SteadyTime started,
                                  std::optional<core::SteadyTime> last_heartbeat, bool replay,
                                  const LinkHealthOptions& options) {
  LinkHealthView view;
  if (!last_heartbeat) {
    const core::Duration waited = now - started;
    if (waited < options.down_after) {
      view.state = LinkState::Waiting;
      view.text = "Waiting for the robot: no heartbeat yet (" + seconds(waited) + ")";
    } else {
      view.state = LinkState::Down;
      view.text = "Link down: no heartbeat from the robot since the station started " +
                  seconds(waited) + " ago";
    }
    return view;
  }
  const core::Duration age = now - *last_heartbeat;
  view.heartbeat_age = age;
  if (age >= options.down_after) {
    view.state = LinkState::Down;
    view.text = "Link down: last robot heartbeat " + seconds(age) + " ago";
  } else if (age >= options.stale_after) {
    view.state = LinkState::Stale;
    view.text = "Link late: robot heartbeat " + secondsFine(age) + " ago";
  } else {
    view.state = LinkState::Up;
    view.text = "Link up: robot heartbeat " + secondsFine(age) + " ago";
  }
  if (replay && view.state != LinkState::Down) {
    view.state = LinkState::Replay;
    view.text = "REPLAY, not a live robot: a recording is played on this partition (heartbeat " +
                secondsFine(age) + " ago); commands are not offered";
  }
  return view;
}

std::string streamAgesText(core::SteadyTime now, const std::vector<StreamAge>& streams,
                           bool* stale) {
  std::string out;
  bool any_stale = false;
  for (const StreamAge& s : streams) {
    if (!out.empty()) out += " \u00b7 ";
    out += s.name;
    if (!s.received) {
      out += " none yet";
      continue;
    }
    const core::Duration age = now - *s.received;
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.2f s", core::toSeconds(age));
    if (age > s.stale_after) {
      any_stale = true;
      out += " STALE";
    }
    out += buf;
  }
  if (stale != nullptr) *stale = any_stale;
  return out;
}

}  // namespace apscr::widgets::model
