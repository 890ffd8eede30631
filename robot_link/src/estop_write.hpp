#pragma once

#include "apscr/core/status.hpp"

#include <string>
#include <utility>

namespace apscr::link::detail {

/// How many times an emergency stop is written before the station is told it did not go out:
/// alternately on its own topic and the commands topic when it has its own; twice when it goes
/// with the commands alone (each attempt on a full reliable queue may block for the writer's
/// 100 ms, and the operator must hear at once that the stop did not go out).
inline constexpr int kEmergencyStopAttempts = 3;
inline constexpr int kEmergencyStopAttemptsOnePath = 2;

/// Writes an emergency stop and, when a write fails, writes it again at once: alternately on its
/// own topic and on the commands topic when it has its own (`own_path`), so one failing writer
/// cannot hold the stop back. `write(bool on_own_topic)` makes one attempt. Returns the first
/// success, or a failure saying how often and where it was tried, with the first attempt's
/// reason and the last one's when they differ. A stop that arrives twice is carried out twice:
/// the robot never takes an emergency stop for a repeat, and a second one finds it latched.
template <typename Write>
core::Status writeEmergencyStop(bool own_path, Write&& write) {
  const int attempts = own_path ? kEmergencyStopAttempts : kEmergencyStopAttemptsOnePath;
  core::Status first;
  core::Status last;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    last = std::forward<Write>(write)(own_path && attempt % 2 == 0);
    if (last.ok()) return last;
    if (attempt == 0) first = last;
  }
  std::string message = first.message();
  if (last.message() != first.message()) message += "; then " + last.message();
  message += " (tried " + std::to_string(attempts) +
             (own_path ? " times, on the stop's topic and the commands')" : " times)");
  return {last.code(), std::move(message)};
}

}  // namespace apscr::link::detail
