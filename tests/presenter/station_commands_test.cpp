// The station's commands without a link: a port that records what is written (and can fail a
// write), the robot's answers queued by hand, and this station's clock injected.
#include "apscr/presenter/station_commands.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace apscr::presenter {
namespace {

using namespace std::chrono_literals;
using widgets::model::CommandState;

class FakeLink {
 public:
  CommandPort port() {
    CommandPort p;
    p.send = [this](core::CommandKind kind, core::Status* written) {
      std::lock_guard lock(mutex_);
      core::OperatorCommand c;
      c.seq = ++seq_;
      c.command_id = "station#" + std::to_string(c.seq);
      c.kind = kind;
      *written = fail_ ? core::Status(core::ErrorCode::Unavailable, "writer gone") : core::Status{};
      if (written->ok()) sent_.push_back(c);
      return c;
    };
    p.inject = [this](const std::string& fault, double duration_s, core::Status* written) {
      std::lock_guard lock(mutex_);
      core::SimFaultRequest r;
      r.seq = ++seq_;
      r.command_id = "station#" + std::to_string(r.seq);
      r.fault = fault;
      r.duration_s = duration_s;
      *written = {};
      return r;
    };
    p.take_acks = [this] {
      std::lock_guard lock(mutex_);
      std::vector<core::CommandAck> out(acks_.begin(), acks_.end());
      acks_.clear();
      return out;
    };
    p.clock = &clock;
    return p;
  }
  void answer(const std::string& id, core::AckResult result) {
    std::lock_guard lock(mutex_);
    core::CommandAck a;
    a.command_id = id;
    a.result = result;
    acks_.push_back(a);
  }
  void failWrites(bool fail) {
    std::lock_guard lock(mutex_);
    fail_ = fail;
  }
  std::vector<core::OperatorCommand> sent() {
    std::lock_guard lock(mutex_);
    return sent_;
  }
  core::ManualClock clock{core::SteadyTime(100s)};

 private:
  std::mutex mutex_;
  std::uint32_t seq_ = 0;
  bool fail_ = false;
  std::vector<core::OperatorCommand> sent_;
  std::deque<core::CommandAck> acks_;
};

TEST(StationCommands, ACommandIsFollowedFromItsWriteToTheRobotsAnswerOrItsTimeout) {
  FakeLink link;
  StationCommands commands(link.port());
  const SentCommand start = commands.send(core::CommandKind::AutonomousMode);
  ASSERT_TRUE(start.written.ok());
  ASSERT_EQ(link.sent().size(), 1u);
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::Pending);
  EXPECT_FALSE(commands.refresh()) << "nothing changed";
  link.answer(start.command.command_id, core::AckResult::Accepted);
  EXPECT_TRUE(commands.refresh());
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::Accepted);

  const SentCommand pause = commands.send(core::CommandKind::Pause);
  link.clock.advance(500ms);
  EXPECT_FALSE(commands.refresh());
  link.clock.advance(600ms);  // past the tracker's second
  EXPECT_TRUE(commands.refresh());
  EXPECT_EQ(commands.tracker().latest()->command.command_id, pause.command.command_id);
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::TimedOut);
  EXPECT_TRUE(commands.takeNotSent().empty()) << "written, only unanswered";
}

TEST(StationCommands, AFailedWriteIsSaidOnceAndAFailedStopUntilALaterStopIsWritten) {
  FakeLink link;
  StationCommands commands(link.port());
  link.failWrites(true);
  const SentCommand reset = commands.send(core::CommandKind::Reset);
  EXPECT_FALSE(reset.written.ok());
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::NotSent);
  EXPECT_TRUE(commands.stopNotSent().empty()) << "not a stop";
  const SentCommand stop = commands.send(core::CommandKind::EmergencyStop);
  EXPECT_FALSE(stop.written.ok());
  EXPECT_EQ(commands.stopNotSent(), "writer gone");
  const auto failed = commands.takeNotSent();
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[0].command.kind, core::CommandKind::Reset);
  EXPECT_EQ(failed[1].command.kind, core::CommandKind::EmergencyStop);
  EXPECT_TRUE(commands.takeNotSent().empty()) << "said once";
  EXPECT_EQ(commands.stopNotSent(), "writer gone") << "until a stop goes out";

  link.failWrites(false);
  (void)commands.send(core::CommandKind::Reset);
  EXPECT_EQ(commands.stopNotSent(), "writer gone") << "another command is not a stop";
  commands.sendStopNow();  // as the watch's thread does; known at the refresh
  EXPECT_EQ(commands.stopNotSent(), "writer gone");
  EXPECT_TRUE(commands.refresh());
  EXPECT_TRUE(commands.stopNotSent().empty());
}

