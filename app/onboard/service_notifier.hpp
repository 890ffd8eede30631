#pragma once
// apscr-onboard as a systemd service (Type=notify): readiness, status, and the service
// watchdog's pets, through libsystemd's sd_notify. Outside systemd (no NOTIFY_SOCKET) every
// call does nothing.

#include <chrono>
#include <cstdint>
#include <string>

namespace apscr::app {

class ServiceNotifier {
 public:
  using Clock = std::chrono::steady_clock;
  /// Reads the service's watchdog interval (WATCHDOG_USEC, for this process) once.
  ServiceNotifier();

  /// The program is ready: the hardware is open and the link is up.
  void ready(const std::string& status);
  /// Free text that `systemctl status` shows.
  void status(const std::string& text);
  /// The control loop has completed a tick at `now`: pets the watchdog, at most every quarter
  /// of its interval. A loop that stops ticking stops petting, and systemd ends the process
  /// (the I/O board's own watchdog then makes the outputs safe; the unit never restarts it).
  void loopAlive(Clock::time_point now);
  /// The program is stopping (the safe state is written).
  void stopping();

  /// The watchdog interval systemd asked for; zero when there is none.
  [[nodiscard]] std::chrono::microseconds watchdogInterval() const { return interval_; }
  [[nodiscard]] std::uint64_t pets() const { return pets_; }

 private:
  std::chrono::microseconds interval_{0};
  Clock::time_point last_pet_{};
  std::uint64_t pets_ = 0;
};

}  // namespace apscr::app
