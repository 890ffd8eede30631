#pragma once

#include "apscr/core/localization_fix.hpp"
#include "apscr/core/received.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/core/sensor_health.hpp"
#include "apscr/core/time.hpp"
#include "apscr/link/samples.hpp"

#include <chrono>
#include <optional>

namespace apscr::presenter {

/// What the station's panels show at one refresh: the newest of each stream of one session,
/// the live robot or a recording at the review position. Arrival times are on the session's
/// own clock (`now`'s), so every age is the session's: a reviewed state is as fresh as it was.
struct SessionFrame {
  core::SteadyTime now{};
  std::optional<core::Received<core::RobotStatus>> state;
  std::optional<link::PoseSample> pose;
  std::optional<core::Received<core::LocalizationFix>> fix;
  std::optional<core::SteadyTime> frame;  ///< when the newest camera frame arrived
  std::optional<link::FrameSample> frame_sample;
  std::optional<link::RgbdPreviewSample> preview;
  std::optional<core::Received<core::SensorHealth>> sensor_health;
  std::optional<link::HeartbeatSample> robot_heartbeat;  ///< the robot's newest

  /// A state older than this is not shown as the robot's present.
  static constexpr std::chrono::milliseconds kStateFresh{1000};
  /// The state arrived less than kStateFresh before `now`.
  [[nodiscard]] bool fresh() const { return state && now - state->received < kStateFresh; }
};

/// A session the station shows: every refresh takes one frame of it. The live link and a
/// review are the two; the panels cannot tell which one a frame came from.
class SessionSource {
 public:
  virtual ~SessionSource() = default;
  /// The session as of `live_now` (this station's clock): the live link's newest samples, or
  /// the recording at the review position (moved on first while it plays).
  [[nodiscard]] virtual SessionFrame take(core::SteadyTime live_now) = 0;
};

}  // namespace apscr::presenter
