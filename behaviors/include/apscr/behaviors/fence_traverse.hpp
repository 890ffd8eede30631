#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/time.hpp"

#include <string_view>

namespace apscr::behaviors {

/// Tuning of the traverse. Every constant of the behavior lives here.
struct FenceTraverseOptions {
  double speed_mps = 0.25;           ///< steady travel speed along the fence
  double cut_pitch_m = 5.0;          ///< distance between cutting positions
  double end_x_m = 60.0;             ///< the last position (end of the strip), world x
  double arrive_tolerance_m = 0.01;  ///< closer than this to a position counts as there
  double approach_gain_per_s = 1.0;  ///< on the last stretch, commanded speed per metre to go
  double creep_speed_mps = 0.02;     ///< the slowest approach speed, so the position is reached
};

enum class TraversePhase {
  Driving,                  ///< travelling to the next cutting position
  WaitingForMovingForward,  ///< at a cutting position, waiting for the operator
  Paused,                   ///< stopped by the operator's pause
  Finished,                 ///< at the end of the strip
};
[[nodiscard]] std::string_view traversePhaseName(TraversePhase phase);

/// The walking skeleton's procedure: drive along the fence from one cutting position to the
/// next at a steady speed, stop there, and wait for the operator's "Moving Forward".
/// Pure logic: it reads positions and the time it is given and returns a speed command.
/// Single-threaded: the onboard loop owns it.
class FenceTraverse {
 public:
  FenceTraverse(FenceTraverseOptions options, double start_x_m);

  /// Answers one operator command. A command that does not apply in the current phase is
  /// rejected with the reason and changes nothing.
  [[nodiscard]] core::CommandAck handle(const core::OperatorCommand& command, core::SteadyTime now);

  /// Advances the phase from the measured position; returns the speed to command, m/s.
  [[nodiscard]] double update(double position_x_m, core::SteadyTime now);

  [[nodiscard]] TraversePhase phase() const { return phase_; }
  /// World x of the cutting position driven to or waited at.
  [[nodiscard]] double targetX() const { return target_x_m_; }
  /// Number of cutting positions reached so far.
  [[nodiscard]] int positionsReached() const { return reached_; }

 private:
  FenceTraverseOptions options_;
  TraversePhase phase_ = TraversePhase::Driving;
  double target_x_m_;
  int reached_ = 0;
};

}  // namespace apscr::behaviors
