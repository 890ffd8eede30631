#pragma once

#include "apscr/link/samples.hpp"
#include "apscr/widgets/model/teleop_view.hpp"

#include <functional>

namespace apscr::presenter {

/// The station's manual drive with its deadman: the direction held on the pad buttons or the
/// arrow keys, and the gamepad, turned into the link's teleoperation input. Qt-free.
/// - A held direction is said again at every refresh: the link lets go of an input that is not
///   renewed (StationLink::kTeleopInputFresh), so a frozen window stops the robot.
/// - The right to drive lost (CommandOffers::drive), whatever was held is let go at once, with
///   one explicit stop; a direction asked for without it holds nothing.
/// - The gamepad drives only while no direction is held, and only while its deadman is; after
///   the right to drive was lost with its deadman held, only a new press drives again.
class TeleopDriver {
 public:
  /// Where the input goes (StationLink::setTeleop); called on the caller's thread.
  using Send = std::function<void(const link::TeleopInput&)>;
  explicit TeleopDriver(Send send) : send_(std::move(send)) {}

  /// A direction held (-1 back, +1 forward) at `speed_mps`, or let go (0).
  void hold(int direction, double speed_mps);
  /// Each refresh: whether this station may drive now, the pad's speed, and the gamepad's wish.
  void refresh(bool may_drive, double speed_mps, const widgets::model::GamepadTeleop& gamepad);
  /// At once, whatever the last refresh said: nothing may drive (a review opens, the station
  /// closes); what was held is let go with one explicit stop.
  void letGo();

  [[nodiscard]] int heldDirection() const { return held_; }
  [[nodiscard]] bool mayDrive() const { return may_drive_; }
  /// The last input sent holds the deadman (the robot may move).
  [[nodiscard]] bool deadmanOut() const { return deadman_out_; }

 private:
  void apply();
  void send(const link::TeleopInput& input);

  Send send_;
  int held_ = 0;
  bool may_drive_ = false;
  double speed_mps_ = 0.0;
  bool deadman_out_ = false;
  bool gamepad_driving_ = false;
  bool gamepad_needs_release_ = false;  ///< its deadman was held when driving was taken away
};

}  // namespace apscr::presenter
