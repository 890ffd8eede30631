#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/pose2.hpp"
#include "apscr/core/time.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apscr::link {

/// A pose as received, with the robot's stamp and the receiver's arrival time.
struct PoseSample {
  core::Pose2WithCovariance pose;
  std::int64_t robot_ns = 0;    ///< robot clock when measured
  core::SteadyTime received{};  ///< receiver's clock on arrival
  core::LocalizationHealth health;
};

/// A heartbeat as received.
struct HeartbeatSample {
  std::string sender;
  /// A robot's heartbeat: it runs on a simulated plant or board (apscr-onboard --sim or
  /// --board-is-simulated), not on a real robot.
  bool simulated = false;
  /// A recording played back (apscr replay) on this partition: no robot is there.
  bool replay = false;
  std::uint32_t seq = 0;
  std::int64_t sender_ns = 0;
  core::SteadyTime received{};
};

/// The forward RGB-D camera's preview as the link carries it: row-major, width x height.
struct RgbdPreviewSample {
  std::int64_t robot_ns = 0;
  int width = 0;
  int height = 0;
  double metres_per_unit = 0.0;  ///< depth unit; a 0 sample has no depth
  std::vector<std::uint8_t> gray;
  std::vector<std::uint16_t> depth;
  core::SteadyTime received{};
};

/// A camera frame as the link carries it: 8-bit mono, row-major, width x height.
struct FrameSample {
  std::int64_t robot_ns = 0;
  int width = 0;
  int height = 0;
  int downscale = 1;  ///< camera pixels per frame pixel
  std::vector<std::uint8_t> pixels;
  core::SteadyTime received{};
  /// The landmark fix made from this very frame (the same robot stamp), joined by FrameFixJoin;
  /// nullopt while it has not arrived (or was lost).
  std::optional<core::LocalizationFix> fix;
};

/// What the operator's teleoperation controls ask for now (the station's side).
struct TeleopInput {
  bool deadman = false;  ///< held: samples go out at 20 Hz; let go: one explicit stop
  double drive_mps = 0.0;
  double boom_mps = 0.0;
  double derrick_mps = 0.0;
};

/// What DDS says of the stations' heartbeat stream (the robot's link supervision).
struct LinkSupervision {
  std::uint32_t stations_alive = 0;    ///< heartbeat writers whose lease holds
  std::uint64_t deadlines_missed = 0;  ///< total: a station's beats stopped, it did not leave
  std::uint64_t liveliness_lost = 0;   ///< total: a station's lease ran out
};

/// Counters of what a link endpoint has seen, for health displays and tests.
struct LinkCounters {
  std::uint64_t poses = 0;
  std::uint64_t fixes = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t acks = 0;
  std::uint64_t commands = 0;
  std::uint64_t teleop = 0;  ///< teleoperation samples received
  std::uint64_t pings = 0;   ///< link pings answered (robot) or sent (station)
  /// Robot: ping answers whose write failed (the pinger sees them lost; counted, not hidden).
  std::uint64_t pongs_not_written = 0;
  std::uint64_t dropped_bad = 0;  ///< samples refused by the field checks, never acted on
  /// Commands and teleoperation samples whose writer's participant could not be found (it
  /// left between its write and the robot's take): no origin, so never acted on (an
  /// emergency stop excepted).
  std::uint64_t dropped_unresolved = 0;
  /// Station: held teleoperation inputs let go because nobody set them again in time
  /// (StationLink::kTeleopInputFresh): a frozen window or gamepad poll.
  std::uint64_t teleop_stale = 0;
};

}  // namespace apscr::link
