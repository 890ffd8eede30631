#include "apscr/behaviors/run_record.hpp"

#include <algorithm>

namespace apscr::behaviors {

void RunRecorder::noteInjection(std::string kind, core::SteadyTime at) {
  last_injection_ = Injection{std::move(kind), at};
}

void RunRecorder::observe(const Controller& controller, std::optional<BehaviorId> behavior_before,
                          const ActuatorCommand& output, bool moving, core::SteadyTime now) {
  // Phases as they ran.
  const std::optional<BehaviorId> after = controller.behavior();
  const bool running = controller.status() == ProcedureStatus::Running;
  const bool open = !phases_.empty() && phases_.back().end == core::SteadyTime::max();
  const bool same = open && after && phases_.back().behavior == *after &&
                    phases_.back().cut == controller.cutNumber();
  if (!same) {
    if (open) phases_.back().end = now;
    if (after && running) {
      phases_.push_back({controller.cutNumber(), *after, now, core::SteadyTime::max()});
    }
  } else if (!running) {
    phases_.back().end = now;
  }

  // Faults: what latched, and how long the torch and the motion took to stop.
  const auto& history = controller.supervisor().history();
  for (; history_seen_ < history.size(); ++history_seen_) {
    const Fault& f = history[history_seen_];
    FaultRecord r;
    r.cause = f.cause;
    r.detail = f.detail;
    r.latched = f.at;
    r.onset = f.at;
    r.cut = controller.cutNumber();
    r.phase = behavior_before ? std::string(behaviorName(*behavior_before)) : std::string("idle");
    if (last_injection_ && last_injection_->at <= f.at) {
      const bool claimed = std::any_of(faults_.begin(), faults_.end(), [&](const FaultRecord& o) {
        return o.injected && o.onset == last_injection_->at;
      });
      if (!claimed) {
        r.onset = last_injection_->at;
        r.injected = last_injection_->kind;
      }
    }
    faults_.push_back(std::move(r));
  }
  for (FaultRecord& r : faults_) {
    if (!r.valves_closed_after_ms && !output.anyGasValve() && !output.master_shutoff) {
      r.valves_closed_after_ms = core::toSeconds(now - r.onset) * 1000.0;
    }
    if (!r.motion_stopped_after_ms && !moving) {
      r.motion_stopped_after_ms = core::toSeconds(now - r.onset) * 1000.0;
    }
  }
}

}  // namespace apscr::behaviors
