#pragma once
// Statistics the benchmarks print: the same definition in every table.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace apscr::bench {

/// The q-quantile (0 = min, 1 = max) of `v`, the element at floor(q * (n - 1)) once sorted;
/// 0 for an empty set.
[[nodiscard]] inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

}  // namespace apscr::bench
