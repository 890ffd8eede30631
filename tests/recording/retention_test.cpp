// The station's recordings folder kept within a size and an age, the oldest removed first, on
// real files in a folder of the test's own.
#include "apscr/recording/retention.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace apscr::recording {
namespace {

namespace fs = std::filesystem;
using std::chrono::hours;

class Retention : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apscr_retention_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    now_ = fs::file_time_type::clock::now();
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// A file of `bytes` last written `age` ago.
  fs::path make(const std::string& name, std::size_t bytes, hours age) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << std::string(bytes, 'x');
    fs::last_write_time(p, now_ - age);
    return p;
  }
  fs::path dir_;
  fs::file_time_type now_;
};

TEST_F(Retention, RecordingsOlderThanTheAgeGoFirstThenTheOldestUntilTheSizeFits) {
  const fs::path a = make("cut-a.mcap", 1000, hours(24 * 40));  // beyond 30 days
  const fs::path b = make("cut-b.mcap", 1000, hours(48));
  const fs::path c = make("session-c.mcap", 1000, hours(24));
  const fs::path d = make("cut-d.mcap", 1000, hours(1));
  RetentionPolicy policy{2500, hours(24 * 30)};
  auto r = pruneRecordings(dir_, policy, now_);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->removed, (std::vector<fs::path>{a, b}));  // a by age, b the oldest left
  EXPECT_EQ(r->removed_bytes, 2000U);
  EXPECT_EQ(r->kept_files, 2U);
  EXPECT_EQ(r->kept_bytes, 2000U);
  EXPECT_FALSE(fs::exists(a));
  EXPECT_FALSE(fs::exists(b));
  EXPECT_TRUE(fs::exists(c));
  EXPECT_TRUE(fs::exists(d));
  // Within the limits now: a second pass removes nothing.
  r = pruneRecordings(dir_, policy, now_);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->removed.empty());
}

TEST_F(Retention, OnlyTheFoldersOwnRecordingsCountAndTheOneBeingWrittenIsKept) {
  const fs::path recording = make("cut-now.mcap", 5000, hours(24 * 100));
  const fs::path notes = make("notes.txt", 5000, hours(24 * 100));
  const fs::path foreign = make("evidence-from-the-plant.mcap", 5000, hours(24 * 100));
  fs::create_directories(dir_ / "confirmations");
  std::ofstream(dir_ / "confirmations" / "old.mcap") << std::string(5000, 'x');
  fs::create_symlink(notes, dir_ / "link.mcap");
  const fs::path old = make("cut-old.mcap", 10, hours(24 * 100));
  auto r = pruneRecordings(dir_, {100, hours(24)}, now_, recording);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->removed, (std::vector<fs::path>{old}));
  EXPECT_TRUE(fs::exists(recording)) << "the file being recorded was removed";
  EXPECT_TRUE(fs::exists(notes));
  EXPECT_TRUE(fs::exists(foreign)) << "a recording the station did not name was removed";
  EXPECT_TRUE(fs::exists(dir_ / "confirmations" / "old.mcap"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.mcap"));
  EXPECT_EQ(r->kept_files, 1U);
  EXPECT_EQ(r->kept_bytes, 5000U);
}

// The robot's own frame recordings are pruned by their own name; the station's beside them
// are not the robot's to remove.
TEST_F(Retention, AnotherOwnersPrefixPrunesItsRecordingsAndLeavesTheStationsAlone) {
  const fs::path old_frames = make("frames-20261201T000000Z-1.mcap", 1000, hours(48));
  const fs::path new_frames = make("frames-20261221T000000Z-2.mcap", 1000, hours(1));
  const fs::path cut = make("cut-a.mcap", 5000, hours(24 * 40));
  RetentionPolicy policy;
  policy.max_bytes = 1500;
  policy.prefixes = {"frames-"};
  auto r = pruneRecordings(dir_, policy, now_);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->removed.size(), 1U);
  EXPECT_EQ(r->removed[0], old_frames);
  EXPECT_TRUE(fs::exists(new_frames));
  EXPECT_TRUE(fs::exists(cut));  // far older and larger, but the station's
}

TEST_F(Retention, NoLimitRemovesNothingAndAFolderThatIsNotOneIsNamed) {
  make("cut-a.mcap", 1000, hours(24 * 400));
  auto r = pruneRecordings(dir_, {}, now_);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->removed.empty());
  EXPECT_EQ(r->kept_files, 1U);
  // A folder that does not exist yet holds nothing.
  r = pruneRecordings(dir_ / "none", {1, hours(1)}, now_);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kept_files, 0U);
  // A file where the folder should be.
  const fs::path file = make("plain", 1, hours(0));
  r = pruneRecordings(file, {1, hours(1)}, now_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find(file.string()), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace apscr::recording
