#pragma once

// The RGB-D odometry's ORB matcher: every current descriptor against every reference one, the
// nearest two by Hamming distance (what cv::BFMatcher::knnMatch(k = 2) gives, without its call
// per pair). Private to the localization library; tests/localization/orb_matcher_test.cpp
// checks it against OpenCV's.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace apscr::localization::detail {

/// An ORB descriptor: 256 bits.
struct OrbBits {
  std::array<std::uint64_t, 4> w{};
};

/// Best and second-best descriptor distance of one feature over the candidates offered to it;
/// on a tie the first offered stays best (as OpenCV's).
struct Knn2 {
  int best = -1;  ///< index of the nearest; -1 when nothing was offered
  int best_distance = std::numeric_limits<int>::max();
  int second_distance = std::numeric_limits<int>::max();  ///< max: only one was offered
  void offer(int index, int distance) {
    if (distance < best_distance) {
      second_distance = best_distance;
      best_distance = distance;
      best = index;
    } else if (distance < second_distance) {
      second_distance = distance;
    }
  }
};

/// Whether this processor has the POPCNT instruction (x86-64; false elsewhere).
[[nodiscard]] bool hasPopcnt();

/// knn[q] for every cur[q] over all of `ref` (knn is resized). `popcnt`: with the POPCNT
/// instruction (only where hasPopcnt()); else the portable count. Both give the same result.
void nearestTwo(const std::vector<OrbBits>& cur, const std::vector<OrbBits>& ref,
                std::vector<Knn2>& knn, bool popcnt);

}  // namespace apscr::localization::detail
