#include "apscr/presenter/station_alarms.hpp"

#include "apscr/core/robot_enums.hpp"
#include "apscr/core/text.hpp"
#include "apscr/presenter/shown_names.hpp"
#include "apscr/widgets/model/camera_view.hpp"

#include <chrono>
#include <utility>

namespace apscr::presenter {
namespace {

using std::chrono::milliseconds;

void staleStream(const char* name, std::string text, core::SteadyTime now,
                 std::optional<core::SteadyTime> received, milliseconds limit,
                 std::vector<AlarmCondition>& out) {
  AlarmCondition c{std::string("stream:") + name,
                   std::move(text),
                   AlarmPriority::Medium,
                   false,
                   milliseconds(1000),
                   milliseconds(3000)};
  if (received && now - *received > limit) out.push_back(std::move(c));
}

}  // namespace

std::vector<AlarmCondition> StationAlarms::conditions(const StationFrame& frame) {
  std::vector<AlarmCondition> out;
  if (frame.live_state) {
    for (const core::FaultReport& f : frame.live_state->value.faults) {
      // The key is the cause's name; the text is the operator's language (the robot's detail
      // as it said it).
      const std::string name(core::faultCauseName(f.cause));
      const std::string shown = shownFaultCause(f.cause);
      out.push_back(
          {"fault:" + name,
           f.detail.empty()
               ? text::arg(text::translate("Alarms", "Fault latched: %1"), {shown})
               : text::arg(text::translate("Alarms", "Fault latched: %1 (%2)"), {shown, f.detail}),
           AlarmPriority::High, true});
    }
  }
  const widgets::model::LinkState link = frame.health.state;
  if (link == widgets::model::LinkState::Up) link_was_up_ = true;
  if (link == widgets::model::LinkState::Down && link_was_up_) {
    // A fixed text: the banner counts the seconds, the alarm need not redraw with them.
    out.push_back({"link", text::translate("Alarms", "Link to the robot lost: no heartbeat"),
                   AlarmPriority::High, true, milliseconds(0), milliseconds(3000)});
  }
  if (frame.reviewing || link != widgets::model::LinkState::Up) return out;
  const SessionFrame& s = frame.shown;
  const auto at = [](const auto& sample) {
    return sample ? std::optional<core::SteadyTime>(sample->received) : std::nullopt;
  };
  staleStream("pose", text::translate("Alarms", "No pose from the robot for over 0.3 s"), s.now,
              at(s.pose), milliseconds(300), out);
  staleStream("state", text::translate("Alarms", "No state from the robot for over 1 s"), s.now,
              at(s.state), milliseconds(1000), out);
  staleStream("fix", text::translate("Alarms", "No landmark fix from the robot for over 0.5 s"),
              s.now, at(s.fix), milliseconds(500), out);
  staleStream("camera", text::translate("Alarms", "No ceiling camera frame for over 0.5 s"), s.now,
              s.frame, milliseconds(500), out);
  // The ceiling image's quality, once per frame (the camera panel's strip says the same).
  if (s.frame_sample && s.frame_sample->robot_ns != ir_frame_ns_) {
    ir_frame_ns_ = s.frame_sample->robot_ns;
    const link::FrameSample& f = *s.frame_sample;
    ir_condition_.reset();
    if (f.width > 0 && f.height > 0 &&
        f.pixels.size() == static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height)) {
      const widgets::model::IrQuality q =
          widgets::model::irQuality(f.pixels.data(), f.width, f.height, f.fix ? &*f.fix : nullptr);
      // A fixed text per level: the measured figures change every frame and are the
      // camera panel's strip's to show; the alarm would redraw at the camera's rate.
      if (q.level != widgets::model::IrQualityLevel::Good) {
        const bool poor = q.level == widgets::model::IrQualityLevel::Poor;
        ir_condition_ = AlarmCondition{
            "ir-quality",
            poor ? text::translate("Alarms",
                                   "Ceiling image poor: landmarks may not be found (see the "
                                   "camera panel's strip)")
                 : text::translate("Alarms",
                                   "Ceiling image degraded (see the camera panel's strip)"),
            poor ? AlarmPriority::Medium : AlarmPriority::Low,
            false,
            milliseconds(2000),
            milliseconds(5000)};
      }
    }
  }
  if (ir_condition_) out.push_back(*ir_condition_);
  return out;
}

void StationAlarms::alarmCommands(const widgets::model::CommandTracker& commands,
                                  core::SteadyTime now, std::int64_t utc) {
  std::set<std::string> kept;
  for (const widgets::model::TrackedCommand& t : commands.commands()) {
    const std::string& id = t.command.command_id;
    kept.insert(id);
    using widgets::model::CommandState;
    if (t.state != CommandState::Rejected && t.state != CommandState::TimedOut &&
        t.state != CommandState::NotSent) {
      continue;
    }
    if (!commands_alarmed_.insert(id).second) continue;
    const bool stop = t.command.kind == core::CommandKind::EmergencyStop;
    const std::string kind = shownCommandKind(t.command.kind);
    std::string shown;
    switch (t.state) {
      case CommandState::Rejected:
        shown =
            text::arg(text::translate("Alarms", "%1 refused by the robot: %2"), {kind, t.reason});
        break;
      case CommandState::TimedOut:
        shown = text::arg(text::translate("Alarms", "%1 not answered by the robot"), {kind});
        break;
      default:
        shown = text::arg(text::translate("Alarms", "%1 not sent: %2"), {kind, t.reason});
        break;
    }
    book_.raise({"command:" + id, shown, stop ? AlarmPriority::High : AlarmPriority::Medium, stop},
                now, utc);
  }
  std::erase_if(commands_alarmed_, [&](const std::string& id) { return kept.count(id) == 0; });
}

void StationAlarms::refresh(const StationFrame& frame,
                            const widgets::model::CommandTracker& commands, std::int64_t utc) {
  book_.update(conditions(frame), frame.live_now, utc);
  alarmCommands(commands, frame.live_now, utc);
}

}  // namespace apscr::presenter
