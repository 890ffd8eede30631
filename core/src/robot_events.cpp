#include "apscr/core/robot_events.hpp"

#include <algorithm>

namespace apscr::core {

std::string_view robotEventKindName(RobotEventKind kind) {
  switch (kind) {
    case RobotEventKind::Fault: return "fault";
    case RobotEventKind::Command: return "command";
    case RobotEventKind::Behavior: return "behavior";
    case RobotEventKind::Mode: return "mode";
    case RobotEventKind::Simulator: return "simulator";
  }
  return "unknown";
}

std::vector<RobotEvent> stateEvents(const RobotStatus* prev, const RobotStatus& now) {
  std::vector<RobotEvent> out;
  const auto add = [&](RobotEventKind kind, std::string text) {
    out.push_back({now.stamp_ns, 0, kind, std::move(text)});
  };
  if (prev != nullptr && now.mode != prev->mode) {
    add(RobotEventKind::Mode,
        "mode: " + std::string(modeName(prev->mode)) + " -> " + std::string(modeName(now.mode)));
  }
  if (now.behavior && (prev == nullptr || now.behavior != prev->behavior)) {
    add(RobotEventKind::Behavior, "behavior: " + std::string(behaviorName(*now.behavior)));
  }
  for (const FaultReport& f : now.faults) {
    const bool known =
        prev != nullptr &&
        std::any_of(prev->faults.begin(), prev->faults.end(),
                    [&](const FaultReport& g) { return g.cause == f.cause && g.at_ns == f.at_ns; });
    if (!known)
      add(RobotEventKind::Fault, "fault: " + std::string(faultCauseName(f.cause)) +
                                     (f.detail.empty() ? "" : " (" + f.detail + ")"));
  }
  return out;
}

}  // namespace apscr::core
