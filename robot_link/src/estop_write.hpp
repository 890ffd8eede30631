#pragma once

#include "apscr/core/status.hpp"

#include <string>
#include <utility>

namespace apscr::link::detail {

/// How many times an emergency stop is written before the station is told it did not go out.
inline constexpr int kEmergencyStopAttempts = 3;

/// Writes an emergency stop and, when a write fails, writes it again at once: alternately on its
/// own topic and on the commands topic when it has its own (`own_path`), so one failing writer
/// cannot hold the stop back. `write(bool on_own_topic)` makes one attempt. Returns the first
/// success, or the last failure saying how often and where it was tried. A stop written twice is
/// harmless: the robot answers the second as a repeat of the first (same command id).
template <typename Write>
core::Status writeEmergencyStop(bool own_path, Write&& write) {
  core::Status status;
  for (int attempt = 0; attempt < kEmergencyStopAttempts; ++attempt) {
    status = std::forward<Write>(write)(own_path && attempt % 2 == 0);
    if (status.ok()) return status;
  }
  return {status.code(),
          status.message() + " (tried " + std::to_string(kEmergencyStopAttempts) +
              (own_path ? " times, on the stop's topic and the commands'" : " times") + ")"};
}

}  // namespace apscr::link::detail
