#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/time.hpp"
#include "apscr/widgets/model/command_tracker.hpp"

#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace apscr::widgets::model {

/// One request to the plant simulator and what became of it.
struct TrackedSimFault {
  core::SimFaultRequest request;
  CommandState state = CommandState::Pending;
  std::string reason;
  core::SteadyTime sent_at{};
  std::optional<core::SteadyTime> answered_at;
  std::int64_t robot_ns = 0;  ///< the robot's (plant's) clock when it answered
};

/// A hazard the simulator runs now, as the station estimates it from the accepted answer.
struct ActiveSimFault {
  std::string fault;
  double remaining_s = 0.0;  ///< of plant time (the robot's clock: the simulator may run faster)
};

/// The simulator panel's model: follows each fault request from sending to its answer or
/// timeout, and which hazards are still running. Qt-free; tests drive it with their own times.
class SimFaultTracker {
 public:
  explicit SimFaultTracker(std::chrono::milliseconds ack_timeout = std::chrono::milliseconds(1000),
                           std::size_t keep = 20)
      : ack_timeout_(ack_timeout), keep_(keep) {}

  void onSent(const core::SimFaultRequest& request, core::SteadyTime now);
  /// A request whose write failed (`why`): shown as not sent, never waited for.
  void onNotSent(const core::SimFaultRequest& request, std::string why, core::SteadyTime now);
  /// Applies an answer; false when it names no request of ours or one already answered.
  bool onAck(const core::CommandAck& ack, core::SteadyTime now);
  /// Marks requests without an answer past the timeout; true when one was.
  bool expire(core::SteadyTime now);

  /// The accepted hazards not yet over at `robot_now_ns` on the robot's clock (its newest
  /// state's stamp), the soonest over first.
  [[nodiscard]] std::vector<ActiveSimFault> active(std::int64_t robot_now_ns) const;
  /// One line about the newest request: "flame-loss for 10 s: injected", "...: rejected - why",
  /// "...: no answer within 1.0 s (is the robot a simulator?)", or what to do before any.
  [[nodiscard]] std::string latestText() const;
  [[nodiscard]] const std::deque<TrackedSimFault>& requests() const { return requests_; }

 private:
  std::chrono::milliseconds ack_timeout_;
  std::size_t keep_;
  std::deque<TrackedSimFault> requests_;
};

}  // namespace apscr::widgets::model
