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

std::optional<AttitudeHistory::Estimate> AttitudeHistory::estimate(
    std::int64_t stamp_ns, std::int64_t half_window_ns) const {
  std::lock_guard lock(mutex_);
  const auto first =
      std::lower_bound(readings_.begin(), readings_.end(), stamp_ns - half_window_ns,
                       [](const Reading& r, std::int64_t t) { return r.stamp_ns < t; });
  auto last = first;
  while (last != readings_.end() && last->stamp_ns <= stamp_ns + half_window_ns) ++last;
  const auto n = static_cast<int>(std::distance(first, last));
  if (n == 0) return std::nullopt;
  // Times in seconds from the frame: the fitted line's value at 0 is the estimate.
  double t_mean = 0.0;
  double roll_mean = 0.0;
  double pitch_mean = 0.0;
  for (auto it = first; it != last; ++it) {
    t_mean += static_cast<double>(it->stamp_ns - stamp_ns) * 1e-9;
    roll_mean += it->attitude.roll_rad;
    pitch_mean += it->attitude.pitch_rad;
  }
  t_mean /= n;
  roll_mean /= n;
  pitch_mean /= n;
  double sxx = 0.0;
  double sx_roll = 0.0;
  double sx_pitch = 0.0;
  for (auto it = first; it != last; ++it) {
    const double dt = static_cast<double>(it->stamp_ns - stamp_ns) * 1e-9 - t_mean;
    sxx += dt * dt;
    sx_roll += dt * (it->attitude.roll_rad - roll_mean);
    sx_pitch += dt * (it->attitude.pitch_rad - pitch_mean);
  }
  Estimate e;
  e.readings = n;
  if (n < 3 || sxx <= 0.0) {
    e.attitude = {roll_mean, pitch_mean};
    e.sigma_factor = 1.0 / std::sqrt(static_cast<double>(n));
    return e;
  }
  e.attitude = {roll_mean - sx_roll / sxx * t_mean, pitch_mean - sx_pitch / sxx * t_mean};
  e.sigma_factor = std::sqrt(1.0 / n + t_mean * t_mean / sxx);
  return e;
}

std::size_t AttitudeHistory::size() const {
  std::lock_guard lock(mutex_);
  return readings_.size();
}

}  // namespace apscr::onboard
