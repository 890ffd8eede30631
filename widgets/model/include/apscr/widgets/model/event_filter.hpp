#pragma once

#include "apscr/core/robot_events.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace apscr::widgets::model {

/// What the event log shows: one kind or all, and entries containing a text (any case).
struct EventFilter {
  std::optional<core::RobotEventKind> kind;  ///< nullopt: every kind
  std::string text;                          ///< empty: any text
};

/// True when an entry of `kind` with `text` passes the filter.
[[nodiscard]] bool eventMatches(const EventFilter& filter, core::RobotEventKind kind,
                                std::string_view text);

}  // namespace apscr::widgets::model
