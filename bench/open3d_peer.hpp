#pragma once

// Open3D 0.16's RGB-D odometry (Steinbrucker et al.'s photometric term, or Park et al.'s hybrid
// of it with a geometric one) as a peer in rgbd_odometry_bench, kept in its own translation
// unit so that Open3D's headers reach nothing else.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace apscr::bench {

struct PeerFrame {
  const std::uint8_t* gray = nullptr;    // width * height, row-major
  const std::uint16_t* depth = nullptr;  // width * height, registered to gray
  int width = 0;
  int height = 0;
  double metres_per_unit = 0.0;
};

enum class Open3dTerm { Color, Hybrid };

struct PeerRun {
  std::vector<std::optional<Eigen::Matrix4d>> previous_from_current;  // per pair; nullopt: failed
  std::vector<double> pair_ms;  // building the frame and its odometry against the previous one
};

/// Frame after frame, each against the one before, from the identity; Open3D's default
/// options, on one thread.
[[nodiscard]] PeerRun runOpen3dOdometry(const std::vector<PeerFrame>& frames, double fx, double fy,
                                        double cx, double cy, Open3dTerm term);

}  // namespace apscr::bench
