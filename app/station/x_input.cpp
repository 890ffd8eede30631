#include "x_input.hpp"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>

namespace apscr::testing {

struct XInput::Impl {
  Display* display = nullptr;
  KeyCode escape = 0;
};

std::unique_ptr<XInput> XInput::open(const std::string& display, std::string& why) {
  Display* d = XOpenDisplay(display.empty() ? nullptr : display.c_str());
  if (d == nullptr) {
    why = "cannot open the X display";
    return nullptr;
  }
  int event_base = 0;
  int error_base = 0;
  int major = 0;
  int minor = 0;
  if (XTestQueryExtension(d, &event_base, &error_base, &major, &minor) == 0) {
    XCloseDisplay(d);
    why = "the X server has no XTEST extension";
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->display = d;
  impl->escape = XKeysymToKeycode(d, XK_Escape);
  return std::unique_ptr<XInput>(new XInput(std::move(impl)));
}

XInput::XInput(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

XInput::~XInput() { XCloseDisplay(impl_->display); }

void XInput::moveTo(int x, int y) {
  XTestFakeMotionEvent(impl_->display, -1, x, y, CurrentTime);
  XFlush(impl_->display);
}

void XInput::button(bool press) {
  XTestFakeButtonEvent(impl_->display, 1, press ? True : False, CurrentTime);
  XFlush(impl_->display);
}

void XInput::escape(bool press) {
  XTestFakeKeyEvent(impl_->display, impl_->escape, press ? True : False, CurrentTime);
  XFlush(impl_->display);
}

}  // namespace apscr::testing
