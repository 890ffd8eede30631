#include "orb_matcher.hpp"

namespace apscr::localization::detail {
namespace {

// The loop is written once and compiled twice: with the POPCNT instruction where the processor
// has it (a count in one instruction), and portably.
[[gnu::always_inline]] inline int hamming(const OrbBits& a, const OrbBits& b) {
  return __builtin_popcountll(a.w[0] ^ b.w[0]) + __builtin_popcountll(a.w[1] ^ b.w[1]) +
         __builtin_popcountll(a.w[2] ^ b.w[2]) + __builtin_popcountll(a.w[3] ^ b.w[3]);
}

[[gnu::always_inline]] inline void allPairsBody(const std::vector<OrbBits>& cur,
                                                const std::vector<OrbBits>& ref,
                                                std::vector<Knn2>& knn) {
  for (std::size_t q = 0; q < cur.size(); ++q) {
    Knn2 k;
    const OrbBits d = cur[q];
    for (std::size_t t = 0; t < ref.size(); ++t) k.offer(static_cast<int>(t), hamming(d, ref[t]));
    knn[q] = k;
  }
}

#if defined(__x86_64__)
[[gnu::target("popcnt")]] void allPairsPopcnt(const std::vector<OrbBits>& cur,
                                              const std::vector<OrbBits>& ref,
                                              std::vector<Knn2>& knn) {
  allPairsBody(cur, ref, knn);
}
#endif

void allPairsPortable(const std::vector<OrbBits>& cur, const std::vector<OrbBits>& ref,
                      std::vector<Knn2>& knn) {
  allPairsBody(cur, ref, knn);
}

}  // namespace

bool hasPopcnt() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("popcnt") != 0;
#else
  return false;
#endif
}

void nearestTwo(const std::vector<OrbBits>& cur, const std::vector<OrbBits>& ref,
                std::vector<Knn2>& knn, bool popcnt) {
  knn.assign(cur.size(), Knn2{});
#if defined(__x86_64__)
  if (popcnt) {
    allPairsPopcnt(cur, ref, knn);
    return;
  }
#else
  static_cast<void>(popcnt);  // discarded: no POPCNT path off x86-64
#endif
  allPairsPortable(cur, ref, knn);
}

}  // namespace apscr::localization::detail
