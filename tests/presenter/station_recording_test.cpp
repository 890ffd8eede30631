// The station's recordings without a display: by hand, of every autonomous cut on an injected
// clock, and the folder kept within its limits. Real recorders on an isolated loopback link.
#include "apscr/presenter/station_recording.hpp"
#include "apscr/link/session_recorder.hpp"
#include "apscr/recording/mcap_reader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace apscr::presenter {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class Recording : public ::testing::Test {
 protected:
  StationRecordingOptions options(const fs::path& dir) {
    StationRecordingOptions o;
    o.dir = dir;
    o.link = test::isolatedLinkConfig("recording-test");
    o.station = "station-test";
    return o;
  }
  std::function<std::string()> numbered() {
    return [this] { return "20261224-120000-" + std::to_string(++n_); };
  }
  test::ScratchDir dir_{"apscr_station_recording_test"};
  int n_ = 0;
};

TEST_F(Recording, WithoutAFolderNothingStartsAndItSaysWhy) {
  StationRecording rec(options({}), numbered());
  EXPECT_FALSE(rec.enabled());
  const core::Status s = rec.start(false);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--recordings"), std::string::npos) << s.message();
  EXPECT_FALSE(rec.recording());
  EXPECT_EQ(rec.statusText(), "Not recording");
}

