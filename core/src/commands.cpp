#include "apscr/core/commands.hpp"

#include <array>
#include <cstdio>

namespace apscr::core {
namespace {
constexpr std::array<std::string_view, kCommandKindCount> kCommandNames = {
    "moving-forward", "confirm-preheat", "pause",           "resume",
    "abort",          "reset",           "autonomous-mode", "manual-mode",
    "take-control",   "release-control", "emergency-stop"};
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
