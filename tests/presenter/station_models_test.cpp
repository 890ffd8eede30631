// The station's small models without a display: the robot's clock offset, the event log on the
// wall clock, the landmark inspector and the record of a Moving Forward after preheat.
#include "apscr/presenter/command_offers.hpp"
#include "apscr/presenter/confirmation_record.hpp"
#include "apscr/presenter/event_log.hpp"
#include "apscr/presenter/landmark_inspector.hpp"
#include "apscr/presenter/operator_session.hpp"
#include "apscr/presenter/robot_clock.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace apscr::presenter {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr std::int64_t kS = 1'000'000'000;
// 2026-12-24T05:32:05Z.
constexpr std::int64_t kWall = 1'798'090'325LL * kS;

// Runs the test body in a time zone of its own, restoring the process's after.
class InTimeZone {
 public:
  explicit InTimeZone(const char* tz) {
    if (const char* old = std::getenv("TZ")) old_ = old;
    setenv("TZ", tz, 1);
    tzset();
  }
  ~InTimeZone() {
    if (old_) {
      setenv("TZ", old_->c_str(), 1);
    } else {
      unsetenv("TZ");
    }
    tzset();
  }
  InTimeZone(const InTimeZone&) = delete;
  InTimeZone& operator=(const InTimeZone&) = delete;

 private:
  std::optional<std::string> old_;
};

TEST(RobotClock, TheSmallestDelaySeenIsTheOffsetAndARestartOfTheRobotsClockStartsOver) {
  RobotClock clock;
  EXPECT_FALSE(clock.known());
  EXPECT_FALSE(clock.toWall(5 * kS).has_value());
  clock.observe(10 * kS, kWall + 10 * kS + 5'000'000);  // 5 ms on the way
  ASSERT_TRUE(clock.known());
  EXPECT_EQ(*clock.toWall(12 * kS), kWall + 12 * kS + 5'000'000);
  clock.observe(11 * kS, kWall + 11 * kS + 2'000'000);  // a faster one: 2 ms
  EXPECT_EQ(*clock.toWall(12 * kS), kWall + 12 * kS + 2'000'000);
  clock.observe(12 * kS, kWall + 12 * kS + 900'000'000);  // a late one does not move it
  EXPECT_EQ(*clock.toWall(12 * kS), kWall + 12 * kS + 2'000'000);
  clock.observe(-1, kWall);  // invalid: ignored
  clock.observe(13 * kS, -1);
  EXPECT_EQ(*clock.toWall(12 * kS), kWall + 12 * kS + 2'000'000);
  // A stamp from the future (past the wall clock itself) is no robot's: ignored.
  clock.observe(kWall + 3600 * kS, kWall + 13 * kS);
  EXPECT_EQ(*clock.toWall(12 * kS), kWall + 12 * kS + 2'000'000);
  EXPECT_FALSE(clock.toWall(std::numeric_limits<std::int64_t>::max()).has_value())
      << "an event stamp that would overflow has no wall time";
  // A state held back 2.5 s by an outage moves nothing.
  clock.observe(14 * kS, kWall + 16 * kS + 500'000'000);
  EXPECT_EQ(*clock.toWall(12 * kS), kWall + 12 * kS + 2'000'000);
  // The robot started again: its clock reads 1 s at the wall's +100 s.
  clock.observe(1 * kS, kWall + 100 * kS);
  EXPECT_EQ(*clock.toWall(2 * kS), kWall + 101 * kS);
}

TEST(RobotClock, AClockThatDriftsIsFollowedWithinAMinute) {
  RobotClock clock;
  // The robot's clock loses 10 ms a second against the station's: the offset grows.
  for (int s = 0; s <= 120; ++s) {
    const std::int64_t robot = static_cast<std::int64_t>(s) * (kS - 10'000'000);
    clock.observe(robot, kWall + static_cast<std::int64_t>(s) * kS);
  }
  const std::int64_t robot_now = 120 * (kS - 10'000'000);
  const std::int64_t error = *clock.toWall(robot_now) - (kWall + 120 * kS);
  EXPECT_LE(error, 0) << "never later than the truth";
  EXPECT_GT(error, -610'000'000) << "at most a minute's drift behind: " << error << " ns";
}

TEST(RobotClock, TimesOfDayAreTheStationsLocalTime) {
  const InTimeZone seoul("KST-9");  // UTC+9, the source's plant
  EXPECT_EQ(localTimeOfDay(kWall + 300'000'000), "14:32:05.3");
  EXPECT_EQ(localTimeOfDay(kWall + 999'000'000, false), "14:32:05");
  const InTimeZone utc("UTC0");
  EXPECT_EQ(localTimeOfDay(kWall), "05:32:05.0");
}

