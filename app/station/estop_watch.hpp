// The emergency stop, watched on a thread of its own: a left-button press on the e-stop
// button, or Escape while the station's window has the keyboard, sends the stop from that
// thread at once, whatever the GUI thread is doing. On software OpenGL a render of the map holds
// the GUI thread for 20 ms, and a GUI thread that hangs would never send it at all.
//
// On X11 through the X Input extension's raw events (XI 2.2), which the X server sends
// alongside the window's own events: the station still sees every press as before, and its
// own handling stays as the fallback (another of its windows focused, or no X11). Whether a
// press is on the button is known from the pointer's crossings of the button's window (and
// whether Escape is the station's, from the window's activation) without a round trip to
// the X server, which may be busy copying a frame; when they do not tell, the server is asked.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace apscr::app {

class EstopWatch {
 public:
  /// Starts the watch on the X display (empty: $DISPLAY); `send` runs on the watch's thread
  /// for each press. nullptr, with `why` set, when there is no X display or no XI 2.2.
  static std::unique_ptr<EstopWatch> start(const std::string& display, std::function<void()> send,
                                           std::string& why);
  ~EstopWatch();
  EstopWatch(const EstopWatch&) = delete;
  EstopWatch& operator=(const EstopWatch&) = delete;

  /// The X windows to watch (from the GUI thread, whenever they are created or change): the
  /// e-stop button's own native window, and the station's top-level window.
  void setWindows(unsigned long button, unsigned long top_level);
  /// Whether the station's window is the active one (from the GUI thread, as it changes): an
  /// Escape then needs no question to the X server. When false the watch asks the server.
  void setKeyboardHere(bool here);
  /// The presses the watch has seen on the button or the key.
  [[nodiscard]] std::uint64_t presses() const;
  /// One stop per press: the watch and the window both see it, and whichever claims its X
  /// time (ms, as in QInputEvent::timestamp()) first sends. True for the first claim of a time.
  /// The watch claims before it calls `send`; 0 (a synthetic event's) is never claimed.
  [[nodiscard]] bool claim(unsigned long x_time);

 private:
  struct Impl;
  explicit EstopWatch(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::app
