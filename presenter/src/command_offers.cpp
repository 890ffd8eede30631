#include "apscr/presenter/command_offers.hpp"

#include "apscr/core/text.hpp"
#include "apscr/widgets/model/teleop_view.hpp"

namespace apscr::presenter {

std::string reviewingWhy() {
  return text::translate("Commands",
                         "Reviewing a recording: close the review to command the robot (the "
                         "emergency stop still stops the live robot)");
}

std::string signedOutWhy() {
  return text::translate("Commands",
                         "Nobody is signed in: sign in by name to command the robot (the "
                         "emergency stop works without)");
}

CommandOffers commandOffers(const std::optional<core::RobotStatus>& state, bool fresh, bool link_up,
                            const std::string& only_stop_why, const std::string& origin) {
  CommandOffers o;
  const bool only_stop = !only_stop_why.empty();
  for (int i = 0; i < core::kCommandKindCount; ++i) {
    const auto kind = static_cast<core::CommandKind>(i);
    o.command[static_cast<std::size_t>(i)] =
        only_stop ? widgets::model::CommandOffer{false, only_stop_why}
                  : widgets::model::commandOffer(state, fresh, link_up, kind);
  }
  const widgets::model::TeleopView teleop =
      widgets::model::teleopView(state, fresh, link_up, origin);
  o.control_text = teleop.control_text;
  o.this_station_holds = teleop.this_station_holds;
  if (only_stop) {
    o.drive = {false, only_stop_why};
  } else {
    // Control is taken by another station and released by the one holding it.
    if (teleop.this_station_holds) {
      o.command[static_cast<std::size_t>(core::CommandKind::TakeControl)] = {
          false, text::translate("Commands", "this station holds control")};
    } else {
      o.command[static_cast<std::size_t>(core::CommandKind::ReleaseControl)] = {
          false, text::translate("Commands", "only the station holding control may release it")};
    }
    o.drive = teleop.pad_enabled ? widgets::model::CommandOffer{true, {}}
                                 : widgets::model::CommandOffer{false, teleop.control_text};
  }
  // Whatever else holds, the emergency stop is offered.
  o.command[static_cast<std::size_t>(core::CommandKind::EmergencyStop)] = {true, {}};
  return o;
}

}  // namespace apscr::presenter
