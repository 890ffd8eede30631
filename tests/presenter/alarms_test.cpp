// The station's alarms without a display: their life as ISA-18.2 has it (raised, acknowledged,
// cleared, back again), their order, delays and shelving, and the conditions a refresh raises.
#include "apscr/presenter/alarms.hpp"
#include "apscr/presenter/alarm_tone.hpp"
#include "apscr/presenter/station_alarms.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

namespace apscr::presenter {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kUtc = 1'798'090'325'000'000'000;  // 2026-12-24T05:32:05Z

AlarmCondition fault(const std::string& name) {
  return {"fault:" + name, "Fault latched: " + name, AlarmPriority::High, true};
}
AlarmCondition stale(const std::string& name) {
  return {"stream:" + name, "No " + name, AlarmPriority::Medium, false, 1000ms, 3000ms};
}

std::vector<std::string> lines(std::vector<AlarmJournalEntry> journal) {
  std::vector<std::string> out;
  for (const auto& e : journal) out.push_back(e.line());
  return out;
}

TEST(AlarmBook, RaisedAcknowledgedClearedEachJournaledWithWho) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  book.update({fault("backfire")}, t0, kUtc);
  ASSERT_NE(book.find("fault:backfire"), nullptr);
  EXPECT_EQ(book.find("fault:backfire")->state, AlarmState::Unacknowledged);
  EXPECT_EQ(book.sounding(), AlarmPriority::High);
  EXPECT_EQ(book.unacknowledged(), 1u);
  book.update({fault("backfire")}, t0 + 1s, kUtc + 1);
  EXPECT_EQ(book.list().size(), 1u) << "a condition that holds is one alarm";

  EXPECT_TRUE(book.acknowledge("fault:backfire", "Kim", kUtc + 2));
  EXPECT_FALSE(book.acknowledge("fault:backfire", "Kim", kUtc + 3)) << "once";
  EXPECT_EQ(book.find("fault:backfire")->state, AlarmState::Acknowledged);
  EXPECT_EQ(book.find("fault:backfire")->acknowledged_by, "Kim");
  EXPECT_FALSE(book.sounding().has_value());
  book.update({}, t0 + 2s, kUtc + 4);  // the operator reset the fault
  EXPECT_EQ(book.find("fault:backfire"), nullptr) << "no longer active";
  ASSERT_EQ(book.list().size(), 1u);
  EXPECT_EQ(book.list()[0]->state, AlarmState::Cleared) << "kept as history";
  EXPECT_EQ(lines(book.takeJournal()),
            (std::vector<std::string>{"ALARM HIGH raised: Fault latched: backfire",
                                      "ALARM acknowledged by Kim: Fault latched: backfire",
                                      "ALARM cleared: Fault latched: backfire"}));
  EXPECT_TRUE(book.takeJournal().empty());
}

TEST(AlarmBook, OneClearedBeforeAcknowledgementWaitsAndComesBackAsAnotherOccurrence) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  book.update({fault("flame-loss")}, t0, kUtc);
  book.update({}, t0 + 1s, kUtc + 1);
  const Alarm* a = book.find("fault:flame-loss");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->state, AlarmState::ClearedUnacknowledged);
  EXPECT_EQ(book.unacknowledged(), 1u) << "it waits for the operator";
  EXPECT_FALSE(book.sounding().has_value()) << "only an active alarm sounds";
  book.update({fault("flame-loss")}, t0 + 2s, kUtc + 2);
  EXPECT_EQ(a->state, AlarmState::Unacknowledged);
  EXPECT_EQ(a->occurrences, 2u);
  EXPECT_EQ(book.acknowledgeAll("Lee", kUtc + 3), 1u);
  EXPECT_EQ(a->state, AlarmState::Acknowledged);
}

