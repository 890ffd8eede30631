#include "apscr/presenter/station_presenter.hpp"

#include "apscr/link/station_link.hpp"

namespace apscr::presenter {

StationPresenter::StationPresenter(const link::StationLink& link)
    : link_(link), clock_(link.clock()), started_(clock_.now()), live_(link) {}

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
  f.commands = commandOffers(f.shown.state ? std::optional(f.shown.state->value) : std::nullopt,
                             f.shown.fresh(), f.health.state == widgets::model::LinkState::Up,
                             f.reviewing, link_.origin());
  return f;
}

}  // namespace apscr::presenter
