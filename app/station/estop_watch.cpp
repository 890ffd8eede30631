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
  // The child of the root window the station's top-level window is in (its own, or the window
  // manager's frame around it), as last found for `frame_of`. The watch's thread only.
  Window frame_of = 0;
  Window frame = 0;
  Window button_of = 0;  // the button whose window's parent button_parent is
  Window button_parent = 0;
  std::array<int, 2> stop_pipe{-1, -1};
  std::thread thread;

  // The innermost window under the pointer.
  Window underPointer() const {
    Window w = root;
    for (int depth = 0; depth < kMaxDepth; ++depth) {
      Window r = 0;
      Window child = 0;
      int rx = 0;
      int ry = 0;
      int wx = 0;
      int wy = 0;
      unsigned int mask = 0;
      if (XQueryPointer(display, w, &r, &child, &rx, &ry, &wx, &wy, &mask) == 0 || child == 0) {
        break;
      }
      w = child;
    }
    return w;
  }

  // Whether `w` is `top` or inside it.
  bool within(Window w, Window top) const {
    for (int depth = 0; depth < kMaxDepth && w != 0; ++depth) {
      if (w == top) return true;
      Window r = 0;
      Window parent = 0;
      Window* children = nullptr;
      unsigned int n = 0;
      if (XQueryTree(display, w, &r, &parent, &children, &n) == 0) return false;
      if (children != nullptr) XFree(children);
      if (w == r) return false;
      w = parent;
    }
    return false;
  }

  // Two round trips to the X server (each may wait behind a frame the server is copying): the
  // window under the pointer must be the station's (or the window manager's frame around it),
  // and in the button's parent window, the button's.
  bool pointerOnButton() {
    const Window b = button.load();
    const Window top = top_level.load();
    if (b == 0 || top == 0) return false;
    Window r = 0;
    Window child = 0;
    int rx = 0;
    int ry = 0;
    int wx = 0;
    int wy = 0;
    unsigned int mask = 0;
    if (XQueryPointer(display, root, &r, &child, &rx, &ry, &wx, &wy, &mask) == 0 || child == 0) {
      return false;
    }
    if (top != frame_of || child != frame) {
      if (!within(top, child)) return false;  // another window is on top there
      frame_of = top;
      frame = child;
    }
    if (b != button_of) {  // the window the button's is a child of, found once
      Window* children = nullptr;
      unsigned int n = 0;
      Window p = 0;
      if (XQueryTree(display, b, &r, &p, &children, &n) == 0) return false;
      if (children != nullptr) XFree(children);
      button_of = b;
      button_parent = p;
    }
    return XQueryPointer(display, button_parent, &r, &child, &rx, &ry, &wx, &wy, &mask) != 0 &&
           child == b;
  }

  bool keyboardOnStation() const {
    const Window top = top_level.load();
    if (top == 0) return false;
    Window focus = 0;
    int revert = 0;
    XGetInputFocus(display, &focus, &revert);
    if (focus == PointerRoot) focus = underPointer();  // no window manager: focus follows it
    return focus != 0 && within(focus, top);
  }

  void run() {
    Time last = 0;
    std::array<pollfd, 2> fds{{{ConnectionNumber(display), POLLIN, 0}, {stop_pipe[0], POLLIN, 0}}};
    for (;;) {
      while (XPending(display) > 0) {
        XEvent ev;
        XNextEvent(display, &ev);
        XGenericEventCookie* cookie = &ev.xcookie;
        if (cookie->type != GenericEvent || cookie->extension != xi_opcode ||
            XGetEventData(display, cookie) == 0) {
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
      if ((fds[1].revents & POLLIN) != 0) return;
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
  if (pipe(impl->stop_pipe.data()) != 0) {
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
  const char byte = 0;
  (void)!write(impl_->stop_pipe[1], &byte, 1);
  impl_->thread.join();
  close(impl_->stop_pipe[0]);
  close(impl_->stop_pipe[1]);
  XCloseDisplay(impl_->display);
  std::lock_guard lock(quiet_mutex);
  std::erase(quiet_displays, impl_->display);
}

void EstopWatch::setWindows(unsigned long button, unsigned long top_level) {
  impl_->button.store(button);
  impl_->top_level.store(top_level);
}

std::uint64_t EstopWatch::presses() const { return impl_->presses.load(); }

bool EstopWatch::claim(unsigned long x_time) {
  return x_time == 0 || impl_->claimed.exchange(x_time) != x_time;
}

}  // namespace apscr::app
