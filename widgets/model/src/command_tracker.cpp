#include "apscr/widgets/model/command_tracker.hpp"

#include "apscr/core/text.hpp"
#include "apscr/widgets/model/shown_names.hpp"

#include <cstdio>

namespace apscr::widgets::model {

std::string_view commandStateName(CommandState state) {
  switch (state) {
    case CommandState::Pending: return "pending";
    case CommandState::Accepted: return "accepted";
    case CommandState::Rejected: return "rejected";
    case CommandState::Done: return "done";
    case CommandState::TimedOut: return "timed out";
    case CommandState::NotSent: return "NOT SENT";
  }
  return "unknown";
}

void CommandTracker::onSent(const core::OperatorCommand& command, core::SteadyTime now) {
  commands_.push_back({command, CommandState::Pending, {}, now, std::nullopt});
  while (commands_.size() > keep_) commands_.pop_front();
}

void CommandTracker::onNotSent(const core::OperatorCommand& command, std::string why,
                               core::SteadyTime now) {
  commands_.push_back({command, CommandState::NotSent, std::move(why), now, std::nullopt});
  while (commands_.size() > keep_) commands_.pop_front();
}

bool CommandTracker::onAck(const core::CommandAck& ack, core::SteadyTime now) {
  for (auto& tracked : commands_) {
    if (tracked.command.command_id != ack.command_id) continue;
    if (tracked.state != CommandState::Pending) return false;
    switch (ack.result) {
      case core::AckResult::Accepted: tracked.state = CommandState::Accepted; break;
      case core::AckResult::Rejected: tracked.state = CommandState::Rejected; break;
      case core::AckResult::Done: tracked.state = CommandState::Done; break;
    }
    tracked.reason = ack.reason;
    tracked.answered_at = now;
    return true;
  }
  return false;
}

void CommandTracker::expire(core::SteadyTime now) {
  for (auto& tracked : commands_) {
    if (tracked.state == CommandState::Pending && now - tracked.sent_at >= ack_timeout_) {
      tracked.state = CommandState::TimedOut;
      tracked.reason = text::translate("Commands", "no acknowledgement from the robot");
    }
  }
}

std::string CommandTracker::latestText() const {
  const TrackedCommand* t = latest();
  if (t == nullptr) return text::translate("Commands", "No command sent yet");
  std::string text = shownCommandKind(t->command.kind) + ": " + shownCommandState(t->state);
  if (t->answered_at) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.0f", core::toSeconds(*t->answered_at - t->sent_at) * 1000.0);
    text = text::arg(text::translate("Commands", "%1 in %2 ms"), {text, buf});
  }
  if (!t->reason.empty()) text += " - " + t->reason;
  return text;
}

}  // namespace apscr::widgets::model
