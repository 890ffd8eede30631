#pragma once

#include "apscr/link/link_config.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace apscr::link {

/// One topic of the link as a monitor sees it.
struct TopicInfo {
  std::string name;               ///< "apscr_pose"
  std::string type;               ///< the IDL type, "apscr::msg::RobotPose"
  std::uint64_t samples = 0;      ///< received since the monitor started
  std::uint64_t dropped_bad = 0;  ///< refused by the field checks
  std::uint32_t publishers = 0;   ///< writers discovery has matched
};

/// A passive observer of the link for tools (`apscr topics`, `apscr echo`): it reads every
/// topic with the topic's own QoS, counts samples, and renders them as JSON; it sends
/// nothing, not even a heartbeat, so the robot never counts it as a station. Single-threaded:
/// call poll() from one thread.
class LinkMonitor {
 public:
  /// Joins the link; throws LinkError when DDS cannot start or `topics` names an unknown one
  /// (empty: every topic).
  explicit LinkMonitor(const LinkConfig& config, const std::vector<std::string>& topics = {});
  ~LinkMonitor();
  LinkMonitor(const LinkMonitor&) = delete;
  LinkMonitor& operator=(const LinkMonitor&) = delete;

  /// Every topic of the link, in the contract's order.
  [[nodiscard]] static std::vector<std::string> topicNames();

  /// Takes what has arrived; with `json`, appends each valid sample as one JSON object (with
  /// "topic") to it. Non-blocking.
  void poll(std::vector<std::string>* json = nullptr);
  /// Waits up to `timeout_ms` for a sample on any monitored topic; true when one is there.
  [[nodiscard]] bool wait(int timeout_ms);
  /// The monitored topics with their counts so far.
  [[nodiscard]] std::vector<TopicInfo> topics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apscr::link
