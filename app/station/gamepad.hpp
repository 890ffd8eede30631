#pragma once

#include "apscr/widgets/model/teleop_view.hpp"

#include <string>

namespace apscr::app {

/// The first game controller SDL2 knows (plugged in now or later), read on demand from the
/// GUI thread; SDL stays inside the .cpp. Without SDL's game controller subsystem (it could
/// not start) every reading says "not connected" and why.
class Gamepad {
 public:
  Gamepad();
  ~Gamepad();
  Gamepad(const Gamepad&) = delete;
  Gamepad& operator=(const Gamepad&) = delete;

  /// The controller's state now (opens one that was plugged in, drops one pulled out).
  [[nodiscard]] widgets::model::GamepadReading read();
  /// Why there is no gamepad support, empty when there is.
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  void* controller_ = nullptr;  ///< SDL_GameController
  bool started_ = false;
  std::string error_;
};

}  // namespace apscr::app
