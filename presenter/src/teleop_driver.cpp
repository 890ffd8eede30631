#include "apscr/presenter/teleop_driver.hpp"

namespace apscr::presenter {

void TeleopDriver::send(const link::TeleopInput& input) {
  send_(input);
  deadman_out_ = input.deadman;
}

void TeleopDriver::apply() {
  if (held_ == 0 || !may_drive_) {
    held_ = 0;
    if (deadman_out_ && !gamepad_driving_) send({});  // let go: one explicit stop
    return;
  }
  gamepad_driving_ = false;  // a held direction takes over from the gamepad
  send({true, widgets::model::padDriveMps(held_, speed_mps_), 0.0, 0.0});
}

void TeleopDriver::letGo() {
  may_drive_ = false;
  held_ = 0;
  if (gamepad_driving_) gamepad_needs_release_ = true;
  gamepad_driving_ = false;
  if (deadman_out_) send({});  // one explicit stop
}

void TeleopDriver::hold(int direction, double speed_mps) {
  speed_mps_ = speed_mps;
  held_ = may_drive_ ? direction : 0;
  apply();
}

void TeleopDriver::refresh(bool may_drive, double speed_mps,
                           const widgets::model::GamepadTeleop& gamepad) {
  may_drive_ = may_drive;
  speed_mps_ = speed_mps;
  if (held_ != 0) {
    apply();  // said again (or let go, the right to drive lost)
    if (held_ != 0) return;
  }
  if (!gamepad.deadman) gamepad_needs_release_ = false;
  if (gamepad.deadman && may_drive_ && !gamepad_needs_release_) {
    send({true, gamepad.drive_mps, gamepad.boom_mps, 0.0});
    gamepad_driving_ = true;
  } else if (gamepad_driving_ || deadman_out_) {
    // Let go, or the right to drive lost: one explicit stop (and, still held, a new press).
    if (gamepad.deadman) gamepad_needs_release_ = true;
    send({});
    gamepad_driving_ = false;
  }
}

}  // namespace apscr::presenter
