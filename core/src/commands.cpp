#include "apscr/core/commands.hpp"

#include <array>
#include <cstdio>

namespace apscr::core {
namespace {
constexpr std::array<std::string_view, kCommandKindCount> kCommandNames = {
    "release-move", "moving-forward",  "pause",           "resume",
    "abort",        "reset",           "autonomous-mode", "manual-mode",
    "take-control", "release-control", "emergency-stop"};
}  // namespace

std::string_view commandKindName(CommandKind kind) {
  const auto i = static_cast<std::size_t>(kind);
  return i < kCommandNames.size() ? kCommandNames[i] : std::string_view{"unknown"};
}

std::optional<CommandKind> parseCommandKind(std::string_view name) {
  for (std::size_t i = 0; i < kCommandNames.size(); ++i) {
    if (kCommandNames[i] == name) return static_cast<CommandKind>(i);
  }
  return std::nullopt;
}

std::string_view legacyCommandKindName(CommandKind kind) {
  switch (kind) {
    case CommandKind::MovingForward: return "confirm-preheat";
    case CommandKind::ReleaseMove: return "moving-forward";
    default: return commandKindName(kind);
  }
}

std::string mapLegacyCommandNames(std::string_view text) {
  // One pass from left to right, so a name already replaced is never replaced again
  // ("confirm-preheat" becomes "moving-forward", which must not become "release-move").
  struct Rename {
    std::string_view from;
    std::string_view to;
  };
  static constexpr std::array<Rename, 5> kRenames{{{"moving-forward", "release-move"},
                                                   {"confirm-preheat", "moving-forward"},
                                                   {"Moving Forward", "Release move"},
                                                   {"Confirm Preheat", "Moving Forward"},
                                                   {"Confirm preheat", "Moving Forward"}}};
  std::string out;
  out.reserve(text.size() + 16);
  std::size_t i = 0;
  while (i < text.size()) {
    bool renamed = false;
    for (const Rename& r : kRenames) {
      if (text.substr(i, r.from.size()) == r.from) {
        out += r.to;
        i += r.from.size();
        renamed = true;
        break;
      }
    }
    if (!renamed) out += text[i++];
  }
  return out;
}

std::string_view ackResultName(AckResult result) {
  switch (result) {
    case AckResult::Accepted: return "accepted";
    case AckResult::Rejected: return "rejected";
    case AckResult::Done: return "done";
  }
  return "unknown";
}

std::string simFaultText(const SimFaultRequest& request) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", request.duration_s);
  return request.fault + " for " + seconds + " s";
}

}  // namespace apscr::core