TEST(StationCommands, AStopFromTheWatchsThreadIsKnownBeforeItsAnswerIsTaken) {
  FakeLink link;
  StationCommands commands(link.port());
  // The watch writes the stop on its own thread; the robot answers before the window's next
  // refresh. The refresh must learn of the stop first, or the answer would name no command.
  std::thread watch([&] { commands.sendStopNow(); });
  watch.join();
  ASSERT_EQ(link.sent().size(), 1u);
  EXPECT_EQ(commands.tracker().latest(), nullptr) << "the window's tracker learns at refresh";
  link.answer(link.sent()[0].command_id, core::AckResult::Done);
  EXPECT_TRUE(commands.refresh());
  ASSERT_NE(commands.tracker().latest(), nullptr);
  EXPECT_EQ(commands.tracker().latest()->command.kind, core::CommandKind::EmergencyStop);
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::Done);

  // Many stops from another thread while the window refreshes: each one tracked once.
  std::thread presses([&] {
    for (int i = 0; i < 200; ++i) commands.sendStopNow();
  });
  for (int i = 0; i < 50; ++i) (void)commands.refresh();
  presses.join();
  (void)commands.refresh();
  EXPECT_EQ(link.sent().size(), 201u);
  // The tracker keeps its last 50: exactly the last 50 written, each once.
  std::set<std::string> kept;
  for (const auto& c : commands.tracker().commands()) {
    EXPECT_EQ(c.command.kind, core::CommandKind::EmergencyStop);
    EXPECT_TRUE(kept.insert(c.command.command_id).second)
        << "tracked twice: " << c.command.command_id;
  }
  std::set<std::string> last;
  for (int seq = 152; seq <= 201; ++seq) last.insert("station#" + std::to_string(seq));
  EXPECT_EQ(kept, last);
}

TEST(StationCommands, AnAnswerTakenBeforeItsStopIsQueuedIsKeptForItsStopAWhile) {
  FakeLink link;
  StationCommands commands(link.port());
  // The watch's write can be answered and the answer taken before the stop is queued (the
  // write holds no lock): an answer naming no command yet is kept...
  link.answer("station#1", core::AckResult::Done);
  EXPECT_FALSE(commands.refresh());
  commands.sendStopNow();  // ...and finds its stop at the next refresh
  EXPECT_TRUE(commands.refresh());
  ASSERT_NE(commands.tracker().latest(), nullptr);
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::Done);
  // ...but not for ever.
  link.answer("station#2", core::AckResult::Done);
  (void)commands.refresh();
  link.clock.advance(2500ms);
  (void)commands.refresh();
  commands.sendStopNow();
  (void)commands.refresh();
  EXPECT_EQ(commands.tracker().latest()->command.command_id, "station#2");
  EXPECT_EQ(commands.tracker().latest()->state, CommandState::Pending) << "its old answer went";
}

TEST(StationCommands, AStopFromTheWindowAfterAWatchedOneIsTheNewestWord) {
  FakeLink link;
  StationCommands commands(link.port());
  link.failWrites(true);
  commands.sendStopNow();  // the watch's stop fails...
  link.failWrites(false);
  (void)commands.send(core::CommandKind::EmergencyStop);  // ...then the window's goes out
  EXPECT_TRUE(commands.stopNotSent().empty()) << "the later stop was written";
  EXPECT_EQ(commands.tracker().latest()->command.command_id, "station#2");
  (void)commands.refresh();
  EXPECT_TRUE(commands.stopNotSent().empty());
}

TEST(StationCommands, ASimulatorRequestsAnswerGoesToItsOwnTracker) {
  FakeLink link;
  StationCommands commands(link.port());
  const SentCommand sim = commands.injectSimFault("flame-loss", 2.0);
  ASSERT_TRUE(sim.written.ok());
  ASSERT_EQ(commands.simFaults().requests().size(), 1u);
  link.answer(sim.command.command_id, core::AckResult::Accepted);
  (void)commands.refresh();
  EXPECT_EQ(commands.tracker().latest(), nullptr) << "not an operator's command";
  EXPECT_NE(commands.simFaults().latestText().find("flame-loss"), std::string::npos)
      << commands.simFaults().latestText();
}

}  // namespace
}  // namespace apscr::presenter