TEST(EventLog, NewestFirstOnTheWallClockOnceTheOffsetIsKnownAndFiltered) {
  const InTimeZone utc("UTC0");
  EventLog log(3);
  RobotClock clock;
  const std::uint64_t r0 = log.revision();
  log.add({}, clock);
  EXPECT_EQ(log.revision(), r0) << "nothing new, nothing to redraw";
  log.add({{12'300'000'000, 1, core::RobotEventKind::Fault, "fault: backfire (sensor)"}}, clock);
  ASSERT_EQ(log.entries().size(), 1u);
  EXPECT_EQ(log.entries()[0].line(), "plant 12.3 s  fault: backfire (sensor)")
      << "no offset yet: the plant seconds";
  EXPECT_GT(log.revision(), r0);
  clock.observe(13 * kS, kWall);
  log.add({{14 * kS, 2, core::RobotEventKind::Mode, "mode: idle -> manual"},
           {15 * kS, 3, core::RobotEventKind::Command, "command: reset-fault accepted"},
           {16 * kS, 4, core::RobotEventKind::Behavior, "behavior: Idle"}},
          clock);
  ASSERT_EQ(log.entries().size(), 3u) << "the oldest went";
  EXPECT_EQ(log.entries()[0].line(), "05:32:08.0  behavior: Idle");
  EXPECT_EQ(log.entries()[0].plantText(), "plant time 16.0 s");
  EXPECT_EQ(log.entries()[2].line(), "05:32:06.0  mode: idle -> manual");

  const std::uint64_t r1 = log.revision();
  log.setFilter({core::RobotEventKind::Command, ""});
  EXPECT_GT(log.revision(), r1);
  EXPECT_FALSE(log.shows(log.entries()[0]));
  EXPECT_TRUE(log.shows(log.entries()[1]));
  const std::uint64_t r2 = log.revision();
  log.setFilter({core::RobotEventKind::Command, ""});
  EXPECT_EQ(log.revision(), r2) << "the same filter";
  log.setFilter({std::nullopt, "MANUAL"});
  EXPECT_TRUE(log.shows(log.entries()[2])) << "any case";
  EXPECT_FALSE(log.shows(log.entries()[1]));
}

TEST(EventLog, TheStationsAlarmJournalIsAmongTheRobotsEventsAndHasAFilterOfItsOwn) {
  const InTimeZone utc("UTC0");
  EventLog log;
  RobotClock clock;
  clock.observe(0, kWall);
  log.add({{1 * kS, 1, core::RobotEventKind::Fault, "fault: backfire (sensor)"}}, clock);
  log.addAlarms({{kWall + 2 * kS, "fault:backfire", "acknowledged", AlarmPriority::High,
                  "Fault latched: backfire", "Kim"}});
  ASSERT_EQ(log.entries().size(), 2u);
  const EventLogEntry& alarm = log.entries()[0];
  EXPECT_TRUE(alarm.alarm);
  EXPECT_EQ(alarm.line(), "05:32:07.0  ALARM acknowledged by Kim: Fault latched: backfire");
  EXPECT_EQ(alarm.plantText(), "this station's journal");
  log.setFilter({}, true);
  EXPECT_TRUE(log.shows(alarm));
  EXPECT_FALSE(log.shows(log.entries()[1])) << "the robot's event is not an alarm";
  log.setFilter({core::RobotEventKind::Fault, ""});
  EXPECT_FALSE(log.shows(alarm)) << "a kind of the robot's events asked for";
  EXPECT_TRUE(log.shows(log.entries()[1]));
  log.setFilter({std::nullopt, "kim"}, true);
  EXPECT_TRUE(log.shows(alarm));
}

TEST(AlarmJournal, AppendsOneJsonLinePerChangeAndNamesAFileItCannotWrite) {
  test::ScratchDir dir("apscr_alarm_journal_test");
  const fs::path file = dir / "alarms.jsonl";
  const std::vector<AlarmJournalEntry> first{
      {kWall, "link", "raised", AlarmPriority::High, "Link to the robot lost", ""}};
  ASSERT_TRUE(appendAlarmJournal(file, first, "station-x").ok());
  const std::vector<AlarmJournalEntry> second{{kWall + 1'500'000'000, "link", "acknowledged",
                                               AlarmPriority::High, "Link to the robot lost",
                                               "Kim"}};
  ASSERT_TRUE(appendAlarmJournal(file, second, "station-x").ok());
  std::ifstream in(file);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 2u) << "appended, not replaced";
  EXPECT_EQ(lines[0]["utc"], "2026-12-24T05:32:05.000Z");
  EXPECT_EQ(lines[0]["what"], "raised");
  EXPECT_EQ(lines[0]["priority"], "HIGH");
  EXPECT_EQ(lines[0]["station"], "station-x");
  EXPECT_EQ(lines[1]["utc"], "2026-12-24T05:32:06.500Z");
  EXPECT_EQ(lines[1]["who"], "Kim");
  const core::Status refused = appendAlarmJournal(dir.path(), first, "station-x");
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find(dir.path().string()), std::string::npos) << refused.message();
}

TEST(OperatorSession, WhereSignInIsRequiredNobodySignedInMayOnlyStop) {
  OperatorSession desk(true, "station-x@host");
  EXPECT_FALSE(desk.signedIn());
  EXPECT_EQ(desk.who(), "");
  EXPECT_EQ(desk.onlyStopWhy(), kSignedOutWhy);
  EXPECT_EQ(desk.signIn("   ", kWall).code(), core::ErrorCode::InvalidArgument);
  EXPECT_FALSE(desk.signIn(std::string("Kim\x07"), kWall).ok()) << "a control character";
  EXPECT_FALSE(desk.signIn(std::string("Kim \xc3"), kWall).ok()) << "cut-short UTF-8";
  EXPECT_FALSE(desk.signIn(std::string(65, 'k'), kWall).ok());
  EXPECT_TRUE(desk.signIn(std::string(64, 'k'), kWall).ok()) << "64 characters";
  desk.signOut(kWall);
  // 64 Korean characters are 192 bytes: characters are counted, not bytes.
  std::string korean;
  for (int i = 0; i < 64; ++i) korean += "김";
  EXPECT_TRUE(desk.signIn(korean, kWall).ok());
  desk.signOut(kWall);
  for (const char* bad : {"Kim\xe0\x80\x8a",              // an overlong line feed
                          "Kim\xed\xa0\x80",              // a surrogate
                          "Kim\xf4\x90\x80\x80",          // past U+10FFFF
                          "Kim\xc2\x85",                  // NEL, a C1 control
                          "Kim\xe2\x80\xa8Lee",           // a line separator
                          "Kim\xe2\x80\xae",              // a right-to-left override
                          "\xe3\x80\x80\xe2\x80\x8b"}) {  // ideographic and zero-width spaces
    EXPECT_FALSE(desk.signIn(bad, kWall).ok()) << "accepted a bad name";
  }
  (void)desk.takeJournal();
  EXPECT_FALSE(desk.signedIn()) << "a refused name signs nobody in";
  ASSERT_TRUE(desk.signIn("  김철수 Kim ", kWall).ok());
  EXPECT_EQ(desk.who(), "김철수 Kim") << "trimmed";
  EXPECT_TRUE(desk.onlyStopWhy().empty());
  EXPECT_EQ(desk.text(), "Operator: 김철수 Kim");
  ASSERT_TRUE(desk.signIn("Lee", kWall + kS).ok()) << "the next shift";
  EXPECT_FALSE(desk.signIn("", kWall + 2 * kS).ok());
  EXPECT_EQ(desk.who(), "Lee") << "a refused sign-in leaves who was there";
  desk.signOut(kWall + 3 * kS);
  EXPECT_EQ(desk.who(), "");
  std::vector<std::string> journal;
  for (const auto& e : desk.takeJournal()) journal.push_back(e.text);
  EXPECT_EQ(journal, (std::vector<std::string>{
                         "김철수 Kim signed in at station-x@host", "김철수 Kim signed out",
                         "Lee signed in at station-x@host", "Lee signed out"}));
}

TEST(OperatorSession, WhereItIsNotRequiredTheStationStandsForItsOperator) {
  OperatorSession desk(false, "station-x@host");
  EXPECT_EQ(desk.who(), "station-x@host");
  EXPECT_TRUE(desk.onlyStopWhy().empty());
  ASSERT_TRUE(desk.signIn("Kim", kWall).ok());
  EXPECT_EQ(desk.who(), "Kim");
  desk.signOut(kWall);
  EXPECT_EQ(desk.who(), "station-x@host");
}

TEST(LandmarkInspector, SaysWhereTheMapHasALandmarkAndWhatTheFixMadeOfIt) {
  LandmarkInspector inspector;
  inspector.setLandmarks(
      {{7, "ir3x3", 1.0, 2.0, 4.1, M_PI / 2, 0.25}, {9, "circle4x4", 3.0, -0.5, 4.0, 0.0, 0.3}});
  EXPECT_EQ(inspector.ids(), (std::set<int>{7, 9}));
  EXPECT_EQ(inspector.describe(7, nullptr),
            "Landmark 7 (ir3x3): x 1.000 m  y 2.000 m  height 4.100 m  yaw 90.0°  plate 0.25 m");
  core::LocalizationFix fix;
  fix.landmarks.push_back({7, false, true, {}});
  fix.landmarks.push_back({9, true, false, {}});
  EXPECT_NE(inspector.describe(7, &fix).find("; in the newest fix"), std::string::npos);
  EXPECT_NE(inspector.describe(9, &fix).find("; seen, not used, in the newest fix"),
            std::string::npos);
  EXPECT_EQ(inspector.describe(4, &fix), "Landmark 4: not in the map");
  inspector.setLandmarks({});
  EXPECT_TRUE(inspector.ids().empty()) << "another map replaces the first";
}

PreheatConfirmation confirmation() {
  PreheatConfirmation c;
  c.command_id = "station-x/17";
  c.who = "김철수";  // signed in at the station
  c.station = "station-x@host";
  c.origin = "station-x";
  c.utc_ns = kWall + 250'000'000;
  c.held = 2100ms;
  core::RobotStatus st;
  st.stamp_ns = 42 * kS;
  st.cut = 3;
  st.flame = true;
  st.oxygen_bar = 6.5;
  st.step = "Preheating4Cutting";
  c.state = core::Received<core::RobotStatus>{st, core::SteadyTime(10s)};
  c.now = core::SteadyTime(10s + 300ms);
  c.frame = "preheat-20261224-053205-250.png";
  c.frame_robot_ns = 41 * kS;
  return c;
}

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(ConfirmationRecord, WritesWhoWhenTheTorchAndTheFrame) {
  test::ScratchDir dir("apscr_confirmation_test");
  const fs::path base = confirmationBase(dir / "confirmations", kWall + 250'000'000);
  EXPECT_EQ(base.filename(), "preheat-20261224-053205-250");
  const auto written = writeConfirmationRecord(base, confirmation());
  ASSERT_TRUE(written) << written.status().message();
  EXPECT_EQ(written->filename(), "preheat-20261224-053205-250.json");
  const nlohmann::json j = readJson(*written);
  EXPECT_EQ(j["confirmation"], "moving-forward");
  EXPECT_EQ(j["command_id"], "station-x/17");
  EXPECT_EQ(j["operator"], "김철수");
  EXPECT_EQ(j["station"], "station-x@host");
  EXPECT_EQ(j["utc"], "2026-12-24T05:32:05.250Z");
  EXPECT_DOUBLE_EQ(j["held_s"].get<double>(), 2.1);
  EXPECT_EQ(j["robot_ns"], 42 * kS);
  EXPECT_NEAR(j["state_age_s"].get<double>(), 0.3, 1e-9);
  EXPECT_EQ(j["cut"], 3);
  EXPECT_EQ(j["torch"]["flame"], true);
  EXPECT_DOUBLE_EQ(j["torch"]["oxygen_bar"].get<double>(), 6.5);
  EXPECT_EQ(j["torch"]["step"], "Preheating4Cutting");
  EXPECT_EQ(j["frame"], "preheat-20261224-053205-250.png");
  EXPECT_EQ(j["frame_robot_ns"], 41 * kS);
  EXPECT_FALSE(fs::exists(base.string() + ".json.tmp"));
}

TEST(ConfirmationRecord, ANotANumberIsWrittenAsNullAndNothingIsMadeUpWithoutAStateOrFrame) {
  test::ScratchDir dir("apscr_confirmation_test");
  PreheatConfirmation c = confirmation();
  c.state->value.lpg_bar = std::numeric_limits<double>::quiet_NaN();
  c.origin = std::string("station-\xff");  // not UTF-8: replaced, the file still valid JSON
  const auto written = writeConfirmationRecord(dir / "a", c);
  ASSERT_TRUE(written) << written.status().message();
  const nlohmann::json j = readJson(*written);  // parses: valid JSON
  EXPECT_TRUE(j["torch"]["lpg_bar"].is_null());
  EXPECT_EQ(j["origin"], "station-\xef\xbf\xbd") << "U+FFFD for the byte";
  c.state.reset();
  c.frame.clear();
  const auto bare = writeConfirmationRecord(dir / "b", c);
  ASSERT_TRUE(bare) << bare.status().message();
  const nlohmann::json b = readJson(*bare);
  EXPECT_FALSE(b.contains("torch"));
  EXPECT_FALSE(b.contains("robot_ns"));
  EXPECT_FALSE(b.contains("frame"));
  EXPECT_EQ(b["command_id"], "station-x/17");
}

TEST(ConfirmationRecord, AFolderThatCannotBeMadeIsNamedAndNothingIsLeft) {
  test::ScratchDir dir("apscr_confirmation_test");
  { std::ofstream(dir / "confirmations") << "a file where the folder would be"; }
  const fs::path base = confirmationBase(dir / "confirmations", kWall);
  const auto written = writeConfirmationRecord(base, confirmation());
  ASSERT_FALSE(written);
  EXPECT_NE(written.status().message().find((dir / "confirmations").string()), std::string::npos)
      << written.status().message();
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);
}

}  // namespace
}  // namespace apscr::presenter
