#include "service_notifier.hpp"

#include <systemd/sd-daemon.h>

namespace apscr::app {

ServiceNotifier::ServiceNotifier() {
  std::uint64_t usec = 0;
  // 0: no watchdog asked for (or meant for another process); > 0: the interval.
  if (sd_watchdog_enabled(0, &usec) > 0) interval_ = std::chrono::microseconds(usec);
}

void ServiceNotifier::ready(const std::string& status) {
  // discarded: without systemd (no NOTIFY_SOCKET) there is nobody to tell.
  (void)sd_notify(0, ("READY=1\nSTATUS=" + status).c_str());
}

void ServiceNotifier::status(const std::string& text) {
  // discarded: without systemd (no NOTIFY_SOCKET) there is nobody to tell.
  (void)sd_notify(0, ("STATUS=" + text).c_str());
}

void ServiceNotifier::loopAlive(Clock::time_point now) {
  if (interval_.count() == 0) return;
  if (pets_ > 0 && now - last_pet_ < interval_ / 4) return;
  last_pet_ = now;
  ++pets_;
  // discarded: a pet that does not arrive is what systemd's watchdog is there to catch.
  (void)sd_notify(0, "WATCHDOG=1");
}

void ServiceNotifier::stopping() {
  // discarded: without systemd (no NOTIFY_SOCKET) there is nobody to tell.
  (void)sd_notify(0, "STOPPING=1\nSTATUS=stopping: outputs safe");
}

}  // namespace apscr::app
