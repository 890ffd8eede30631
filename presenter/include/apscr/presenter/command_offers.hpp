#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/widgets/model/procedure_view.hpp"

#include <array>
#include <optional>
#include <string>

namespace apscr::presenter {

/// What the station offers the operator at one refresh: every command, enabled or why not,
/// and whether the pad and the gamepad drive. One decision for all of them, from the robot's
/// published blockers, the link, the state's age, who holds control, and whether a recording
/// is shown: then nothing is offered but the emergency stop, which always goes to the live
/// robot (and is never disabled).
struct CommandOffers {
  std::array<widgets::model::CommandOffer, core::kCommandKindCount> command{};
  widgets::model::CommandOffer drive;  ///< the pad, the arrow keys and the gamepad
  std::string control_text;            ///< who holds control ("Control: this station", ...)
  bool this_station_holds = false;

  [[nodiscard]] const widgets::model::CommandOffer& of(core::CommandKind kind) const {
    return command[static_cast<std::size_t>(kind)];
  }
};

/// What a disabled command says while a recording is reviewed: in English (the source of
/// reviewingWhy(), which must say the same).
inline constexpr const char* kReviewingWhy =
    "Reviewing a recording: close the review to command the robot (the emergency stop still "
    "stops the live robot)";
/// kReviewingWhy in the operator's language (text::translate): what the station shows.
[[nodiscard]] std::string reviewingWhy();

/// What a disabled command says while nobody is signed in at a station that requires it: in
/// English (the source of signedOutWhy(), which must say the same).
inline constexpr const char* kSignedOutWhy =
    "Nobody is signed in: sign in by name to command the robot (the emergency stop works "
    "without)";
/// kSignedOutWhy in the operator's language (text::translate): what the station shows.
[[nodiscard]] std::string signedOutWhy();

/// `state` is the one shown (a reviewed one while reviewing), `fresh` its age's verdict,
/// `link_up` the live link's, `origin` what the robot calls this station. `only_stop_why`:
/// empty, or why nothing but the emergency stop is offered now (reviewingWhy(), signedOutWhy()).
[[nodiscard]] CommandOffers commandOffers(const std::optional<core::RobotStatus>& state, bool fresh,
                                          bool link_up, const std::string& only_stop_why,
                                          const std::string& origin);

}  // namespace apscr::presenter
