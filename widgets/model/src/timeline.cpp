#include "apscr/widgets/model/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace apscr::widgets::model {

Timeline::Timeline(std::int64_t start_ns, std::int64_t end_ns, std::vector<TimelineEvent> events)
    : start_ns_(start_ns), end_ns_(std::max(end_ns, start_ns)) {
  setEvents(std::move(events));
}

void Timeline::setEvents(std::vector<TimelineEvent> events) {
  events_ = std::move(events);
  std::stable_sort(
      events_.begin(), events_.end(),
      [](const TimelineEvent& a, const TimelineEvent& b) { return a.at_ns < b.at_ns; });
}

double Timeline::fractionOf(std::int64_t t) const {
  if (end_ns_ <= start_ns_) return 0.0;
  const double f = static_cast<double>(t - start_ns_) / static_cast<double>(end_ns_ - start_ns_);
  return std::clamp(f, 0.0, 1.0);
}

std::int64_t Timeline::timeAt(double fraction) const {
  if (!std::isfinite(fraction)) fraction = 0.0;
  const double f = std::clamp(fraction, 0.0, 1.0);
  return start_ns_ +
         static_cast<std::int64_t>(std::llround(f * static_cast<double>(end_ns_ - start_ns_)));
}

std::optional<TimelineEvent> Timeline::nextEvent(std::int64_t t) const {
  const auto it =
      std::upper_bound(events_.begin(), events_.end(), t,
                       [](std::int64_t v, const TimelineEvent& e) { return v < e.at_ns; });
  if (it == events_.end()) return std::nullopt;
  return *it;
}

std::optional<TimelineEvent> Timeline::previousEvent(std::int64_t t) const {
  const auto it =
      std::lower_bound(events_.begin(), events_.end(), t,
                       [](const TimelineEvent& e, std::int64_t v) { return e.at_ns < v; });
  if (it == events_.begin()) return std::nullopt;
  return *std::prev(it);
}

std::int64_t Timeline::advance(std::int64_t position, std::chrono::nanoseconds elapsed,
                               double rate) const {
  if (!(rate > 0.0) || elapsed.count() <= 0) return std::clamp(position, start_ns_, end_ns_);
  const double step = static_cast<double>(elapsed.count()) * rate;
  const double room = static_cast<double>(end_ns_ - position);
  if (step >= room) return end_ns_;
  return std::clamp(position + static_cast<std::int64_t>(step), start_ns_, end_ns_);
}

std::string Timeline::positionText(std::int64_t position) const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f s / %.1f s", static_cast<double>(position - start_ns_) / 1e9,
                static_cast<double>(end_ns_ - start_ns_) / 1e9);
  return buf;
}

}  // namespace apscr::widgets::model
