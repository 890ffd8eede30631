#pragma once

#include "apscr/core/commands.hpp"
#include "apscr/core/localization_fix.hpp"
#include "apscr/core/received.hpp"
#include "apscr/core/robot_events.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/core/sensor_health.hpp"
#include "apscr/core/static_config.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"
#include "apscr/link/link_config.hpp"
#include "apscr/link/samples.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace apscr::link {

/// A station's (or a tool's) end of the link. A link thread of its own receives samples into
/// a mailbox and sends the station's heartbeat and teleoperation stream; commands are written
/// by the call that sends them. Every public call returns at once and may be made from any
/// thread (the GUI thread polls it from a timer).
class StationLink {
 public:
  /// Joins the link; throws LinkError when DDS cannot start. `clock` stamps arrivals and
  /// paces the heartbeat; it must outlive the link.
  explicit StationLink(const LinkConfig& config, const core::Clock& clock = systemClock());
  ~StationLink();
  StationLink(const StationLink&) = delete;
  StationLink& operator=(const StationLink&) = delete;

  /// Writes a command at once, on the calling thread, and returns it as sent (its id and
  /// sequence number). A reliable keep-last write: it does not wait for the robot, and takes
  /// tens of microseconds. `written`, when given, gets the write's status: a failed write never
  /// left this station (a station shows it as not sent rather than waiting for an answer).
  core::OperatorCommand sendCommand(core::CommandKind kind, core::Status* written = nullptr);

  /// Writes a request to the plant simulator (apscr_sim_fault) at once, as sendCommand does:
  /// start `fault` now for `duration_s` of plant time. Numbered from the commands' sequence,
  /// so its answer comes through takeAcks() under the returned id.
  /// `written`, when given, gets the write's status, as sendCommand's.
  core::SimFaultRequest injectSimFault(const std::string& fault, double duration_s,
                                       core::Status* written = nullptr);
  /// The writes of the link's own thread (the heartbeat, teleoperation) that failed: how many
  /// since the start, and the last one's reason (empty: none).
  struct WriteFailures {
    std::uint64_t count = 0;
    std::string last;
  };
  [[nodiscard]] WriteFailures writeFailures() const;
  /// Whether discovery has matched a simulator both ways for these requests.
  [[nodiscard]] bool simFaultsMatched() const;

  /// What the teleoperation controls ask for now (the window's pad or the gamepad). While the
  /// deadman is held the link thread sends a sample every 50 ms (20 Hz), but only while the
  /// input is fresh: the caller sets a held input again at least every kTeleopInputFresh (the
  /// window's refresh, the gamepad poll). An input older than that counts as let go: one
  /// explicit stop goes out, and nothing more until the caller has let go (a deadman-off input)
  /// and holds it again, so a frozen window or poll stops the robot, not only a frozen link
  /// thread, and a thawed one with the button still down does not start it again. Let go, one
  /// explicit stop goes out at once. Never blocks.
  void setTeleop(const TeleopInput& input);
  [[nodiscard]] TeleopInput teleop() const;
  /// How long a held teleoperation input stays fresh without being set again.
  static constexpr std::chrono::milliseconds kTeleopInputFresh{150};

  /// One round trip to the robot's link layer (apscr_ping -> apscr_pong): nullopt when no
  /// answer came within `timeout`. Blocks the caller (never call it from a GUI thread);
  /// pings from several threads are serialised.
  [[nodiscard]] std::optional<std::chrono::nanoseconds> ping(std::chrono::milliseconds timeout);

  /// Whether discovery has matched the robot both ways for commands (our writer to its reader,
  /// its acknowledgement writer to our reader) and for pings. A reliable command written
  /// before the match is lost, so tools wait for this before they send.
  [[nodiscard]] bool commandsMatched() const;
  [[nodiscard]] bool pingMatched() const;

  [[nodiscard]] std::optional<PoseSample> latestPose() const;
  /// Every pose received since the last call (the oldest dropped past a bound).
  [[nodiscard]] std::vector<PoseSample> takePoses();
  /// The newest landmark fix with its arrival time on this station's clock.
  [[nodiscard]] std::optional<core::Received<core::LocalizationFix>> latestFix() const;
  /// The newest controller state with its arrival time on this station's clock.
  [[nodiscard]] std::optional<core::Received<core::RobotStatus>> latestState() const;
  /// The robot's event log entries received since the last call, in order (at most the last
  /// 200 are kept between calls).
  [[nodiscard]] std::vector<core::RobotEvent> takeEvents();
  /// The robot's static configuration (plant, landmark map, camera), once received.
  [[nodiscard]] std::optional<core::StaticConfig> staticConfig() const;
  /// Every sensor's state, newest, with when it arrived.
  [[nodiscard]] std::optional<core::Received<core::SensorHealth>> latestSensorHealth() const;
  /// The newest preview of the forward RGB-D camera.
  [[nodiscard]] std::optional<RgbdPreviewSample> latestRgbdPreview() const;
  /// The newest camera frame.
  [[nodiscard]] std::optional<FrameSample> latestFrame() const;
  /// When the newest camera frame arrived (without copying its pixels).
  [[nodiscard]] std::optional<core::SteadyTime> lastFrameArrival() const;
  /// Acknowledgements received since the last call.
  [[nodiscard]] std::vector<core::CommandAck> takeAcks();
  /// The newest heartbeat of the robot; nullopt when none has arrived yet.
  [[nodiscard]] std::optional<HeartbeatSample> lastRobotHeartbeat() const;
  /// Whether any heartbeat of a robot on real hardware (not ROLE_SIMULATED_ROBOT) has arrived.
  [[nodiscard]] bool realRobotSeen() const;
  [[nodiscard]] LinkCounters counters() const;
  [[nodiscard]] const std::string& identity() const;
  /// What the robot calls this station: its identity and its participant's GUID prefix
  /// ("name@hex"), taken by the robot from the link itself, never from a sample's fields. The
  /// robot's acknowledgements and RobotState.control_holder name stations by it.
  [[nodiscard]] const std::string& origin() const;

  /// A number that grows with every sample received.
  [[nodiscard]] std::uint64_t updateCount() const;
  /// Waits until updateCount() exceeds `seen` or the timeout passes; true when it did.
  [[nodiscard]] bool waitForUpdate(std::uint64_t seen, std::chrono::milliseconds timeout) const;

  static const core::Clock& systemClock();
  /// The clock this link stamps arrivals with (the one it was made with).
  [[nodiscard]] const core::Clock& clock() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::link
