#include "apscr/behaviors/fence_traverse.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace apscr::behaviors {
std::string_view traversePhaseName(TraversePhase phase) {
  switch (phase) {
    case TraversePhase::Driving: return "driving";
    case TraversePhase::WaitingForMovingForward: return "waiting for Moving Forward";
    case TraversePhase::Paused: return "paused";
    case TraversePhase::Finished: return "finished";
  }
  return "unknown";
}

FenceTraverse::FenceTraverse(FenceTraverseOptions options, double start_x_m)
    : options_(options), target_x_m_(std::min(start_x_m + options.cut_pitch_m, options.end_x_m)) {}

core::CommandAck FenceTraverse::handle(const core::OperatorCommand& command, core::SteadyTime now) {
  core::CommandAck ack{
      command.command_id,      command.sender, command.seq, core::AckResult::Rejected, {},
      core::toNanoseconds(now)};
  const auto reject = [&](std::string reason) {
    ack.result = core::AckResult::Rejected;
    ack.reason = std::move(reason);
    return ack;
  };
  const std::string in_phase =
      std::string(" (the robot is ") + std::string(traversePhaseName(phase_)) + ")";
  switch (command.kind) {
    case core::CommandKind::MovingForward:
      if (phase_ != TraversePhase::WaitingForMovingForward) {
        return reject("Moving Forward applies only while the robot waits at a cutting position" +
                      in_phase);
      }
      target_x_m_ = std::min(target_x_m_ + options_.cut_pitch_m, options_.end_x_m);
      phase_ = TraversePhase::Driving;
      ack.result = core::AckResult::Accepted;
      ack.reason = "driving to the next cutting position";
      return ack;
    case core::CommandKind::Pause:
      if (phase_ != TraversePhase::Driving) return reject("nothing to pause" + in_phase);
      phase_ = TraversePhase::Paused;
      ack.result = core::AckResult::Accepted;
      ack.reason = "paused; the drive stops";
      return ack;
    case core::CommandKind::Resume:
      if (phase_ != TraversePhase::Paused) return reject("nothing to resume" + in_phase);
      phase_ = TraversePhase::Driving;
      ack.result = core::AckResult::Accepted;
      ack.reason = "resumed driving";
      return ack;
    case core::CommandKind::ConfirmPreheat:
      return reject("Confirm preheat applies only while the torch preheats; the torch is off" +
                    in_phase);
    case core::CommandKind::Abort:
    case core::CommandKind::Reset:
      return reject(std::string(core::commandKindName(command.kind)) +
                    " applies to the cutting procedure, which is not running" + in_phase);
  }
  return reject("unknown command kind");
}

double FenceTraverse::update(double position_x_m, core::SteadyTime /*now*/) {
  if (phase_ != TraversePhase::Driving) return 0.0;
  const double to_go = target_x_m_ - position_x_m;
  if (to_go <= options_.arrive_tolerance_m) {
    ++reached_;
    phase_ = target_x_m_ >= options_.end_x_m - options_.arrive_tolerance_m
                 ? TraversePhase::Finished
                 : TraversePhase::WaitingForMovingForward;
    return 0.0;
  }
  // Slow down on the last stretch so a drive with finite acceleration stops on the position.
  return std::min(options_.speed_mps,
                  std::max(options_.creep_speed_mps, options_.approach_gain_per_s * to_go));
}

}  // namespace apscr::behaviors
