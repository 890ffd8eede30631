#pragma once

#include "apscr/core/time.hpp"
#include "apscr/localization/pose_solver.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace apscr::onboard {

/// The inclinometer's recent readings, for solving each ceiling frame with the attitude of its
/// capture: written by the onboard loop every tick, read by the cameras' worker. Only readings
/// with both axes valid and finite are kept, in time order.
class AttitudeHistory {
 public:
  explicit AttitudeHistory(std::size_t capacity = 512) : capacity_(capacity) {}

  /// One reading (the two axes are sampled together; the roll's stamp is the reading's).
  void add(const core::Stamped<double>& roll, const core::Stamped<double>& pitch);
  /// The reading nearest `stamp_ns`, when one lies within `max_gap_ns` of it.
  [[nodiscard]] std::optional<localization::Attitude> at(std::int64_t stamp_ns,
                                                         std::int64_t max_gap_ns) const;
  /// The attitude at `stamp_ns` from the readings within `half_window_ns` of it (an
  /// inclinometer's noise averaged over the frame's moment): a straight line fitted through
  /// them by least squares and read at the stamp, so a window that holds only readings before
  /// the frame (the usual case: the frame is solved before later readings exist) gives no lag
  /// while the floor tilts the base. Where a line does not explain the readings to within 2.5
  /// times `noise_rad` (a jolt, a step in the tilt), the window is halved until a line (or,
  /// with fewer than eight readings left, their mean) does; with
  /// fewer than three readings left, or the last reading more than 30 ms before the stamp (a
  /// line is not extrapolated far), the reading nearest the stamp. `sigma_factor` is the estimate's
  /// standard deviation in units of one reading's noise. nullopt when no reading lies in the
  /// window.
  struct Estimate {
    localization::Attitude attitude;
    int readings = 0;
    double sigma_factor = 1.0;
  };
  [[nodiscard]] std::optional<Estimate> estimate(std::int64_t stamp_ns, std::int64_t half_window_ns,
                                                 double noise_rad) const;
  [[nodiscard]] std::size_t size() const;

 private:
  struct Reading {
    std::int64_t stamp_ns;
    localization::Attitude attitude;
  };
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<Reading> readings_;
};

}  // namespace apscr::onboard
