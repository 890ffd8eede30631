#pragma once
// Landmark IDs as codewords: a landmark read with one bit flipped (a disc lost under a cable,
// a dot over it) must not become another landmark of the map. IDs that differ in at least 3
// bits keep a misread of 1 or 2 bits out of the map.

#include "apscr/localization/landmark_map.hpp"

#include <vector>

namespace apscr::localization {

/// The bits of a family's ID: ir3x3 9, circle4x4 12.
[[nodiscard]] int idBits(LandmarkFamily family);
/// How many bits two IDs differ in.
[[nodiscard]] int hammingDistance(int a, int b);

/// The distance the plant's maps should keep between any two IDs of a family.
inline constexpr int kRecommendedIdDistance = 3;

struct IdSuggestion {
  std::vector<int> ids;  ///< ascending; empty when even distance 1 cannot hold that many
  /// The smallest distance among them and from them to the kept ones (the kept ones among
  /// themselves are not counted); the number of bits when there is no pair.
  int min_distance = 0;
};

/// `count` IDs of `family` with the largest smallest pairwise distance this search reaches
/// (greedy constructions in several orders, deterministic), beside the IDs in `keep` (a map's
/// IDs already on the ceiling, which are kept and counted against). ID 0 (no ID marks: three
/// stray bright spots at a right angle read as it) is never proposed.
[[nodiscard]] IdSuggestion suggestIds(LandmarkFamily family, int count,
                                      const std::vector<int>& keep = {});

/// Two IDs of one family in a map closer than a distance.
struct IdConflict {
  LandmarkFamily family = LandmarkFamily::Ir3x3;
  int a = 0;
  int b = 0;
  int distance = 0;
};

/// Every pair of a map's IDs of one family closer than `min_distance`, closest first.
[[nodiscard]] std::vector<IdConflict> closeIdPairs(const LandmarkMap& map,
                                                   int min_distance = kRecommendedIdDistance);

}  // namespace apscr::localization
