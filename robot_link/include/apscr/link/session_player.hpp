#pragma once

#include "apscr/core/status.hpp"
#include "apscr/link/link_config.hpp"
#include "apscr/recording/mcap_types.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace apscr::link {

struct PlayerOptions {
  double rate = 1.0;                  ///< plant seconds of the recording per real second
  std::chrono::nanoseconds start{0};  ///< offset from the recording's first message
  bool loop = false;                  ///< start again at `start` after the last message
  bool start_paused = false;
  /// Before the first message: wait up to this long for readers to match (a message written
  /// before discovery has matched a reader is lost to it), then until no new one matches for
  /// 200 ms. Playing starts after the wait even when nobody listens.
  std::chrono::milliseconds wait_for_readers{2000};
  /// A live robot's heartbeat on the partition (a robot's or a simulator's, not a replay's)
  /// stops the player, before its first message or at any moment while it plays: stations
  /// there would show the recording as that robot. false: played anyway (apscr replay --force).
  bool refuse_live_robot = true;
  /// Topics to publish; empty: every robot-to-station topic in the file.
  std::vector<std::string> topics;
};

/// Where a player is.
struct PlayerProgress {
  recording::TimeNs start = 0;     ///< the recording's first message
  recording::TimeNs end = 0;       ///< its last
  recording::TimeNs position = 0;  ///< log time of the last message published
  std::uint64_t published = 0;
  std::map<std::string, std::uint64_t> per_topic;
  bool paused = false;
  double rate = 1.0;
};

/// Publishes a recording back onto the link with its original timing: each message's bytes
/// decoded with the topic's own type and written with the topic's QoS, so any station or tool
/// sees the session as it was. Only robot-to-station topics are ever published (pose, fixes,
/// camera, state, robot heartbeats, acknowledgements, pongs): recorded commands, teleoperation
/// and station heartbeats are never replayed, so a replay cannot drive or command a robot.
/// run() blocks its caller; the controls may be called from any other thread.
class SessionPlayer {
 public:
  /// Opens the file (by its index) and joins the link; an error names what is wrong.
  [[nodiscard]] static core::Expected<std::unique_ptr<SessionPlayer>> open(const LinkConfig& config,
                                                                           const std::string& path,
                                                                           PlayerOptions options);
  ~SessionPlayer();
  SessionPlayer(const SessionPlayer&) = delete;
  SessionPlayer& operator=(const SessionPlayer&) = delete;

  /// Plays until the end (with loop, until `stop`), or until `stop` is set.
  [[nodiscard]] core::Status run(const std::atomic<bool>& stop);

  void setPaused(bool paused);
  /// While paused: publishes the next message and pauses again.
  void step();
  void setRate(double rate);
  [[nodiscard]] PlayerProgress progress() const;
  /// Topics of the file that will be published, and those that never are.
  [[nodiscard]] const std::vector<std::string>& playedTopics() const;
  [[nodiscard]] const std::vector<std::string>& withheldTopics() const;

 private:
  struct Impl;
  explicit SessionPlayer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::link
