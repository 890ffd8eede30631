#include "estop_watch.hpp"

// Xlib last: its headers define None, Status, Bool and more as macros.
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <X11/Xlib.h>
#include <X11/extensions/XInput2.h>
#include <X11/keysym.h>

namespace apscr::app {
namespace {

// Errors on a watch's own connection (a window destroyed between two queries) are ignored;
// every other Xlib connection of the process keeps the handler it had. Installed once, for
// every watch (a test may run two stations).
std::mutex quiet_mutex;
std::vector<Display*> quiet_displays;  // guarded by quiet_mutex
XErrorHandler previous_handler = nullptr;
std::once_flag handler_installed;
int onXError(Display* d, XErrorEvent* e) {
  {
    std::lock_guard lock(quiet_mutex);
    if (std::find(quiet_displays.begin(), quiet_displays.end(), d) != quiet_displays.end()) {
      return 0;
    }
  }
  return previous_handler != nullptr ? previous_handler(d, e) : 0;
}

constexpr int kMaxDepth = 64;  // windows nest a few levels deep; a bound against loops

}  // namespace

struct EstopWatch::Impl {
  Display* display = nullptr;
  Window root = 0;
  int xi_opcode = 0;
  KeyCode escape = 0;
  std::function<void()> send;
  std::atomic<unsigned long> button{0};
  std::atomic<unsigned long> top_level{0};
  std::atomic<std::uint64_t> presses{0};
  std::atomic<unsigned long> claimed{0};
  std::atomic<bool> keyboard_here{false};
  // Whether the pointer went into the button's window, as its crossing events said (the
  // watch's thread only): then a press needs no round trip to the X server (which may be busy
  // copying a frame). Anything else is asked of the server: while a window (a menu of the
  // station's, another program's) grabs the pointer, the button's window hears of no
  // crossing, and the pointer may be on it all the same.
  Window selected = 0;  // the button window whose crossings are selected
  bool entered = false;
  // The child of the root window the station's top-level window is in (its own, or the window
  // manager's frame around it), as last found for `frame_of`. The watch's thread only.
  Window frame_of = 0;
  Window frame = 0;
  Window button_of = 0;  // the button whose window's parent button_parent is
  Window button_parent = 0;
  std::array<int, 2> wake_pipe{-1, -1};  // 'w': the windows changed, 'q': stop
  std::thread thread;

  // The child of `w` the pointer is in: 0 when it is in none, or `w` is gone.
  Window pointerChild(Window w) const {
    Window r = 0;
    Window child = 0;
    int rx = 0;
    int ry = 0;
    int wx = 0;
    int wy = 0;
    unsigned int mask = 0;
    return XQueryPointer(display, w, &r, &child, &rx, &ry, &wx, &wy, &mask) != 0 ? child : 0;
  }

  // The parent of `w`: 0 for the root window, or when `w` is gone.
  Window parentOf(Window w) const {
    Window r = 0;
    Window parent = 0;
    Window* children = nullptr;
    unsigned int n = 0;
    if (XQueryTree(display, w, &r, &parent, &children, &n) == 0) return 0;
    if (children != nullptr) XFree(children);
    return w == r ? 0 : parent;
  }

  // The innermost window under the pointer.
  Window underPointer() const {
    Window w = root;
    for (int depth = 0; depth < kMaxDepth; ++depth) {
      const Window child = pointerChild(w);
      if (child == 0) break;
      w = child;
    }
    return w;
  }

  // Whether `w` is `top` or inside it.
  bool within(Window w, Window top) const {
    for (int depth = 0; depth < kMaxDepth && w != 0; ++depth) {
      if (w == top) return true;
      w = parentOf(w);
    }
    return false;
  }

  // Whether a press now is on the button: at once when the pointer went into it, else asked.
  bool pointerOnButton() {
    if (entered && selected == button.load()) return true;
    return queryPointerOnButton();
  }

  // Two round trips to the X server (each may wait behind a frame the server is copying): the
  // window under the pointer must be the station's (or the window manager's frame around it),
  // and in the button's parent window, the button's.
  bool queryPointerOnButton() {
    const Window b = button.load();
    const Window top = top_level.load();
    if (b == 0 || top == 0) return false;
    const Window child = pointerChild(root);
    if (child == 0) return false;
    if (top != frame_of || child != frame) {
      if (!within(top, child)) return false;  // another window is on top there
      frame_of = top;
      frame = child;
    }
    if (b != button_of) {  // the window the button's is a child of, found once
      const Window p = parentOf(b);
      if (p == 0) return false;
      button_of = b;
      button_parent = p;
    }
    return pointerChild(button_parent) == b;
  }

  // The station's window is active (as its thread last saw), or the server says the focus
  // is in it (the station's thread lags behind when busy, and without a window manager the
  // focus may follow the pointer without the station being told).
  bool keyboardOnStation() const { return keyboard_here.load() || queryKeyboardOnStation(); }

  bool queryKeyboardOnStation() const {
    const Window top = top_level.load();
    if (top == 0) return false;
    Window focus = 0;
    int revert = 0;
    XGetInputFocus(display, &focus, &revert);
    if (focus == PointerRoot) focus = underPointer();  // no window manager: focus follows it
    return focus != 0 && within(focus, top);
  }

