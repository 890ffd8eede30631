#pragma once

#include "apscr/core/time.hpp"

namespace apscr::behaviors {

/// The drive that moves the robot along the guide fence (the motion controller's travel
/// axis). Implemented by the real motion controller and by the plant simulator.
class DriveAxis {
 public:
  virtual ~DriveAxis() = default;
  /// Commands the travel speed along the fence, metres per second, + = world +x.
  virtual void commandSpeed(double speed_mps) = 0;
  /// The measured position along the fence, metres in world x, with its time and validity.
  [[nodiscard]] virtual core::Stamped<double> position() const = 0;
};

}  // namespace apscr::behaviors
