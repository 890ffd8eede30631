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

namespace {

/// A line through each axis of the readings [first, last) by least squares, read at `stamp_ns`;
/// their mean when fewer than three or all at one moment. With the fit's residual (the larger
/// axis's RMS), which says whether a line explains them.
template <typename It>
AttitudeHistory::Estimate fitAt(It first, It last, std::int64_t stamp_ns, double& residual_rms) {
  const auto n = static_cast<int>(std::distance(first, last));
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
  AttitudeHistory::Estimate e;
  e.readings = n;
  const bool line = n >= 3 && sxx > 0.0;
  const double roll_slope = line ? sx_roll / sxx : 0.0;
  const double pitch_slope = line ? sx_pitch / sxx : 0.0;
  double roll_sq = 0.0;
  double pitch_sq = 0.0;
  for (auto it = first; it != last; ++it) {
    const double dt = static_cast<double>(it->stamp_ns - stamp_ns) * 1e-9 - t_mean;
    const double r = it->attitude.roll_rad - (roll_mean + roll_slope * dt);
    const double p = it->attitude.pitch_rad - (pitch_mean + pitch_slope * dt);
    roll_sq += r * r;
    pitch_sq += p * p;
  }
  residual_rms = std::sqrt(std::max(roll_sq, pitch_sq) / n);
  if (!line) {
    e.attitude = {roll_mean, pitch_mean};
    e.sigma_factor = 1.0 / std::sqrt(static_cast<double>(n));
    return e;
  }
  e.attitude = {roll_mean - roll_slope * t_mean, pitch_mean - pitch_slope * t_mean};
  e.sigma_factor = std::sqrt(1.0 / n + t_mean * t_mean / sxx);
  return e;
}

/// The mean of the readings [first, last), with the larger axis's RMS deviation from it.
template <typename It>
AttitudeHistory::Estimate meanOf(It first, It last, double& residual_rms) {
  const auto n = static_cast<int>(std::distance(first, last));
  double roll = 0.0;
  double pitch = 0.0;
  for (auto it = first; it != last; ++it) {
    roll += it->attitude.roll_rad / n;
    pitch += it->attitude.pitch_rad / n;
  }
  double roll_sq = 0.0;
  double pitch_sq = 0.0;
  for (auto it = first; it != last; ++it) {
    roll_sq += (it->attitude.roll_rad - roll) * (it->attitude.roll_rad - roll);
    pitch_sq += (it->attitude.pitch_rad - pitch) * (it->attitude.pitch_rad - pitch);
  }
  residual_rms = std::sqrt(std::max(roll_sq, pitch_sq) / n);
  AttitudeHistory::Estimate e;
  e.attitude = {roll, pitch};
  e.readings = n;
  e.sigma_factor = 1.0 / std::sqrt(static_cast<double>(n));
  return e;
}

}  // namespace

std::optional<AttitudeHistory::Estimate> AttitudeHistory::estimate(std::int64_t stamp_ns,
                                                                   std::int64_t half_window_ns,
                                                                   double noise_rad) const {
  std::lock_guard lock(mutex_);
  const auto in_window = [&](std::int64_t half) {
    const auto first =
        std::lower_bound(readings_.begin(), readings_.end(), stamp_ns - half,
                         [](const Reading& r, std::int64_t t) { return r.stamp_ns < t; });
    auto last = first;
    while (last != readings_.end() && last->stamp_ns <= stamp_ns + half) ++last;
    return std::make_pair(first, last);
  };
  // A line must explain the readings to within their noise; where it does not (the base was
  // jolted, a step in the tilt), the window shrinks towards the frame until it does, and with
  // fewer than three readings left the one nearest the frame stands for it.
  const double explained = std::max(2.5 * noise_rad, 1e-9);
  const auto [all_first, all_last] = in_window(half_window_ns);
  if (all_first == all_last) return std::nullopt;  // no reading in the window at all
  // A line is read at most 30 ms beyond its last reading (an inclinometer that stalled is
  // not extrapolated), and only through three readings or more.
  const bool near_end = stamp_ns - std::prev(all_last)->stamp_ns <= 30'000'000;
  for (std::int64_t half = half_window_ns; half > 0 && near_end; half /= 2) {
    const auto [first, last] = in_window(half);
    const auto n = std::distance(first, last);
    if (n < 3) break;
    double residual = 0.0;
    // Shrunk after a jolt, the window holds a few readings from after it: a line through so
    // few, read at its end, is noisier than their mean, whose lag over so short a window is
    // small.
    Estimate e = half == half_window_ns || n >= 8 ? fitAt(first, last, stamp_ns, residual)
                                                  : meanOf(first, last, residual);
    if (residual <= explained) {
      // Readings that scatter more than the inclinometer's noise make the estimate less sure.
      e.sigma_factor *= std::max(1.0, residual / std::max(noise_rad, 1e-12));
      return e;
    }
  }
  const auto first = all_first;
  const auto last = all_last;
  const auto nearest = std::min_element(first, last, [&](const Reading& a, const Reading& b) {
    return std::abs(a.stamp_ns - stamp_ns) < std::abs(b.stamp_ns - stamp_ns);
  });
  Estimate e;
  e.attitude = nearest->attitude;
  e.readings = 1;
  e.sigma_factor = 1.0;
  return e;
}

std::size_t AttitudeHistory::size() const {
  std::lock_guard lock(mutex_);
  return readings_.size();
}

}  // namespace apscr::onboard
