#include "gamepad.hpp"

#include <QCoreApplication>
#include <QString>

#include <SDL.h>

namespace apscr::app {

Gamepad::Gamepad() {
  // Only the game controllers: no window, no sound, and no signal handlers of SDL's own.
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  if (SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) != 0) {
    error_ = QCoreApplication::translate("Teleop", "no gamepad support: %1")
                 .arg(QString::fromUtf8(SDL_GetError()))
                 .toStdString();
    return;
  }
  started_ = true;
}

Gamepad::~Gamepad() {
  if (controller_ != nullptr)
    SDL_GameControllerClose(static_cast<SDL_GameController*>(controller_));
  if (started_) SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
}

widgets::model::GamepadReading Gamepad::read() {
  widgets::model::GamepadReading r;
  if (!started_) return r;
  SDL_GameControllerUpdate();  // also finds controllers plugged in or pulled out
  auto* c = static_cast<SDL_GameController*>(controller_);
  if (c != nullptr && SDL_GameControllerGetAttached(c) == SDL_FALSE) {
    SDL_GameControllerClose(c);
    controller_ = c = nullptr;
  }
  if (c == nullptr) {
    for (int i = 0; i < SDL_NumJoysticks(); ++i) {
      if (SDL_IsGameController(i) == SDL_TRUE) {
        controller_ = c = SDL_GameControllerOpen(i);
        if (c != nullptr) break;
      }
    }
  }
  if (c == nullptr) return r;
  r.connected = true;
  const char* name = SDL_GameControllerName(c);
  r.name =
      name != nullptr ? name : QCoreApplication::translate("Teleop", "(unnamed)").toStdString();
  const auto axis = [&](SDL_GameControllerAxis a) {
    return static_cast<double>(SDL_GameControllerGetAxis(c, a)) / 32767.0;
  };
  r.drive_axis = -axis(SDL_CONTROLLER_AXIS_LEFTY);  // SDL: pushed forward is negative
  r.boom_axis = -axis(SDL_CONTROLLER_AXIS_RIGHTY);
  r.deadman = SDL_GameControllerGetButton(c, SDL_CONTROLLER_BUTTON_RIGHTSHOULDER) == 1;
  return r;
}

}  // namespace apscr::app
