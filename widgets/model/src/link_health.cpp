#include "apscr/widgets/model/link_health.hpp"

#include "apscr/core/text.hpp"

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
      view.text = text::arg(text::translate("Link", "Waiting for the robot: no heartbeat yet (%1)"),
                            {seconds(waited)});
    } else {
      view.state = LinkState::Down;
      view.text = text::arg(
          text::translate(
              "Link", "Link down: no heartbeat from the robot since the station started %1 ago"),
          {seconds(waited)});
    }
    return view;
  }
  const core::Duration age = now - *last_heartbeat;
  view.heartbeat_age = age;
  if (age >= options.down_after) {
    view.state = LinkState::Down;
    view.text = text::arg(text::translate("Link", "Link down: last robot heartbeat %1 ago"),
                          {seconds(age)});
  } else if (age >= options.stale_after) {
    view.state = LinkState::Stale;
    view.text =
        text::arg(text::translate("Link", "Link late: robot heartbeat %1 ago"), {secondsFine(age)});
  } else {
    view.state = LinkState::Up;
    view.text =
        text::arg(text::translate("Link", "Link up: robot heartbeat %1 ago"), {secondsFine(age)});
  }
  if (replay && view.state != LinkState::Down) {
    view.state = LinkState::Replay;
    view.text = text::arg(text::translate("Link",
                                          "REPLAY, not a live robot: a recording is played on this "
                                          "partition (heartbeat %1 ago); commands are not offered"),
                          {secondsFine(age)});
  }
  return view;
}

std::string streamAgesText(core::SteadyTime now, const std::vector<StreamAge>& streams,
                           bool* stale) {
  std::string out;
  bool any_stale = false;
  for (const StreamAge& s : streams) {
    if (!out.empty()) out += " \u00b7 ";
    if (!s.received) {
      out += text::arg(text::translate("Link", "%1 none yet"), {s.name});
      continue;
    }
    const core::Duration age = now - *s.received;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f s", core::toSeconds(age));
    if (age > s.stale_after) {
      any_stale = true;
      out += text::arg(text::translate("Link", "%1 STALE %2"), {s.name, buf});
    } else {
      out += std::string(s.name) + " " + buf;
    }
  }
  if (stale != nullptr) *stale = any_stale;
  return out;
}

}  // namespace apscr::widgets::model
