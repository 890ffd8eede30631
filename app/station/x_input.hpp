// Mouse and keyboard input through the X server's test extension (XTEST): the events take the
// path a real mouse's and keyboard's do (the X server, Qt's event reader, the event loop). Kept
// apart from Qt and VTK code: Xlib's headers define macros such as None and Status.
#pragma once

#include <memory>
#include <string>

namespace apscr::testing {

class XInput {
 public:
  /// Connects to `display` (empty: $DISPLAY); nullptr, with `why` set, when there is no X
  /// server there or it lacks XTEST.
  static std::unique_ptr<XInput> open(const std::string& display, std::string& why);
  ~XInput();
  XInput(const XInput&) = delete;
  XInput& operator=(const XInput&) = delete;

  /// Moves the pointer to root-window coordinates.
  void moveTo(int x, int y);
  /// Presses or releases the left button where the pointer is.
  void button(bool press);
  /// Presses or releases the Escape key.
  void escape(bool press);

 private:
  struct Impl;
  explicit XInput(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::testing
