#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/time.hpp"

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

namespace apscr::widgets::model {

/// NotSent: the station's write of the command failed; it never left the station.
enum class CommandState { Pending, Accepted, Rejected, Done, TimedOut, NotSent };
[[nodiscard]] std::string_view commandStateName(CommandState state);

/// One command the station sent, and what became of it.
struct TrackedCommand {
  core::OperatorCommand command;
  CommandState state = CommandState::Pending;
  std::string reason;
  core::SteadyTime sent_at{};
  std::optional<core::SteadyTime> answered_at;
};

/// Follows every command from sending to its acknowledgement or timeout, on the station's
/// clock. Qt-free: the command panel shows it; tests drive it with a ManualClock's times.
class CommandTracker {
 public:
  explicit CommandTracker(std::chrono::milliseconds ack_timeout = std::chrono::milliseconds(1000),
                          std::size_t keep = 50)
      : ack_timeout_(ack_timeout), keep_(keep) {}

  void onSent(const core::OperatorCommand& command, core::SteadyTime now);
  /// A command whose write failed (`why`): shown as not sent, never waited for.
  void onNotSent(const core::OperatorCommand& command, std::string why, core::SteadyTime now);
  /// Applies an acknowledgement; returns false when it names no command we sent (ignored),
  /// or a command already answered (the first answer stands).
  bool onAck(const core::CommandAck& ack, core::SteadyTime now);
  /// Marks pending commands older than the timeout as timed out.
  void expire(core::SteadyTime now);

  [[nodiscard]] const std::deque<TrackedCommand>& commands() const { return commands_; }
  [[nodiscard]] const TrackedCommand* latest() const {
    return commands_.empty() ? nullptr : &commands_.back();
  }
  /// One line for the operator about the latest command, e.g.
  /// "moving-forward: rejected - Moving Forward applies only ...".
  [[nodiscard]] std::string latestText() const;

 private:
  std::chrono::milliseconds ack_timeout_;
  std::size_t keep_;
  std::deque<TrackedCommand> commands_;
};

}  // namespace apscr::widgets::model
