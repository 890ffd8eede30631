#include "apscr/widgets/model/time_series.hpp"

#include <algorithm>
#include <cmath>

namespace apscr::widgets::model {

bool TimeSeries::append(double t_s, double value) {
  if (!std::isfinite(t_s) || !std::isfinite(value)) return false;
  if (!samples_.empty() && t_s < samples_.back().t) return false;
  samples_.push_back({t_s, value});
  while (!samples_.empty() && samples_.front().t < t_s - span_s_) samples_.pop_front();
  return true;
}

std::optional<double> TimeSeries::last() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.back().v;
}

std::optional<double> TimeSeries::at(double t_s) const {
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                   [](double t, const Sample& s) { return t < s.t; });
  if (it == samples_.begin()) return std::nullopt;
  return std::prev(it)->v;
}

std::vector<TimeSeries::Column> TimeSeries::columns(double t0, double t1, int n) const {
  std::vector<Column> out(static_cast<std::size_t>(std::max(0, n)));
  if (n <= 0 || !(t1 > t0)) return out;
  const double width = (t1 - t0) / n;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t0,
                             [](const Sample& s, double t) { return s.t < t; });
  for (; it != samples_.end() && it->t < t1; ++it) {
    const auto c = std::min(n - 1, static_cast<int>((it->t - t0) / width));
    Column& col = out[static_cast<std::size_t>(c)];
    if (!col.has) {
      col = {it->v, it->v, true};
    } else {
      col.min = std::min(col.min, it->v);
      col.max = std::max(col.max, it->v);
    }
  }
  return out;
}

std::optional<std::pair<double, double>> TimeSeries::range(double t0, double t1) const {
  std::optional<std::pair<double, double>> r;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t0,
                             [](const Sample& s, double t) { return s.t < t; });
  for (; it != samples_.end() && it->t <= t1; ++it) {
    if (!r) {
      r = std::make_pair(it->v, it->v);
    } else {
      r->first = std::min(r->first, it->v);
      r->second = std::max(r->second, it->v);
    }
  }
  return r;
}

std::pair<double, double> niceRange(double lo, double hi, double min_span,
                                    std::optional<double> must) {
  if (must) {
    lo = std::min(lo, *must);
    hi = std::max(hi, *must);
  }
  if (hi - lo < min_span) {
    const double mid = (lo + hi) / 2.0;
    lo = mid - min_span / 2.0;
    hi = mid + min_span / 2.0;
    if (must && *must < lo) lo = *must;
    if (must && *must > hi) hi = *must;
  }
  const double pad = 0.08 * (hi - lo);
  return {lo - pad, hi + pad};
}

}  // namespace apscr::widgets::model