TEST(AlarmBook, TheListIsUnacknowledgedFirstByPriorityThenAcknowledgedThenCleared) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  AlarmCondition low{"ir-quality:degraded", "Ceiling image degraded", AlarmPriority::Low, false};
  AlarmCondition medium{"stream:pose", "No pose", AlarmPriority::Medium, false};
  book.update({low}, t0, kUtc);
  book.update({low, medium, fault("a")}, t0 + 1s, kUtc + 1);
  book.update({low, medium, fault("a"), fault("b")}, t0 + 2s, kUtc + 2);
  book.update({low, medium, fault("a"), fault("b"), fault("c")}, t0 + 3s, kUtc + 3);
  ASSERT_TRUE(book.acknowledge("fault:a", "Kim", kUtc + 4));
  ASSERT_TRUE(book.acknowledge("fault:c", "Kim", kUtc + 5));
  book.update({low, medium, fault("a"), fault("b")}, t0 + 4s, kUtc + 6);  // c cleared
  std::vector<std::string> order;
  for (const Alarm* a : book.list()) order.push_back(a->condition.key);
  EXPECT_EQ(order, (std::vector<std::string>{"fault:b", "stream:pose", "ir-quality:degraded",
                                             "fault:a", "fault:c"}));
  EXPECT_EQ(book.sounding(), AlarmPriority::High);
  ASSERT_TRUE(book.acknowledge("fault:b", "Kim", kUtc + 7));
  EXPECT_EQ(book.sounding(), AlarmPriority::Medium) << "the highest still waiting";
}

TEST(AlarmBook, NonSafetyAlarmsWaitOutTheirDelaysSoAFlickerDoesNotChatter) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  book.update({stale("pose")}, t0, kUtc);
  book.update({stale("pose")}, t0 + 500ms, kUtc);
  EXPECT_EQ(book.find("stream:pose"), nullptr) << "within its second on";
  book.update({}, t0 + 600ms, kUtc);  // gone: the on-delay starts again
  book.update({stale("pose")}, t0 + 700ms, kUtc);
  book.update({stale("pose")}, t0 + 1500ms, kUtc);
  EXPECT_EQ(book.find("stream:pose"), nullptr);
  book.update({stale("pose")}, t0 + 1700ms, kUtc);
  ASSERT_NE(book.find("stream:pose"), nullptr) << "held a second";
  book.update({}, t0 + 2s, kUtc);
  book.update({stale("pose")}, t0 + 4s, kUtc);  // back within its 3 s off
  book.update({}, t0 + 5s, kUtc);
  book.update({}, t0 + 7500ms, kUtc);
  EXPECT_EQ(book.find("stream:pose")->state, AlarmState::Unacknowledged) << "2.5 s gone";
  book.update({}, t0 + 8100ms, kUtc);
  EXPECT_EQ(book.find("stream:pose")->state, AlarmState::ClearedUnacknowledged) << "3 s gone";
  // A safety alarm is raised at once, whatever on-delay its condition asks for; it may wait
  // out an off-delay (the link's, on the edge of its threshold), staying raised meanwhile.
  AlarmCondition f = fault("backfire");
  f.on_delay = 5000ms;
  book.update({f}, t0 + 9s, kUtc);
  EXPECT_NE(book.find("fault:backfire"), nullptr);
  AlarmCondition link{"link", "Link lost", AlarmPriority::High, true, 0ms, 3000ms};
  book.update({f, link}, t0 + 10s, kUtc);
  ASSERT_NE(book.find("link"), nullptr);
  book.update({f}, t0 + 11s, kUtc);
  book.update({f, link}, t0 + 12s, kUtc);  // down again within 3 s: the same alarm, no chatter
  book.update({f}, t0 + 13s, kUtc);
  book.update({f}, t0 + 15500ms, kUtc);
  EXPECT_EQ(book.find("link")->state, AlarmState::Unacknowledged);
  EXPECT_EQ(book.find("link")->occurrences, 1u);
  book.update({f}, t0 + 16100ms, kUtc);
  EXPECT_EQ(book.find("link")->state, AlarmState::ClearedUnacknowledged);
}

