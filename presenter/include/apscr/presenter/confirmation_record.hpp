#pragma once

#include "apscr/core/received.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace apscr::presenter {

/// The record of one Moving Forward after preheat (the source's one human go of a cut): who
/// gave it, when, how long it was held, the robot's torch and gas as this station saw them,
/// and the camera frame it was given on.
struct PreheatConfirmation {
  std::string command_id;
  std::string who;      ///< the operator signed in (OperatorSession::who)
  std::string station;  ///< this station's identity on the link
  std::string origin;   ///< what the robot calls this station
  std::int64_t utc_ns = 0;
  std::chrono::nanoseconds held{0};
  /// The robot's state the operator saw, and this station's clock when it was given.
  std::optional<core::Received<core::RobotStatus>> state;
  core::SteadyTime now{};
  /// The frame file beside the record (its name only) and the robot's stamp of it; empty
  /// when no frame could be saved.
  std::string frame;
  std::int64_t frame_robot_ns = -1;
};

/// Where the record of a confirmation given at `utc_ns` goes, without extension:
/// `<dir>/preheat-<yyyyMMdd-HHmmss-mmm UTC>` (the frame is this with ".png").
[[nodiscard]] std::filesystem::path confirmationBase(const std::filesystem::path& dir,
                                                     std::int64_t utc_ns);

/// Writes `<base>.json` whole or not at all (a temporary file renamed into place, so a crash
/// or a full disk leaves no half record); returns the file, or the reason with its path.
[[nodiscard]] core::Expected<std::filesystem::path> writeConfirmationRecord(
    const std::filesystem::path& base, const PreheatConfirmation& c);

}  // namespace apscr::presenter
