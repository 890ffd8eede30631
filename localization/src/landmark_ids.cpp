#include "apscr/localization/landmark_ids.hpp"

#include <algorithm>
#include <bit>
#include <numeric>
#include <random>

namespace apscr::localization {

int idBits(LandmarkFamily family) { return family == LandmarkFamily::Ir3x3 ? 9 : 12; }

int hammingDistance(int a, int b) { return std::popcount(static_cast<unsigned>(a ^ b)); }

namespace {

// Greedy: each candidate in `order` joins when it keeps `distance` from every chosen one.
std::vector<int> greedyCode(const std::vector<int>& order, const std::vector<int>& keep,
                            int distance, int count) {
  std::vector<int> chosen = keep;
  const std::size_t want = keep.size() + static_cast<std::size_t>(count);
  for (const int id : order) {
    if (chosen.size() >= want) break;
    if (std::all_of(chosen.begin(), chosen.end(),
                    [&](int c) { return hammingDistance(c, id) >= distance; })) {
      chosen.push_back(id);
    }
  }
  if (chosen.size() < want) return {};
  return {chosen.begin() + static_cast<std::ptrdiff_t>(keep.size()), chosen.end()};
}

}  // namespace

IdSuggestion suggestIds(LandmarkFamily family, int count, const std::vector<int>& keep) {
  IdSuggestion out;
  if (count <= 0) return out;
  const int bits = idBits(family);
  std::vector<int> base(static_cast<std::size_t>((1 << bits) - 1));
  std::iota(base.begin(), base.end(), 1);  // 0 is never proposed
  base.erase(
      std::remove_if(base.begin(), base.end(),
                     [&](int id) { return std::find(keep.begin(), keep.end(), id) != keep.end(); }),
      base.end());
  // Lexicographic order first (the lexicode: a good code for its length), then fixed shuffles.
  // The distance asked is between the new IDs and from them to the kept ones (which may be
  // closer to each other: they are on the ceiling already).
  std::mt19937 rng(20261222);
  std::vector<std::vector<int>> orders{base};
  for (int k = 0; k < 24; ++k) {
    std::vector<int> o = base;
    std::shuffle(o.begin(), o.end(), rng);
    orders.push_back(std::move(o));
  }
  for (int distance = bits; distance >= 1; --distance) {
    for (const auto& order : orders) {
      std::vector<int> ids = greedyCode(order, keep, distance, count);
      if (ids.empty()) continue;
      std::sort(ids.begin(), ids.end());
      // The smallest distance measured, among the new ones and to the kept ones.
      int closest = bits;
      for (std::size_t i = 0; i < ids.size(); ++i) {
        for (std::size_t j = i + 1; j < ids.size(); ++j)
          closest = std::min(closest, hammingDistance(ids[i], ids[j]));
        for (const int k : keep) closest = std::min(closest, hammingDistance(ids[i], k));
      }
      out.ids = std::move(ids);
      out.min_distance = closest;
      return out;
    }
  }
  return out;
}

std::vector<IdConflict> closeIdPairs(const LandmarkMap& map, int min_distance) {
  std::vector<IdConflict> out;
  const auto& all = map.landmarks();
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      if (all[i].family != all[j].family) continue;
      const int d = hammingDistance(all[i].id, all[j].id);
      if (d < min_distance) {
        out.push_back(
            {all[i].family, std::min(all[i].id, all[j].id), std::max(all[i].id, all[j].id), d});
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const IdConflict& x, const IdConflict& y) {
    return x.distance < y.distance;
  });
  return out;
}

}  // namespace apscr::localization
