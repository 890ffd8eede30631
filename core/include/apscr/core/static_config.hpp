#pragma once

#include "apscr/core/plant_layout.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace apscr::core {

/// What the robot works with and every station should draw with: published once, durable
/// (a station that joins later gets it), and recorded with every session.
struct StaticConfig {
  /// The longest landmark map or camera file text the link carries, and the longest file name.
  static constexpr std::size_t kMaxTextBytes = 16383;
  static constexpr std::size_t kMaxFileNameBytes = 255;
  std::string robot;  ///< the robot's identity on the link
  std::int64_t stamp_ns = 0;
  PlantLayout layout;
  std::string landmark_map_file;  ///< where the robot read it
  std::string landmark_map_yaml;  ///< its text
  std::string camera_file;
  std::string camera_yaml;
  /// The faults the plant simulator injects on request (apscr_sim_fault), by name; empty for
  /// a real robot (the station offers its simulator panel only when this is not empty).
  std::vector<std::string> sim_faults;
};

}  // namespace apscr::core
