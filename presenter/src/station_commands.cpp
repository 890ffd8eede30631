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
  // The watch's stops first: what this one's write says of the emergency stop is then the
  // newest word, and the tracker's latest is the newest command.
  std::vector<SentCommand> watched;
  {
    std::lock_guard lock(mutex_);
    watched.swap(from_watch_);
  }
  for (const SentCommand& w : watched) track(w);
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
  // Written before any lock of ours: the window's thread never holds the stop back. Its answer
  // may then be taken before the stop is queued here; refresh keeps such answers a while.
  SentCommand s;
  s.at = port_.clock->now();
  s.command = port_.send(core::CommandKind::EmergencyStop, &s.written);
  std::lock_guard lock(mutex_);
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
  // Answers that named no command known yet (a watch's stop written, answered and taken
  // before it was queued) are tried again for a while.
  std::vector<Unmatched> keep;
  for (Unmatched& u : unmatched_) {
    if (sim_.onAck(u.ack, now) || tracker_.onAck(u.ack, now)) continue;
    if (now - u.taken < kKeepUnmatched) keep.push_back(std::move(u));
  }
  for (const core::CommandAck& ack : acks) {
    if (sim_.onAck(ack, now) || tracker_.onAck(ack, now)) continue;
    if (!known(ack.command_id)) keep.push_back({ack, now});
  }
  unmatched_ = std::move(keep);
  (void)sim_.expire(now);
  tracker_.expire(now);
  const widgets::model::TrackedCommand* after = tracker_.latest();
  if (after == nullptr) return before != nullptr;
  return before == nullptr || after->command.command_id != before_id ||
         after->state != before_state;
}

bool StationCommands::known(const std::string& id) const {
  for (const auto& t : tracker_.commands()) {
    if (t.command.command_id == id) return true;
  }
  for (const auto& r : sim_.requests()) {
    if (r.request.command_id == id) return true;
  }
  return false;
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
