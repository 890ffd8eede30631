#include "apscr/presenter/station_commands.hpp"

#include "apscr/link/station_link.hpp"

#include <utility>

namespace apscr::presenter {

CommandPort CommandPort::of(link::StationLink& link) {
  CommandPort p;
  p.send = [&link](core::CommandKind kind, core::Status* written) {
    return link.sendCommand(kind, written);
  };
  p.inject = [&link](const std::string& fault, double duration_s, core::Status* written) {
    return link.injectSimFault(fault, duration_s, written);
  };
  p.take_acks = [&link] { return link.takeAcks(); };
  p.clock = &link.clock();
  return p;
}

StationCommands::StationCommands(CommandPort port) : port_(std::move(port)) {}

void StationCommands::track(const SentCommand& s) {
  sent_.push_back(s);
  const bool stop = s.command.kind == core::CommandKind::EmergencyStop;
  if (s.written.ok()) {
    tracker_.onSent(s.command, s.at);
    if (stop) stop_not_sent_.clear();  // a later stop went out
    return;
  }
  tracker_.onNotSent(s.command, s.written.message(), s.at);
  if (stop) stop_not_sent_ = s.written.message();
  not_sent_.push_back(s);
}

SentCommand StationCommands::send(core::CommandKind kind) {
  SentCommand s;
  s.at = port_.clock->now();
  s.command = port_.send(kind, &s.written);
  track(s);
  return s;
}

SentCommand StationCommands::injectSimFault(const std::string& fault, double duration_s) {
  SentCommand s;
  s.at = port_.clock->now();
  core::Status written;
  const core::SimFaultRequest request = port_.inject(fault, duration_s, &written);
  s.command.command_id = request.command_id;
  s.written = written;
  if (written.ok()) {
    sim_.onSent(request, s.at);
  } else {
    sim_.onNotSent(request, written.message(), s.at);
  }
  return s;
}

void StationCommands::sendStopNow() {
  std::lock_guard lock(mutex_);
  SentCommand s;
  s.at = port_.clock->now();
  s.command = port_.send(core::CommandKind::EmergencyStop, &s.written);
  from_watch_.push_back(std::move(s));
}

bool StationCommands::refresh() {
  std::vector<SentCommand> watched;
  std::vector<core::CommandAck> acks;
  {
    std::lock_guard lock(mutex_);
    watched.swap(from_watch_);
    acks = port_.take_acks();
  }
  const core::SteadyTime now = port_.clock->now();
  const widgets::model::TrackedCommand* before = tracker_.latest();
  const std::string before_id = before != nullptr ? before->command.command_id : std::string();
  const auto before_state = before != nullptr ? before->state : widgets::model::CommandState{};
  for (const SentCommand& s : watched) track(s);
  for (const core::CommandAck& ack : acks) {
    if (!sim_.onAck(ack, now)) (void)tracker_.onAck(ack, now);
  }
  (void)sim_.expire(now);
  tracker_.expire(now);
  const widgets::model::TrackedCommand* after = tracker_.latest();
  if (after == nullptr) return before != nullptr;
  return before == nullptr || after->command.command_id != before_id ||
         after->state != before_state;
}

std::vector<SentCommand> StationCommands::takeSent() {
  std::vector<SentCommand> out;
  out.swap(sent_);
  return out;
}

std::vector<SentCommand> StationCommands::takeNotSent() {
  std::vector<SentCommand> out;
  out.swap(not_sent_);
  return out;
}

}  // namespace apscr::presenter
