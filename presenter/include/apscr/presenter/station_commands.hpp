#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"
#include "apscr/widgets/model/command_tracker.hpp"
#include "apscr/widgets/model/sim_control.hpp"

#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace apscr::link {
class StationLink;
}

namespace apscr::presenter {

/// What StationCommands writes through: the live link's (StationLink), or a unit test's.
struct CommandPort {
  /// Writes a command now, on the caller's thread; the write's status in `written`.
  std::function<core::OperatorCommand(core::CommandKind, core::Status* written)> send;
  std::function<core::SimFaultRequest(const std::string& fault, double duration_s,
                                      core::Status* written)>
      inject;
  /// The robot's answers since the last call.
  std::function<std::vector<core::CommandAck>()> take_acks;
  /// This station's clock, which stamps a command's sending and its answer.
  const core::Clock* clock = nullptr;

  /// The port of a live link (which must outlive it).
  [[nodiscard]] static CommandPort of(link::StationLink& link);
};

/// A command written, or not.
struct SentCommand {
  core::OperatorCommand command;
  core::Status written;
  core::SteadyTime at{};
};

/// The operator's commands to the live robot and what became of each: written at once from the
/// window's thread or, for the emergency stop, from its watch's own thread; followed until the
/// robot answers or the answer is overdue. A write that failed is said once; a failed emergency
/// stop stays said until a later stop is written. Each call says which thread may make it.
class StationCommands {
 public:
  explicit StationCommands(CommandPort port);

  /// Window thread. Writes `kind` now; a failure is in the tracker and in takeNotSent().
  SentCommand send(core::CommandKind kind);
  /// Window thread. A request to the plant simulator, followed by simFaults().
  SentCommand injectSimFault(const std::string& fault, double duration_s);
  /// Any thread (the emergency stop's watch): writes the stop now, before taking any lock of
  /// this object's; the tracker learns of it at the next refresh (or the next send).
  void sendStopNow();
  /// Window thread, each refresh: the stops written from other threads, then the robot's
  /// answers (one that names no command known yet is kept kKeepUnmatched for it to turn up),
  /// then the overdue. True when the latest command's state changed.
  bool refresh();

  /// Window thread. The writes that failed since the last call, oldest first.
  [[nodiscard]] std::vector<SentCommand> takeNotSent();
  /// Window thread. Every command tracked since the last call (written or not, the watch's
  /// stops among them), oldest first: the journal says who gave each.
  [[nodiscard]] std::vector<SentCommand> takeSent();
  /// Why the last emergency stop was not written, while no later stop was; empty otherwise.
  [[nodiscard]] const std::string& stopNotSent() const { return stop_not_sent_; }
  [[nodiscard]] const widgets::model::CommandTracker& tracker() const { return tracker_; }
  [[nodiscard]] const widgets::model::SimFaultTracker& simFaults() const { return sim_; }

 private:
  void track(const SentCommand& s);  ///< window thread
  [[nodiscard]] bool known(const std::string& command_id) const;

  /// How long an answer naming no known command is kept for its command to turn up.
  static constexpr std::chrono::seconds kKeepUnmatched{2};
  struct Unmatched {
    core::CommandAck ack;
    core::SteadyTime taken;
  };

  CommandPort port_;
  std::mutex mutex_;                     ///< guards from_watch_, and the acks taken with it
  std::vector<SentCommand> from_watch_;  ///< stops written on other threads
  widgets::model::CommandTracker tracker_;
  widgets::model::SimFaultTracker sim_;
  std::vector<SentCommand> not_sent_;
  std::vector<SentCommand> sent_;
  std::vector<Unmatched> unmatched_;
  std::string stop_not_sent_;
};

}  // namespace apscr::presenter