  // Selects the pointer's crossings of the button's window (its own, or a new one when Qt
  // recreated it); a window already gone only costs an ignored error.
  void followButton() {
    const Window b = button.load();
    if (b == selected) return;
    std::array<unsigned char, XIMaskLen(XI_LASTEVENT)> bits{};
    XIEventMask mask{XIAllMasterDevices, static_cast<int>(bits.size()), bits.data()};
    if (selected != 0) XISelectEvents(display, selected, &mask, 1);  // no longer
    XISetMask(bits.data(), XI_Enter);
    XISetMask(bits.data(), XI_Leave);
    if (b != 0) XISelectEvents(display, b, &mask, 1);
    XFlush(display);
    selected = b;
    entered = false;
  }

  void onCrossing(const XIEnterEvent& e) {
    if (e.event != selected) return;
    if (e.evtype == XI_Enter) {
      entered = e.mode != XINotifyGrab;         // a grab's Enter: the pointer may be anywhere
    } else if (e.detail != XINotifyInferior) {  // into a child is still inside
      entered = false;  // out, or a grab begins (from now on no crossing comes)
    }
  }

  void run() {
    Time last = 0;
    followButton();
    std::array<pollfd, 2> fds{{{ConnectionNumber(display), POLLIN, 0}, {wake_pipe[0], POLLIN, 0}}};
    for (;;) {
      while (XPending(display) > 0) {
        XEvent ev;
        XNextEvent(display, &ev);
        XGenericEventCookie* cookie = &ev.xcookie;
        if (cookie->type != GenericEvent || cookie->extension != xi_opcode ||
            XGetEventData(display, cookie) == 0) {
          continue;
        }
        if (cookie->evtype == XI_Enter || cookie->evtype == XI_Leave) {
          onCrossing(*static_cast<const XIEnterEvent*>(cookie->data));
          XFreeEventData(display, cookie);
          continue;
        }
        const auto* raw = static_cast<const XIRawEvent*>(cookie->data);
        bool hit = false;
        // A device and its master may both report one press, with the same time.
        if (raw->time != last) {
          if (cookie->evtype == XI_RawButtonPress && raw->detail == 1) {
            hit = pointerOnButton();
          } else if (cookie->evtype == XI_RawKeyPress && raw->detail == escape &&
                     (raw->flags & XIKeyRepeat) == 0) {
            hit = keyboardOnStation();
          }
        }
        if (hit) last = raw->time;
        XFreeEventData(display, cookie);
        if (hit) {
          ++presses;
          if (claimed.exchange(last) != last) send();
        }
      }
      if (poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) return;
      if ((fds[1].revents & POLLIN) != 0) {
        std::array<char, 16> bytes{};
        const ssize_t n = read(wake_pipe[0], bytes.data(), bytes.size());
        if (n <= 0 || std::find(bytes.begin(), bytes.begin() + n, 'q') != bytes.begin() + n) {
          return;
        }
        followButton();
      }
    }
  }
};

std::unique_ptr<EstopWatch> EstopWatch::start(const std::string& display,
                                              std::function<void()> send, std::string& why) {
  Display* d = XOpenDisplay(display.empty() ? nullptr : display.c_str());
  if (d == nullptr) {
    why = "no X display";
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->display = d;
  impl->root = DefaultRootWindow(d);
  int event = 0;
  int error = 0;
  int major = 2;
  int minor = 2;
  if (XQueryExtension(d, "XInputExtension", &impl->xi_opcode, &event, &error) == 0 ||
      XIQueryVersion(d, &major, &minor) != Success || major < 2 || (major == 2 && minor < 2)) {
    XCloseDisplay(d);
    why = "the X server has no X Input 2.2";
    return nullptr;
  }
  if (pipe(impl->wake_pipe.data()) != 0) {
    XCloseDisplay(d);
    why = "cannot create a pipe";
    return nullptr;
  }
  std::call_once(handler_installed, [] { previous_handler = XSetErrorHandler(&onXError); });
  {
    std::lock_guard lock(quiet_mutex);
    quiet_displays.push_back(d);
  }
  impl->escape = XKeysymToKeycode(d, XK_Escape);
  std::array<unsigned char, XIMaskLen(XI_LASTEVENT)> bits{};
  XISetMask(bits.data(), XI_RawButtonPress);
  XISetMask(bits.data(), XI_RawKeyPress);
  XIEventMask mask{XIAllMasterDevices, static_cast<int>(bits.size()), bits.data()};
  XISelectEvents(d, impl->root, &mask, 1);
  XFlush(d);
  impl->send = std::move(send);
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<EstopWatch>(new EstopWatch(std::move(impl)));
}

EstopWatch::EstopWatch(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

EstopWatch::~EstopWatch() {
  const char byte = 'q';
  (void)!write(impl_->wake_pipe[1], &byte, 1);
  impl_->thread.join();
  close(impl_->wake_pipe[0]);
  close(impl_->wake_pipe[1]);
  XCloseDisplay(impl_->display);
  std::lock_guard lock(quiet_mutex);
  std::erase(quiet_displays, impl_->display);
}

void EstopWatch::setWindows(unsigned long button, unsigned long top_level) {
  const bool moved = impl_->button.exchange(button) != button;
  impl_->top_level.store(top_level);
  const char byte = 'w';
  if (moved) (void)!write(impl_->wake_pipe[1], &byte, 1);
}

void EstopWatch::setKeyboardHere(bool here) { impl_->keyboard_here.store(here); }

std::uint64_t EstopWatch::presses() const { return impl_->presses.load(); }

bool EstopWatch::claim(unsigned long x_time) {
  return x_time == 0 || impl_->claimed.exchange(x_time) != x_time;
}

}  // namespace apscr::app
