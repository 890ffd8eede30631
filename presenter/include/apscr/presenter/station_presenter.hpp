#pragma once

#include "apscr/core/received.hpp"
#include "apscr/core/robot_status.hpp"
#include "apscr/core/status.hpp"
#include "apscr/core/time.hpp"
#include "apscr/presenter/command_offers.hpp"
#include "apscr/presenter/event_log.hpp"
#include "apscr/presenter/live_session.hpp"
#include "apscr/presenter/operator_session.hpp"
#include "apscr/presenter/review_playback.hpp"
#include "apscr/presenter/robot_clock.hpp"
#include "apscr/presenter/session_source.hpp"
#include "apscr/widgets/model/link_health.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace apscr::link {
class StationLink;
}

namespace apscr::presenter {

/// While a recording is shown: what the main banner says of it, the recording's robot, its
/// time of day and its own link then; the live link goes second.
struct ReviewBanner {
  std::string text;  ///< "REVIEW of robot-1 at 24 Dec 13:05:22 · its link then: Link up: ..."
  widgets::model::LinkState link = widgets::model::LinkState::Waiting;  ///< the recorded link's
};

/// One refresh of the station: the session it shows (the live robot, or the recording under
/// review) and, always, the live link's own state, which the emergency stop, the commands and
/// the link indicator go by while a recording is shown.
struct StationFrame {
  core::SteadyTime live_now{};            ///< this station's clock
  widgets::model::LinkHealthView health;  ///< the live link's
  std::optional<core::Received<core::RobotStatus>> live_state;
  bool live_fresh = false;  ///< the live state arrived under a second ago
  bool reviewing = false;
  SessionFrame shown;      ///< what the panels show: from the live link, or from the review
  CommandOffers commands;  ///< what the operator may command now (nothing but the stop in review)
  ReviewBanner review;     ///< while reviewing
};

/// The banner of a review at its position: `log_time_ns` is UTC, shown as local time.
[[nodiscard]] ReviewBanner reviewBanner(const ReviewPlayback& review, const SessionFrame& shown);

/// The station's session: which source the panels show, and one frame of it per refresh. The
/// same path for the live robot and a review, so a panel cannot show one as the other. Qt-free;
/// called from one thread (the window's).
class StationPresenter {
 public:
  /// This station's wall clock: UTC ns since 1970.
  using WallClock = std::function<std::int64_t()>;
  /// The system's clock (std::chrono::system_clock).
  [[nodiscard]] static std::int64_t systemWallClock();

  /// `link` must outlive the presenter; its clock (this station's, which stamps every arrival)
  /// is the presenter's and the review playback's. `wall` times the robot's events (the
  /// robot's clock offset is learned against it).
  /// `sign_in_required`: commands need an operator signed in (OperatorSession).
  explicit StationPresenter(link::StationLink& link, WallClock wall = systemWallClock,
                            bool sign_in_required = false);

  /// Shows a recording instead of the live robot. A file that cannot be opened is refused with
  /// the reason, and what was shown (the live robot, or the review before) stays.
  [[nodiscard]] core::Status openReview(const std::string& path);
  /// The live robot again (nothing of the review stays).
  void closeReview();
  [[nodiscard]] bool reviewing() const { return review_ != nullptr; }
  /// The review's playback while reviewing, else nullptr.
  [[nodiscard]] ReviewPlayback* review() { return review_.get(); }
  [[nodiscard]] const ReviewPlayback* review() const { return review_.get(); }

  /// The frame for this refresh, at the clock's now. Takes the live robot's new events into
  /// the event log (while reviewing too: the log is the live robot's).
  [[nodiscard]] StationFrame refresh();

  /// The live robot's event log, timed on this station's wall clock.
  [[nodiscard]] EventLog& eventLog() { return events_; }
  [[nodiscard]] const EventLog& eventLog() const { return events_; }
  /// This station's journal lines (sign-ins, commands given) since the last call, as the event
  /// log got them: for the recording.
  [[nodiscard]] std::vector<StationJournalEntry> takeJournal() {
    std::vector<StationJournalEntry> out;
    out.swap(journal_);
    return out;
  }
  /// Who is at the desk.
  [[nodiscard]] OperatorSession& session() { return session_; }
  [[nodiscard]] const OperatorSession& session() const { return session_; }
  /// This station's wall clock now (UTC ns).
  [[nodiscard]] std::int64_t wallNow() const { return wall_(); }
  /// The live robot's clock offset, as learned from its states.
  [[nodiscard]] const RobotClock& robotClock() const { return robot_clock_; }

 private:
  link::StationLink& link_;
  const core::Clock& clock_;
  core::SteadyTime started_;  ///< when the station began listening
  WallClock wall_;
  LiveSession live_;
  std::unique_ptr<ReviewPlayback> review_;
  RobotClock robot_clock_;
  EventLog events_;
  OperatorSession session_;
  std::vector<StationJournalEntry> journal_;
};

}  // namespace apscr::presenter