TEST(AlarmBook, AnAcknowledgedAlarmThatGetsWorseAsksAgainAndShelvedOnesDoNotFlash) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  AlarmCondition degraded{"ir-quality", "Ceiling image degraded", AlarmPriority::Low, false};
  AlarmCondition poor{"ir-quality", "Ceiling image poor", AlarmPriority::Medium, false};
  book.update({degraded}, t0, kUtc);
  ASSERT_TRUE(book.acknowledge("ir-quality", "Kim", kUtc));
  book.update({degraded}, t0 + 1s, kUtc);
  EXPECT_EQ(book.find("ir-quality")->state, AlarmState::Acknowledged);
  book.update({poor}, t0 + 2s, kUtc);
  EXPECT_EQ(book.find("ir-quality")->state, AlarmState::Unacknowledged) << "worse: asks again";
  EXPECT_EQ(book.find("ir-quality")->condition.priority, AlarmPriority::Medium);
  EXPECT_EQ(book.list().size(), 1u) << "one alarm, its priority following the image";
  ASSERT_TRUE(book.acknowledge("ir-quality", "Kim", kUtc));
  book.update({degraded}, t0 + 3s, kUtc);
  EXPECT_EQ(book.find("ir-quality")->state, AlarmState::Acknowledged) << "better: no new ask";
  EXPECT_EQ(book.find("ir-quality")->condition.priority, AlarmPriority::Low);
  AlarmCondition camera{"stream:camera", "No camera", AlarmPriority::Medium, false};
  book.update({degraded, camera}, t0 + 4s, kUtc);
  EXPECT_EQ(book.unacknowledgedUnshelved(), 1u);
  ASSERT_TRUE(book.shelve("stream:camera", "Kim", 10min, t0 + 4s, kUtc).ok());
  EXPECT_EQ(book.unacknowledged(), 1u) << "still waits for acknowledgement";
  EXPECT_EQ(book.unacknowledgedUnshelved(), 0u) << "but the status bar need not flash";
}

TEST(AlarmBook, ASafetyAlarmCannotBeShelvedAnotherIsSilencedForAWhile) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  AlarmCondition camera{"stream:camera", "No camera", AlarmPriority::Medium, false};
  book.update({fault("backfire"), camera}, t0, kUtc);
  const core::Status refused = book.shelve("fault:backfire", "Kim", 10min, t0, kUtc);
  EXPECT_EQ(refused.code(), core::ErrorCode::Refused);
  EXPECT_NE(refused.message().find("safety alarm"), std::string::npos) << refused.message();
  EXPECT_FALSE(book.find("fault:backfire")->shelved_until.has_value());
  EXPECT_FALSE(book.shelve("nothing", "Kim", 10min, t0, kUtc).ok());
  ASSERT_TRUE(book.acknowledge("fault:backfire", "Kim", kUtc));
  ASSERT_TRUE(book.shelve("stream:camera", "Kim", 10min, t0, kUtc).ok());
  EXPECT_FALSE(book.sounding().has_value()) << "shelved: silent, still listed";
  EXPECT_EQ(book.list().size(), 2u);
  book.update({fault("backfire"), camera}, t0 + 9min, kUtc);
  EXPECT_FALSE(book.sounding().has_value());
  book.update({fault("backfire"), camera}, t0 + 10min, kUtc);
  EXPECT_EQ(book.sounding(), AlarmPriority::Medium) << "unshelved after its ten minutes";
  const auto journal = lines(book.takeJournal());
  EXPECT_NE(std::find(journal.begin(), journal.end(), "ALARM shelved for 10 min by Kim: No camera"),
            journal.end());
}

TEST(AlarmBook, AOneOffAlarmGoesWithItsAcknowledgement) {
  AlarmBook book;
  const core::SteadyTime t0(100s);
  book.raise({"command:s#4", "start refused by the robot: a fault is latched",
              AlarmPriority::Medium, false},
             t0, kUtc);
  EXPECT_EQ(book.sounding(), AlarmPriority::Medium);
  book.update({}, t0 + 1s, kUtc);
  ASSERT_NE(book.find("command:s#4"), nullptr) << "no condition clears a one-off";
  EXPECT_TRUE(book.acknowledge("command:s#4", "Kim", kUtc + 1));
  EXPECT_EQ(book.find("command:s#4"), nullptr);
  ASSERT_EQ(book.list().size(), 1u);
  EXPECT_EQ(book.list()[0]->state, AlarmState::Cleared);
}

StationFrame liveFrame(core::SteadyTime now) {
  StationFrame f;
  f.live_now = now;
  f.shown.now = now;
  f.health.state = widgets::model::LinkState::Up;
  core::RobotStatus st;
  f.live_state = core::Received<core::RobotStatus>{st, now};
  f.shown.state = f.live_state;
  link::PoseSample pose;
  pose.received = now;
  f.shown.pose = pose;
  return f;
}

