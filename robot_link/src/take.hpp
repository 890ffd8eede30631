#pragma once
// Private to robot_link: taking fixed-size samples (bounded strings only, so no loans).

#include <dds/dds.h>

#include <array>
#include <cstddef>

namespace apscr::link::detail {

/// Takes up to N samples of T from `reader` and calls `on_sample(const T&, const
/// dds_sample_info_t&)` for each one that carries data. Returns the DDS return code of the take (>=
/// 0: number taken).
template <typename T, std::size_t N = 32, typename F>
dds_return_t takeEachWithInfo(dds_entity_t reader, F&& on_sample) {
  std::array<T, N> samples{};
  std::array<dds_sample_info_t, N> infos{};
  std::array<void*, N> ptrs{};
  for (std::size_t i = 0; i < N; ++i) ptrs[i] = &samples[i];
  const dds_return_t n = dds_take(reader, ptrs.data(), infos.data(), N, N);
  for (dds_return_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (infos[k].valid_data) on_sample(samples[k], infos[k]);
  }
  return n;
}

/// As takeEachWithInfo, for samples whose writer does not matter.
template <typename T, std::size_t N = 32, typename F>
dds_return_t takeEach(dds_entity_t reader, F&& on_sample) {
  return takeEachWithInfo<T, N>(
      reader, [&](const T& sample, const dds_sample_info_t&) { on_sample(sample); });
}

}  // namespace apscr::link::detail
