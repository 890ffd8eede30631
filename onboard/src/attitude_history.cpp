#include "apscr/onboard/attitude_history.hpp"

#include <algorithm>
#include <cmath>

namespace apscr::onboard {

void AttitudeHistory::add(const core::Stamped<double>& roll, const core::Stamped<double>& pitch) {
  if (!roll.valid || !pitch.valid || !std::isfinite(roll.value) || !std::isfinite(pitch.value)) {
    return;
  }
  const std::int64_t stamp = core::toNanoseconds(roll.stamp);
  std::lock_guard lock(mutex_);
  if (!readings_.empty() && stamp <= readings_.back().stamp_ns) return;  // in time order only
  readings_.push_back({stamp, {roll.value, pitch.value}});
  while (readings_.size() > capacity_) readings_.pop_front();
}

std::optional<localization::Attitude> AttitudeHistory::at(std::int64_t stamp_ns,
                                                          std::int64_t max_gap_ns) const {
  std::lock_guard lock(mutex_);
  const auto after =
      std::lower_bound(readings_.begin(), readings_.end(), stamp_ns,
                       [](const Reading& r, std::int64_t t) { return r.stamp_ns < t; });
  const Reading* best = nullptr;
  if (after != readings_.end()) best = &*after;
  if (after != readings_.begin()) {
    const Reading& before = *std::prev(after);
    if (best == nullptr || stamp_ns - before.stamp_ns <= best->stamp_ns - stamp_ns) best = &before;
  }
  if (best == nullptr || std::abs(best->stamp_ns - stamp_ns) > max_gap_ns) return std::nullopt;
  return best->attitude;
}

std::optional<AttitudeHistory::Mean> AttitudeHistory::mean(std::int64_t stamp_ns,
                                                           std::int64_t half_window_ns) const {
  std::lock_guard lock(mutex_);
  Mean m;
  double roll = 0.0;
  double pitch = 0.0;
  for (auto it = std::lower_bound(readings_.begin(), readings_.end(), stamp_ns - half_window_ns,
                                  [](const Reading&r, std::int64_t t) { return r.stamp_ns < t; });
       it != readings_.end() && it->stamp_ns <= stamp_ns + half_window_ns; ++it) {
    roll += it->attitude.roll_rad;
    pitch += it->attitude.pitch_rad;
    ++m.readings;
  }
  if (m.readings == 0) return std::nullopt;
  m.attitude = {roll / m.readings, pitch / m.readings};
  return m;
}

std::size_t AttitudeHistory::size() const {
  std::lock_guard lock(mutex_);
  return readings_.size();
}

}  // namespace apscr::onboard
