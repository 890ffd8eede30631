#include "apscr/widgets/model/sim_control.hpp"

#include "apscr/core/text.hpp"

#include <algorithm>
#include <cstdio>

namespace apscr::widgets::model {

void SimFaultTracker::onSent(const core::SimFaultRequest& request, core::SteadyTime now) {
  requests_.push_back({request, CommandState::Pending, {}, now, std::nullopt});
  while (requests_.size() > keep_) requests_.pop_front();
}

void SimFaultTracker::onNotSent(const core::SimFaultRequest& request, std::string why,
                                core::SteadyTime now) {
  requests_.push_back({request, CommandState::NotSent, std::move(why), now, std::nullopt});
  while (requests_.size() > keep_) requests_.pop_front();
}

bool SimFaultTracker::onAck(const core::CommandAck& ack, core::SteadyTime now) {
  for (TrackedSimFault& r : requests_) {
    if (r.request.command_id != ack.command_id) continue;
    if (r.state != CommandState::Pending) return false;  // the first answer stands
    r.state =
        ack.result == core::AckResult::Rejected ? CommandState::Rejected : CommandState::Accepted;
    r.reason = ack.reason;
    r.answered_at = now;
    r.robot_ns = ack.robot_ns;
    return true;
  }
  return false;
}

bool SimFaultTracker::expire(core::SteadyTime now) {
  bool any = false;
  for (TrackedSimFault& r : requests_) {
    if (r.state == CommandState::Pending && now - r.sent_at > ack_timeout_) {
      r.state = CommandState::TimedOut;
      any = true;
    }
  }
  return any;
}

std::vector<ActiveSimFault> SimFaultTracker::active(std::int64_t robot_now_ns) const {
  std::vector<ActiveSimFault> out;
  for (const TrackedSimFault& r : requests_) {
    if (r.state != CommandState::Accepted) continue;
    const double left = r.request.duration_s - static_cast<double>(robot_now_ns - r.robot_ns) / 1e9;
    if (left > 0.0) out.push_back({r.request.fault, left});
  }
  std::sort(out.begin(), out.end(), [](const ActiveSimFault& a, const ActiveSimFault& b) {
    return a.remaining_s < b.remaining_s;
  });
  return out;
}

std::string SimFaultTracker::latestText() const {
  if (requests_.empty())
    return text::translate("Sim", "Choose a fault and its duration, then Inject");
  const TrackedSimFault& r = requests_.back();
  const std::string what = core::simFaultText(r.request);  // core's: "flame-loss for 10 s"
  switch (r.state) {
    case CommandState::Pending:
      return text::arg(text::translate("Sim", "%1: sent, waiting for the simulator"), {what});
    case CommandState::Accepted:
    case CommandState::Done: return text::arg(text::translate("Sim", "%1: injected"), {what});
    case CommandState::Rejected:
      return text::arg(text::translate("Sim", "%1: rejected - %2"), {what, r.reason});
    case CommandState::NotSent:
      return text::arg(text::translate("Sim", "%1: NOT SENT - %2"), {what, r.reason});
    case CommandState::TimedOut: {
      char s[32];
      std::snprintf(s, sizeof s, "%.1f", std::chrono::duration<double>(ack_timeout_).count());
      return text::arg(
          text::translate("Sim", "%1: no answer within %2 s (is the robot a simulator?)"),
          {what, s});
    }
  }
  return what;
}

}  // namespace apscr::widgets::model
