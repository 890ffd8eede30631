#include "apscr/presenter/station_presenter.hpp"

#include "apscr/core/text.hpp"
#include "apscr/link/session_review.hpp"
#include "apscr/link/station_link.hpp"

#include <chrono>
#include <ctime>
#include <utility>

namespace apscr::presenter {

ReviewBanner reviewBanner(const ReviewPlayback& review, const SessionFrame& shown) {
  ReviewBanner b;
  // The recording's own link at its position: its robot's heartbeat then, on the review clock.
  const widgets::model::LinkHealthView then = widgets::model::evaluateLinkHealth(
      shown.now, link::SessionReview::steadyOf(static_cast<recording::TimeNs>(review.start())),
      shown.robot_heartbeat ? std::optional(shown.robot_heartbeat->received) : std::nullopt,
      shown.robot_heartbeat && shown.robot_heartbeat->replay);
  b.link = then.state;
  // Log times are UTC: the position as this station's local time of day.
  const auto secs = static_cast<std::time_t>(review.position() / 1000000000);
  std::tm tm{};
  localtime_r(&secs, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%d %b %H:%M:%S", &tm);
  b.text = text::arg(
      text::translate("Review", "REVIEW of %1 at %2 · its link then: %3"),
      {review.robot().empty() ? text::translate("Review", "an unnamed robot") : review.robot(),
       when, then.text});
  return b;
}

std::int64_t StationPresenter::systemWallClock() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

StationPresenter::StationPresenter(link::StationLink& link, WallClock wall, bool sign_in_required)
    : link_(link),
      clock_(link.clock()),
      started_(clock_.now()),
      wall_(std::move(wall)),
      live_(link),
      session_(sign_in_required, link.identity()) {}

core::Status StationPresenter::openReview(const std::string& path) {
  auto opened = ReviewPlayback::open(path, clock_);
  if (!opened) return opened.status();
  review_ = std::move(*opened);  // the review before, if any, closes here
  return {};
}

void StationPresenter::closeReview() { review_.reset(); }

StationFrame StationPresenter::refresh() {
  StationFrame f;
  f.live_now = clock_.now();
  const auto heartbeat = link_.lastRobotHeartbeat();
  f.health = widgets::model::evaluateLinkHealth(
      f.live_now, started_,
      heartbeat ? std::optional<core::SteadyTime>(heartbeat->received) : std::nullopt,
      heartbeat && heartbeat->replay);
  f.reviewing = review_ != nullptr;
  if (review_ != nullptr) {
    f.shown = review_->take(f.live_now);
    f.live_state = link_.latestState();
  } else {
    f.shown = live_.take(f.live_now);
    f.live_state = f.shown.state;  // one read: the panels and the live state are one sample
  }
  f.live_fresh = f.live_state && f.live_now - f.live_state->received < SessionFrame::kStateFresh;
  if (f.live_state) {  // the wall clock when the state arrived, against its stamp
    const auto age =
        std::chrono::duration_cast<std::chrono::nanoseconds>(f.live_now - f.live_state->received);
    robot_clock_.observe(f.live_state->value.stamp_ns, wall_() - age.count());
  }
  events_.add(link_.takeEvents(), robot_clock_);
  {
    std::vector<StationJournalEntry> lines = session_.takeJournal();
    events_.addStation(lines);
    journal_.insert(journal_.end(), lines.begin(), lines.end());
  }
  if (review_ != nullptr) f.review = reviewBanner(*review_, f.shown);
  f.commands = commandOffers(f.shown.state ? std::optional(f.shown.state->value) : std::nullopt,
                             f.shown.fresh(), f.health.state == widgets::model::LinkState::Up,
                             f.reviewing ? reviewingWhy() : session_.onlyStopWhy(), link_.origin());
  return f;
}

}  // namespace apscr::presenter