TEST(StationAlarms, FaultsTheLinkStaleStreamsAndRefusedCommandsRaiseAlarms) {
  StationAlarms alarms;
  widgets::model::CommandTracker commands;
  const core::SteadyTime t0(100s);
  StationFrame f = liveFrame(t0);
  f.health.state = widgets::model::LinkState::Down;
  EXPECT_TRUE(alarms.conditions(f).empty()) << "no link alarm before the robot was heard";
  f = liveFrame(t0);
  f.live_state->value.faults.push_back({core::FaultCause::Backfire, "sensor", 0});
  alarms.refresh(f, commands, kUtc);
  ASSERT_NE(alarms.book().find("fault:backfire"), nullptr);
  EXPECT_EQ(alarms.book().find("fault:backfire")->condition.text,
            "Fault latched: backfire (sensor)");

  // The pose stops while the link stays up: after its second on, an alarm.
  f.live_now = f.shown.now = t0 + 2s;
  alarms.refresh(f, commands, kUtc);
  f.live_now = f.shown.now = t0 + 3100ms;
  alarms.refresh(f, commands, kUtc);
  ASSERT_NE(alarms.book().find("stream:pose"), nullptr);
  EXPECT_FALSE(alarms.book().find("stream:pose")->condition.safety);
  // ...but not while a recording is shown (its streams are the review's).
  StationFrame review = f;
  review.reviewing = true;
  for (const auto& c : alarms.conditions(review)) EXPECT_NE(c.key.rfind("stream:", 0), 0u) << c.key;

  // The link goes down: a safety alarm.
  f.health.state = widgets::model::LinkState::Down;
  alarms.refresh(f, commands, kUtc);
  ASSERT_NE(alarms.book().find("link"), nullptr);
  EXPECT_TRUE(alarms.book().find("link")->condition.safety);

  // A command the robot refused: one alarm, however many refreshes see it.
  core::OperatorCommand start;
  start.command_id = "station#9";
  start.kind = core::CommandKind::AutonomousMode;
  commands.onSent(start, t0);
  core::CommandAck no;
  no.command_id = "station#9";
  no.result = core::AckResult::Rejected;
  no.reason = "a fault is latched";
  ASSERT_TRUE(commands.onAck(no, t0 + 10ms));
  alarms.refresh(f, commands, kUtc);
  alarms.refresh(f, commands, kUtc);
  const Alarm* refused = alarms.book().find("command:station#9");
  ASSERT_NE(refused, nullptr);
  EXPECT_EQ(refused->occurrences, 1u);
  EXPECT_NE(refused->condition.text.find("refused by the robot: a fault is latched"),
            std::string::npos)
      << refused->condition.text;
}

// Pulses of a tone: runs of sound between silences of at least 20 ms.
int pulses(const std::vector<std::int16_t>& pcm, int rate) {
  int n = 0;
  std::size_t quiet = static_cast<std::size_t>(rate);  // before the first
  for (const std::int16_t v : pcm) {
    if (std::abs(v) > 50) {
      if (quiet * 50 >= static_cast<std::size_t>(rate)) ++n;
      quiet = 0;
    } else {
      ++quiet;
    }
  }
  return n;
}

// The main frequency of a tone, from its zero crossings over the sounding samples.
double pitch(const std::vector<std::int16_t>& pcm, int rate) {
  int crossings = 0;
  std::size_t sounding = 0;
  for (std::size_t i = 1; i < pcm.size(); ++i) {
    if (pcm[i] == 0 && pcm[i - 1] == 0) continue;
    ++sounding;
    if ((pcm[i - 1] < 0) != (pcm[i] < 0)) ++crossings;
  }
  return crossings / 2.0 / (static_cast<double>(sounding) / rate);
}

TEST(AlarmTone, EachPriorityHasItsOwnPitchAndRhythmAndTheHighestIsTheMostUrgent) {
  constexpr int kRate = 16000;
  const auto high = alarmTone(AlarmPriority::High, kRate);
  const auto medium = alarmTone(AlarmPriority::Medium, kRate);
  const auto low = alarmTone(AlarmPriority::Low, kRate);
  EXPECT_EQ(high.size(), 2u * kRate);
  EXPECT_EQ(medium.size(), 3u * kRate);
  EXPECT_EQ(low.size(), 6u * kRate);
  EXPECT_EQ(pulses(high, kRate), 5);
  EXPECT_EQ(pulses(medium, kRate), 3);
  EXPECT_EQ(pulses(low, kRate), 2);
  EXPECT_NEAR(pitch(high, kRate), 880.0, 20.0);
  EXPECT_NEAR(pitch(medium, kRate), 660.0, 20.0);
  EXPECT_NEAR(pitch(low, kRate), 440.0, 20.0);
  // Faded in: the first samples of a pulse are quiet, so it does not click.
  EXPECT_LT(std::abs(high[1]), 2000);
}

}  // namespace
}  // namespace apscr::presenter