// This station's journal (an alarm acknowledged and by whom, a command given) goes into the
// recording's own channel, JSON with its JSON Schema, read back as written.
TEST_F(Recording, TheStationsJournalIsInTheRecordingAsJson) {
  StationRecording rec(options(dir_.path()), numbered());
  EXPECT_TRUE(rec.note(R"({"text":"before"})").ok()) << "nothing recorded, nothing refused";
  ASSERT_TRUE(rec.start(false).ok()) << rec.error();
  ASSERT_TRUE(rec.note(R"({"utc":"2026-12-24T05:32:05.250Z","what":"acknowledged","who":"Kim",)"
                       R"("text":"Fault latched: backfire"})")
                  .ok());
  ASSERT_TRUE(rec.note(R"({"what":"note","text":"COMMAND reset (s#3) by Kim"})").ok());
  const core::Status not_json = rec.note("COMMAND reset");
  EXPECT_EQ(not_json.code(), core::ErrorCode::InvalidArgument) << not_json.message();
  const std::string file = rec.file();
  rec.stop();
  auto reader = recording::McapReader::open(file);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  const recording::Channel* journal = nullptr;
  for (const auto& [id, c] : reader->summary().channels) {
    if (c.topic == link::SessionRecorder::kJournalTopic)
      journal = &reader->summary().channels.at(id);
  }
  ASSERT_NE(journal, nullptr) << "no " << link::SessionRecorder::kJournalTopic << " channel";
  EXPECT_EQ(journal->message_encoding, "json");
  const recording::Schema& schema = reader->summary().schemas.at(journal->schema_id);
  EXPECT_EQ(schema.name, link::SessionRecorder::kJournalSchema);
  EXPECT_EQ(schema.encoding, "jsonschema");
  EXPECT_TRUE(nlohmann::json::parse(schema.data).contains("properties"));
  std::vector<nlohmann::json> notes;
  ASSERT_TRUE(reader
                  ->readAll([&](const recording::Channel& c, const recording::MessageView& m) {
                    if (c.topic == link::SessionRecorder::kJournalTopic)
                      notes.push_back(nlohmann::json::parse(m.data.begin(), m.data.end()));
                    return true;
                  })
                  .ok());
  ASSERT_EQ(notes.size(), 2U);
  EXPECT_EQ(notes[0]["who"], "Kim");
  EXPECT_EQ(notes[0]["text"], "Fault latched: backfire");
  EXPECT_EQ(notes[1]["text"], "COMMAND reset (s#3) by Kim");
}

TEST_F(Recording, ByHandOneAtATimeAndTheFileIsComplete) {
  StationRecording rec(options(dir_.path()), numbered());
  ASSERT_TRUE(rec.start(false).ok()) << rec.error();
  EXPECT_TRUE(rec.recording());
  EXPECT_FALSE(rec.automatic());
  EXPECT_EQ(fs::path(rec.file()).filename(), "session-20261224-120000-1.mcap");
  EXPECT_EQ(rec.statusText().rfind("Recording session-20261224-120000-1.mcap: ", 0), 0u)
      << rec.statusText();
  const core::Status again = rec.start(true);
  EXPECT_FALSE(again.ok()) << "one recording at a time";
  EXPECT_EQ(fs::path(rec.file()).filename(), "session-20261224-120000-1.mcap");
  rec.stop();
  EXPECT_FALSE(rec.recording());
  EXPECT_GT(fs::file_size(rec.file()), 0u);
  EXPECT_NE(rec.statusText().find("Not recording; last: " + rec.file()), std::string::npos)
      << rec.statusText();
  EXPECT_NE(rec.statusText().find("Folder: 1 recordings"), std::string::npos) << rec.statusText();
}

TEST_F(Recording, EveryAutonomousCutIsRecordedUntilTheLingerAfterIt) {
  StationRecording rec(options(dir_.path()), numbered());
  const core::SteadyTime t0{100s};
  rec.update(true, core::Mode::Idle, t0);
  EXPECT_FALSE(rec.recording()) << "idle: nothing";
  rec.update(true, core::Mode::Autonomous, t0 + 1s);
  ASSERT_TRUE(rec.recording()) << rec.error();
  EXPECT_TRUE(rec.automatic());
  EXPECT_EQ(fs::path(rec.file()).filename(), "cut-20261224-120000-1.mcap");
  rec.update(true, core::Mode::Idle, t0 + 2s);
  rec.update(true, core::Mode::Idle, t0 + 6s);
  EXPECT_TRUE(rec.recording()) << "stopped before the five seconds' linger";
  rec.update(true, std::nullopt, t0 + 8s);
  EXPECT_TRUE(rec.recording()) << "without a state nothing is known to have ended";
  rec.update(true, core::Mode::Idle, t0 + 7200ms);
  EXPECT_FALSE(rec.recording());
  // A recording by hand is never stopped by a cut's end; automatic off starts nothing.
  ASSERT_TRUE(rec.start(false).ok());
  rec.update(true, core::Mode::Idle, t0 + 60s);
  rec.update(true, core::Mode::Idle, t0 + 120s);
  EXPECT_TRUE(rec.recording());
  rec.stop();
  rec.update(false, core::Mode::Autonomous, t0 + 121s);
  EXPECT_FALSE(rec.recording());
}

TEST_F(Recording, TheFolderIsKeptWithinItsLimitsFromTheStart) {
  const auto old_file = [&](const std::string& name, std::chrono::hours age) {
    std::ofstream(dir_ / name) << std::string(1000, 'x');
    fs::last_write_time(dir_ / name, fs::file_time_type::clock::now() - age);
  };
  old_file("cut-20260101-000000-000.mcap", std::chrono::hours(24 * 45));
  old_file("cut-20261201-000000-000.mcap", std::chrono::hours(24 * 5));
  StationRecordingOptions o = options(dir_.path());
  o.max_age = std::chrono::hours(24 * 30);
  StationRecording rec(o, numbered());
  EXPECT_FALSE(fs::exists(dir_ / "cut-20260101-000000-000.mcap"));
  EXPECT_TRUE(fs::exists(dir_ / "cut-20261201-000000-000.mcap"));
  EXPECT_NE(rec.folderText().find("removed 1 (0.0 MB): cut-20260101-000000-000.mcap"),
            std::string::npos)
      << rec.folderText();
  EXPECT_NE(rec.folderText().find("kept within 20.0 GB, 30 days"), std::string::npos)
      << rec.folderText();
}

}  // namespace
}  // namespace apscr::presenter
